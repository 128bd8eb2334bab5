// Test helpers for real data under ../shared (or TOUCHLINE_DATA_DIR /
// TOUCHLINE_MODEL_DIR). A test whose data is missing fails with a message
// naming the path; it never passes by returning early.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

namespace touchline::testing {

// Path to shared data; ADD_FAILURE()s (so the test fails) when it is missing.
std::filesystem::path RequireData(std::string_view relative);
std::filesystem::path RequireModel(std::string_view relative);
// A fresh, empty temporary directory unique to the running test.
std::filesystem::path TempDir();
// The robustness corpus of broken and unusual videos, built from the shared
// DFL clip by scripts/make_video_corpus.sh (once per build folder, under
// TOUCHLINE_BINARY_DIR/temp/video_corpus). ADD_FAILURE()s when it cannot
// be built (no ffmpeg, no shared clip).
std::filesystem::path VideoCorpusDir();
// Path of the built `touchline` binary (for whole-command tests).
std::filesystem::path TouchlineBinary();

struct CommandResult {
  int exit_code = -1;
  std::string out;  // stdout
  std::string err;  // stderr
};
// Runs `touchline ARGS` (args are passed through the shell unquoted; quote
// them yourself when needed) and captures exit code, stdout and stderr.
CommandResult RunTouchline(const std::string& args);

}  // namespace touchline::testing
