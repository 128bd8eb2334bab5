// JSON helpers over nlohmann::json (Debian nlohmann-json3-dev): parse with a
// file/line message, and typed field access whose errors name the field path.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "touchline/util/status.h"

namespace touchline {

using Json = nlohmann::json;
// Keeps key order as written (for readable output files).
using OrderedJson = nlohmann::ordered_json;

Result<Json> ParseJson(std::string_view text, std::string_view source = "<string>");
Result<Json> ReadJsonFile(const std::filesystem::path& path);

// Field access: "calib.json: field 'homography': expected an array of 9 numbers".
Result<double> JsonNumber(const Json& object, std::string_view key, std::string_view where);
Result<std::string> JsonString(const Json& object, std::string_view key, std::string_view where);
Result<const Json*> JsonField(const Json& object, std::string_view key, std::string_view where);

// JSON value for a double that may be NaN/inf (written as null).
Json JsonOrNull(double value);
// The same for a value that may be absent (absent is null too).
Json JsonOrNull(const std::optional<double>& value);

}  // namespace touchline
