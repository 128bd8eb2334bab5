#include "touchline/util/json.h"

#include <cmath>

#include "touchline/util/file.h"

namespace touchline {

Result<Json> ParseJson(std::string_view text, std::string_view source) {
  try {
    return Json::parse(text.begin(), text.end());
  } catch (const Json::parse_error& e) {
    // Convert the byte offset into a line number.
    size_t byte = std::min<size_t>(e.byte, text.size());
    int line = 1;
    for (size_t i = 0; i + 1 < byte; ++i) line += text[i] == '\n';
    return ParseError(std::string(source) + ":" + std::to_string(line) + ": malformed JSON (" +
                      e.what() + ")");
  }
}

Result<Json> ReadJsonFile(const std::filesystem::path& path) {
  TL_ASSIGN_OR_RETURN(std::string text, ReadFileToString(path));
  return ParseJson(text, path.string());
}

Result<const Json*> JsonField(const Json& object, std::string_view key, std::string_view where) {
  if (!object.is_object()) return ParseError(std::string(where) + ": expected a JSON object");
  auto it = object.find(key);
  if (it == object.end()) {
    return ParseError(std::string(where) + ": missing field '" + std::string(key) + "'");
  }
  return &*it;
}

Result<double> JsonNumber(const Json& object, std::string_view key, std::string_view where) {
  TL_ASSIGN_OR_RETURN(const Json* v, JsonField(object, key, where));
  if (!v->is_number()) {
    return ParseError(std::string(where) + ": field '" + std::string(key) +
                      "': expected a number, got " + v->type_name());
  }
  return v->get<double>();
}

Result<std::string> JsonString(const Json& object, std::string_view key, std::string_view where) {
  TL_ASSIGN_OR_RETURN(const Json* v, JsonField(object, key, where));
  if (!v->is_string()) {
    return ParseError(std::string(where) + ": field '" + std::string(key) +
                      "': expected a string, got " + v->type_name());
  }
  return v->get<std::string>();
}

Json JsonOrNull(double value) {
  if (!std::isfinite(value)) return Json(nullptr);
  return Json(value);
}

Json JsonOrNull(const std::optional<double>& value) { return value ? JsonOrNull(*value) : Json(); }

}  // namespace touchline
