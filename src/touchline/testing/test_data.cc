#include "touchline/testing/test_data.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "touchline/util/paths.h"

namespace touchline::testing {

std::filesystem::path RequireData(std::string_view relative) {
  auto path = DataPath(relative);
  if (!std::filesystem::exists(path)) {
    ADD_FAILURE() << "required test data is missing: " << path
                  << " (set TOUCHLINE_DATA_DIR to the shared data folder)";
  }
  return path;
}

std::filesystem::path RequireModel(std::string_view relative) {
  auto path = ModelPath(relative);
  if (!std::filesystem::exists(path)) {
    ADD_FAILURE() << "required model is missing: " << path
                  << " (set TOUCHLINE_MODEL_DIR to the shared models folder)";
  }
  return path;
}

std::filesystem::path TempDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "touchline";
  for (char& c : name) {
    if (c == '/') c = '_';
  }
  auto dir = std::filesystem::temp_directory_path() /
             ("touchline_test_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::filesystem::path VideoCorpusDir() {
  const char* binary_dir = std::getenv("TOUCHLINE_BINARY_DIR");
  const std::filesystem::path dir =
      binary_dir ? std::filesystem::path(binary_dir) / "temp" / "video_corpus"
                 : std::filesystem::temp_directory_path() / "touchline_video_corpus";
  // scripts/ of the source tree, found from this file's path.
  const auto script =
      std::filesystem::path(__FILE__).parent_path().parent_path().parent_path().parent_path() /
      "scripts" / "make_video_corpus.sh";
  const auto clip = DataPath("videos/dfl-bundesliga-08fd33_4/08fd33_4.mp4");
  const std::string command =
      "bash '" + script.string() + "' '" + dir.string() + "' '" + clip.string() + "'";
  if (std::system(command.c_str()) != 0) {
    ADD_FAILURE() << "building the video corpus failed: " << command;
  }
  return dir;
}

std::filesystem::path TouchlineBinary() {
  const char* dir = std::getenv("TOUCHLINE_BINARY_DIR");
  std::filesystem::path base = dir ? dir : ".";
  auto path = base / "src" / "touchline" / "exe" / "touchline";
  if (!std::filesystem::exists(path)) {
    ADD_FAILURE() << "touchline binary not found at " << path << " (build target 'touchline' first)";
  }
  return path;
}

CommandResult RunTouchline(const std::string& args) {
  CommandResult r;
  auto dir = std::filesystem::temp_directory_path();
  std::string stem = "touchline_cmd_" + std::to_string(::getpid()) + "_" +
                     std::to_string(reinterpret_cast<std::uintptr_t>(&r));
  auto out_path = dir / (stem + ".out");
  auto err_path = dir / (stem + ".err");
  std::string cmd = TouchlineBinary().string() + " " + args + " >" + out_path.string() + " 2>" +
                    err_path.string() + " </dev/null";
  int status = std::system(cmd.c_str());
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  auto slurp = [](const std::filesystem::path& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  r.out = slurp(out_path);
  r.err = slurp(err_path);
  std::filesystem::remove(out_path);
  std::filesystem::remove(err_path);
  return r;
}

}  // namespace touchline::testing
