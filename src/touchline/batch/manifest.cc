#include "touchline/batch/manifest.h"

#include <fmt/format.h>

#include <set>

#include "touchline/util/csv.h"
#include "touchline/util/file.h"
#include "touchline/util/json.h"
#include "touchline/util/strings.h"

namespace touchline::batch {

namespace fs = std::filesystem;

namespace {

Status CheckId(const std::string& id, const std::string& where) {
  if (id.empty()) return InvalidArgument(where + ": field 'id': empty");
  if (id.size() > 100) return InvalidArgument(where + ": field 'id': longer than 100 characters");
  if (id[0] == '.')
    return InvalidArgument(where + ": field 'id': must not start with '.' ('" + id + "')");
  for (char c : id) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '-';
    if (!ok) {
      return InvalidArgument(fmt::format(
          "{}: field 'id': '{}' may hold only letters, digits, '.', '_' and '-' (it names the "
          "match's folder)",
          where, id));
    }
  }
  return OkStatus();
}

Result<fs::path> ResolveFile(const fs::path& base, const std::string& value,
                             const std::string& where, const char* field) {
  fs::path p(value);
  if (p.is_relative()) p = base / p;
  p = p.lexically_normal();
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) {
    return NotFound(fmt::format("{}: field '{}': '{}' does not exist or is not a file", where,
                                field, p.string()));
  }
  return p;
}

// Flags batch sets itself; a manifest may not.
Status CheckOptions(const std::vector<std::string>& options, const std::string& where) {
  for (const auto& o : options) {
    if (!StartsWith(o, "--")) {
      // A value of the previous flag is fine; a bare word after a flag
      // that takes no value is analyze's to refuse.
      continue;
    }
    const std::string name = o.substr(0, o.find('='));
    for (const char* reserved : {"--out", "--overwrite", "--json", "--calibration"}) {
      if (name == reserved) {
        return InvalidArgument(fmt::format(
            "{}: field 'options': {} is set by batch (use the manifest's own column for the "
            "calibration)",
            where, name));
      }
    }
  }
  return OkStatus();
}

Result<ManifestMatch> MakeMatch(const fs::path& base, const std::string& where,
                                const std::string& id, const std::string& video,
                                const std::string& calibration, const std::string& options,
                                int line) {
  ManifestMatch m;
  m.line = line;
  m.id = std::string(Trim(id));
  TL_RETURN_IF_ERROR(CheckId(m.id, where));
  const std::string v(Trim(video));
  if (v.empty()) return InvalidArgument(where + ": field 'video': empty");
  TL_ASSIGN_OR_RETURN(m.video, ResolveFile(base, v, where, "video"));
  const std::string c(Trim(calibration));
  if (!c.empty()) {
    TL_ASSIGN_OR_RETURN(m.calibration, ResolveFile(base, c, where, "calibration"));
  }
  auto split = SplitOptions(options);
  if (!split) return std::unexpected(split.error().WithContext(where + ": field 'options'"));
  m.options = *split;
  TL_RETURN_IF_ERROR(CheckOptions(m.options, where));
  return m;
}

}  // namespace

Result<std::vector<std::string>> SplitOptions(std::string_view text) {
  std::vector<std::string> out;
  std::string current;
  bool in_word = false, quoted = false;
  for (char c : text) {
    if (c == '"') {
      quoted = !quoted;
      in_word = true;
    } else if ((c == ' ' || c == '\t') && !quoted) {
      if (in_word) out.push_back(current);
      current.clear();
      in_word = false;
    } else {
      current += c;
      in_word = true;
    }
  }
  if (quoted) return InvalidArgument("unbalanced double quote");
  if (in_word) out.push_back(current);
  return out;
}

