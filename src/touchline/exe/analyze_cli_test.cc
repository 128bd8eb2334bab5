// `touchline analyze` as a process: SIGTERM or SIGINT mid-run finalises the
// outputs so far (summary.json "interrupted", rows up to the stop, exit code
// 128 + signal), and a second run into the same --out is refused without
// --overwrite and replaces cleanly with it.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "touchline/testing/test_data.h"
#include "touchline/util/file.h"
#include "touchline/util/json.h"

extern char** environ;

namespace touchline {
namespace {

namespace fs = std::filesystem;

constexpr int kFrames = 3000;

// A long, cheap clip (160x90, two fixed detections a frame): about two
// seconds of analysis, so a signal sent once the first rows are on disk
// lands mid-run.
void WriteLongClip(const fs::path& dir) {
  const std::string command =
      "ffmpeg -nostdin -hide_banner -loglevel error -y -f lavfi -i "
      "testsrc=size=160x90:rate=25 -frames:v " +
      std::to_string(kFrames) + " -c:v mpeg4 '" + (dir / "clip.mkv").string() + "'";
  ASSERT_EQ(std::system(command.c_str()), 0) << "ffmpeg failed (is it installed?): " << command;
  std::string lines;
  for (int f = 0; f < kFrames + 10; ++f) {
    lines += "{\"frame\":" + std::to_string(f) +
             ",\"time_ms\":0,\"width\":160,\"height\":90,\"detections\":["
             "{\"bbox\":[40,36,8,18],\"score\":0.9,\"role\":\"person\"},"
             "{\"bbox\":[96,36,8,18],\"score\":0.9,\"role\":\"person\"}]}\n";
  }
  ASSERT_TRUE(WriteFileAtomic(dir / "detections.jsonl", lines));
}

std::vector<std::string> AnalyzeArgs(const fs::path& dir, const fs::path& out) {
  return {"analyze",
          (dir / "clip.mkv").string(),
          "--out",
          out.string(),
          "--detections",
          (dir / "detections.jsonl").string(),
          "--no-auto-calibration",
          "--no-videos"};
}

pid_t Spawn(std::vector<std::string> args, const fs::path& stderr_path) {
  const std::string binary = testing::TouchlineBinary().string();
  args.insert(args.begin(), binary);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, stderr_path.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, binary.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  EXPECT_EQ(rc, 0) << "cannot start " << binary;
  return rc == 0 ? pid : -1;
}

// frames.csv in the run's staging folder, once it holds rows on disk.
bool FirstRowsWritten(const fs::path& out) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(out, ec)) {
    if (!entry.path().filename().string().starts_with(".touchline-staging-")) continue;
    if (fs::file_size(entry.path() / "frames.csv", ec) > 0 && !ec) return true;
  }
  return false;
}

// Starts analyze, sends `signal_number` once its first rows are on disk and
// returns the exit code.
int InterruptedRun(const fs::path& dir, const fs::path& out, int signal_number,
                   std::vector<std::string> extra) {
  auto args = AnalyzeArgs(dir, out);
  args.insert(args.end(), extra.begin(), extra.end());
  const pid_t pid = Spawn(args, dir / "stderr.txt");
  if (pid < 0) return -1;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  int status = 0;
  bool exited = false;
  while (!FirstRowsWritten(out) && std::chrono::steady_clock::now() < deadline) {
    if (waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  EXPECT_FALSE(exited) << "analyze ended before it could be interrupted: "
                       << ReadFileToString(dir / "stderr.txt").value_or("");
  if (!exited) {
    kill(pid, signal_number);
    waitpid(pid, &status, 0);
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void CheckInterrupted(const fs::path& dir, const fs::path& out, const std::string& signal_name,
                      const std::string& rows_file) {
  const auto json = ReadJsonFile(out / "summary.json");
  ASSERT_TRUE(json) << json.error().ToString();
  EXPECT_EQ((*json)["status"], "interrupted");
  EXPECT_EQ((*json)["reason"], "interrupted by " + signal_name + " (analysis)");
  const long long frame = (*json)["frame"];
  EXPECT_GT(frame, 0);
  EXPECT_LT(frame, kFrames);
  EXPECT_EQ((*json)["frames"], frame);
  // The rows up to the stop, finalised (post-match: linked and smoothed).
  std::ifstream in(out / rows_file);
  std::string line;
  std::getline(in, line);
  long long rows = 0;
  while (std::getline(in, line)) {
    EXPECT_LT(std::stoll(line.substr(0, line.find(','))), frame) << line;
    ++rows;
  }
  EXPECT_GT(rows, 0);
  EXPECT_EQ((*json)["rows"], rows);
  for (const auto& entry : fs::directory_iterator(out)) {
    EXPECT_FALSE(entry.path().filename().string().starts_with(".touchline-staging-"))
        << entry.path();
  }
  const std::string err = ReadFileToString(dir / "stderr.txt").value_or("");
  EXPECT_NE(err.find("interrupted by " + signal_name), std::string::npos) << err;
}

TEST(AnalyzeCli, SigtermMidRunFinalisesAndSaysInterrupted) {
  const fs::path dir = testing::TempDir();
  WriteLongClip(dir);
  const int code = InterruptedRun(dir, dir / "out", SIGTERM, {});
  EXPECT_EQ(code, 128 + SIGTERM);
  CheckInterrupted(dir, dir / "out", "SIGTERM", "tracks.csv");
}

TEST(AnalyzeCli, SigintMidRunRealTimeFinalisesAndSaysInterrupted) {
  const fs::path dir = testing::TempDir();
  WriteLongClip(dir);
  const int code = InterruptedRun(dir, dir / "out", SIGINT, {"--mode", "realtime"});
  EXPECT_EQ(code, 128 + SIGINT);
  CheckInterrupted(dir, dir / "out", "SIGINT", "tracks.csv");
  EXPECT_TRUE(fs::exists(dir / "out" / "soccernet_gsr.json"));
}

TEST(AnalyzeCli, SecondRunIsRefusedWithoutOverwrite) {
  const fs::path dir = testing::TempDir();
  WriteLongClip(dir);
  const fs::path out = dir / "out";
  auto command = [&](const std::string& extra) {
    std::string line;
    for (const auto& a : AnalyzeArgs(dir, out)) {
      if (a != "analyze") line += "'" + a + "' ";
    }
    return testing::RunTouchline("analyze " + line + "--max-frames 20 " + extra);
  };
  auto r = command("");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = command("");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("holds the outputs of another run"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--overwrite"), std::string::npos) << r.err;
  r = command("--overwrite --mode realtime");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto json = ReadJsonFile(out / "summary.json");
  ASSERT_TRUE(json);
  EXPECT_EQ((*json)["status"], "complete");
  EXPECT_EQ((*json)["mode"], "realtime");
  EXPECT_FALSE(fs::exists(out / "tracks_pass1.csv"));  // The post-match run's own file.
}

}  // namespace
}  // namespace touchline
