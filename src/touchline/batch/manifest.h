// The manifest of `touchline batch` (doc/formats.md, "batch manifest"): the
// matches of a season, one unit of work each. CSV with a header (columns
// id,video[,calibration][,options]) or JSON (an array of objects with the
// same keys, or {"matches": [...]}). Relative paths are relative to the
// manifest's folder; `options` holds extra `analyze` flags for that match,
// split on spaces (double quotes keep a value with spaces together).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "touchline/util/status.h"

namespace touchline::batch {

struct ManifestMatch {
  std::string id;               // Folder name under ROOT: [A-Za-z0-9._-], not starting with '.'.
  std::filesystem::path video;  // Absolute.
  std::filesystem::path calibration;  // Absolute; empty: none.
  std::vector<std::string> options;   // Extra analyze flags.
  int line = 0;                       // Manifest line (CSV) or 1-based entry (JSON), for messages.
};

struct Manifest {
  std::filesystem::path path;  // Absolute.
  std::vector<ManifestMatch> matches;
};

// Reads and checks a manifest: every id valid and unique, every video and
// calibration file present, no option that batch itself decides (--out,
// --overwrite, --json, a second video). Errors name the file, the line or
// entry and the field.
Result<Manifest> ReadManifest(const std::filesystem::path& path);

// Splits an options field into flags: spaces separate, double quotes group.
Result<std::vector<std::string>> SplitOptions(std::string_view text);

}  // namespace touchline::batch