Result<Manifest> ReadManifest(const fs::path& path) {
  Manifest manifest;
  std::error_code ec;
  manifest.path = fs::absolute(path, ec).lexically_normal();
  if (!fs::is_regular_file(manifest.path, ec)) {
    return NotFound(fmt::format("manifest '{}' does not exist", path.string()));
  }
  const fs::path base = manifest.path.parent_path();
  const std::string name = manifest.path.string();
  TL_ASSIGN_OR_RETURN(std::string text, ReadFileToString(manifest.path));
  const std::string_view trimmed = Trim(text);
  if (!trimmed.empty() && (trimmed[0] == '[' || trimmed[0] == '{')) {
    TL_ASSIGN_OR_RETURN(Json j, ParseJson(text, name));
    const Json* list = &j;
    if (j.is_object()) {
      auto it = j.find("matches");
      if (it == j.end())
        return ParseError(name + ": a JSON manifest object needs a 'matches' array");
      list = &*it;
    }
    if (!list->is_array()) return ParseError(name + ": 'matches' must be an array");
    int index = 0;
    for (const auto& entry : *list) {
      ++index;
      const std::string where = fmt::format("{}: match {}", name, index);
      if (!entry.is_object()) return ParseError(where + ": expected an object");
      auto text_of = [&](const char* key, bool required) -> Result<std::string> {
        auto it = entry.find(key);
        if (it == entry.end() || it->is_null()) {
          if (required)
            return InvalidArgument(fmt::format("{}: field '{}' is missing", where, key));
          return std::string();
        }
        if (it->is_string()) return it->get<std::string>();
        if (std::string(key) == "options" && it->is_array()) {
          std::string joined;
          for (const auto& o : *it) {
            if (!o.is_string()) return ParseError(where + ": field 'options': expected strings");
            joined += (joined.empty() ? "\"" : " \"") + o.get<std::string>() + "\"";
          }
          return joined;
        }
        if (std::string(key) == "id" && it->is_number_integer())
          return std::to_string(it->get<long long>());
        return ParseError(fmt::format("{}: field '{}': expected a string", where, key));
      };
      TL_ASSIGN_OR_RETURN(std::string id, text_of("id", true));
      TL_ASSIGN_OR_RETURN(std::string video, text_of("video", true));
      TL_ASSIGN_OR_RETURN(std::string calibration, text_of("calibration", false));
      TL_ASSIGN_OR_RETURN(std::string options, text_of("options", false));
      TL_ASSIGN_OR_RETURN(auto m, MakeMatch(base, where, id, video, calibration, options, index));
      manifest.matches.push_back(std::move(m));
    }
  } else {
    TL_ASSIGN_OR_RETURN(CsvTable table, ParseCsv(text, CsvOptions{}, name));
    TL_ASSIGN_OR_RETURN(size_t id_col, table.RequireColumn("id"));
    TL_ASSIGN_OR_RETURN(size_t video_col, table.RequireColumn("video"));
    const auto calib_col = table.Column("calibration");
    const auto options_col = table.Column("options");
    for (const auto& h : table.header) {
      const std::string col(Trim(h));
      if (col != "id" && col != "video" && col != "calibration" && col != "options") {
        return InvalidArgument(fmt::format(
            "{}: unknown column '{}' (columns: id,video[,calibration][,options])", name, col));
      }
    }
    for (const auto& row : table.rows) {
      const std::string where = table.Where(row);
      TL_ASSIGN_OR_RETURN(auto m, MakeMatch(base, where, row.fields[id_col], row.fields[video_col],
                                            calib_col ? row.fields[*calib_col] : "",
                                            options_col ? row.fields[*options_col] : "", row.line));
      manifest.matches.push_back(std::move(m));
    }
  }
  if (manifest.matches.empty()) return InvalidArgument(name + ": the manifest lists no matches");
  std::set<std::string> seen;
  for (const auto& m : manifest.matches) {
    if (!seen.insert(m.id).second) {
      return InvalidArgument(
          fmt::format("{}: match id '{}' appears twice (line/entry {})", name, m.id, m.line));
    }
  }
  return manifest;
}

}  // namespace touchline::batch
