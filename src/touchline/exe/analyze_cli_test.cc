// `touchline analyze` as a process: SIGTERM or SIGINT mid-run finalises the
// outputs so far (summary.json "interrupted", rows up to the stop, exit code
// 128 + signal), and a second run into the same --out is refused without
// --overwrite and replaces cleanly with it. Checkpoints: a run SIGKILLed
// after a checkpoint (on the shared DFL clip, with the real detector, pitch
// calibration, tracker, team and ball stages) resumed with --resume gives
// byte for byte the rows of an uninterrupted run; so does a run stopped by
// SIGTERM (a reboot); a resume that does not match is refused naming what
// differs, and leaves the earlier run's files as they were.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>
#include <vector>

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

// The staging folder of the run writing into `out` (empty when none).
fs::path StagingDir(const fs::path& out) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(out, ec)) {
    if (entry.path().filename().string().starts_with(".touchline-staging-")) return entry.path();
  }
  return {};
}

// The manifest (second line) of a checkpoint file; null when unreadable.
Json CheckpointManifest(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::string magic, line;
  if (!std::getline(in, magic) || !std::getline(in, line)) return nullptr;
  try {
    return Json::parse(line);
  } catch (const std::exception&) {
    return nullptr;
  }
}

// Starts analyze and sends it `signal_number` (SIGKILL: killed) once its
// staging folder holds a checkpoint and rows of frames after it have
// reached the disk (tracks_pass1.csv longer than the checkpoint says), so
// the resumed run has rows to cut back and frames to do again. Returns the
// checkpoint's manifest as it was when the process was signalled.
Json SignalledRun(const fs::path& dir, const std::vector<std::string>& args,
                  int signal_number = SIGKILL) {
  const pid_t pid = Spawn(args, dir / "killed_stderr.txt");
  if (pid < 0) return nullptr;
  const fs::path out = args[3];
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(300);
  int status = 0;
  bool exited = false;
  Json manifest;
  while (std::chrono::steady_clock::now() < deadline) {
    if (waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    const fs::path staging = StagingDir(out);
    std::error_code ec;
    if (!staging.empty() && fs::exists(staging / "checkpoint.bin", ec)) {
      manifest = CheckpointManifest(staging / "checkpoint.bin");
      const auto rows = fs::file_size(staging / "tracks_pass1.csv", ec);
      if (manifest.is_object() && !ec &&
          rows > manifest.value("tracks_pass1_csv_bytes", static_cast<uint64_t>(0))) {
        kill(pid, signal_number);
        waitpid(pid, &status, 0);
        break;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_FALSE(exited) << "analyze ended before it could be killed: "
                       << ReadFileToString(dir / "killed_stderr.txt").value_or("");
  if (signal_number == SIGKILL) {
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "status " << status;
    // The checkpoint may have been replaced between the read and the kill.
    return CheckpointManifest(StagingDir(out) / "checkpoint.bin");
  }
  // Finalised as "interrupted": the outputs and the checkpoint in --out.
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 128 + signal_number)
      << "status " << status << ": " << ReadFileToString(dir / "killed_stderr.txt").value_or("");
  return CheckpointManifest(out / "checkpoint.bin");
}

std::string CommandLine(const std::vector<std::string>& args, const std::string& extra = "") {
  std::string line;
  for (const auto& a : args) line += "'" + a + "' ";
  return line + extra;
}

void ExpectSameFiles(const fs::path& a, const fs::path& b, const std::vector<std::string>& names) {
  for (const auto& name : names) {
    const auto x = ReadFileToString(a / name);
    const auto y = ReadFileToString(b / name);
    ASSERT_TRUE(x && y) << name;
    EXPECT_GT(x->size(), 100u) << name;
    EXPECT_TRUE(*x == *y) << name << " differs between " << a << " (" << x->size() << " bytes) and "
                          << b << " (" << y->size() << " bytes)";
  }
}

void ExpectResumedComplete(const fs::path& out, long long frames, long long resumed_from) {
  const auto json = ReadJsonFile(out / "summary.json");
  ASSERT_TRUE(json) << json.error().ToString();
  EXPECT_EQ((*json)["status"], "complete");
  EXPECT_EQ((*json)["frames"], frames);
  EXPECT_EQ((*json)["checkpoints"]["resumed_from_frame"], resumed_from);
  EXPECT_TRUE(StagingDir(out).empty());
  EXPECT_FALSE(fs::exists(out / "checkpoint.bin"));  // Complete: nothing left to resume.
}

const std::vector<std::string> kRowFiles = {"tracks.csv", "tracks_pass1.csv", "frames.csv",
                                            "mot_results.txt", "soccernet_gsr.json"};

// The real pipeline on real video: the DFL clip's first 20 frames with
// the shipped detector at 10 Hz (boxes carried by flow in between),
// calibration from the image, ByteTrack, team colours and the Kalman ball
// tracker with its detection window (the team colours are fitted at frame
// 18, after the kill); a checkpoint every 3 frames (0.12 s of 25 fps video).
TEST(AnalyzeCli, SigkilledRunResumedGivesTheRowsOfAnUninterruptedRun) {
  const fs::path dir = testing::TempDir();
  const fs::path clip = testing::RequireData("videos/dfl-bundesliga-08fd33_4/08fd33_4.mp4");
  auto args = [&](const fs::path& out) {
    return std::vector<std::string>{
        "analyze", clip.string(),        "--out", out.string(), "--max-frames", "20", "--size",
        "640x352", "--checkpoint-every", "0.12",  "--no-videos"};
  };
  auto whole = testing::RunTouchline(CommandLine(args(dir / "whole")));
  ASSERT_EQ(whole.exit_code, 0) << whole.err;

  const Json manifest = SignalledRun(dir, args(dir / "resumed"));
  ASSERT_TRUE(manifest.is_object());
  const long long at = manifest["frames"];
  EXPECT_GT(at, 0);
  EXPECT_LT(at, 20);
  auto resumed = testing::RunTouchline(CommandLine(args(dir / "resumed"), "--resume"));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("resume: continuing after frame " + std::to_string(at)),
            std::string::npos)
      << resumed.err;
  ExpectSameFiles(dir / "whole", dir / "resumed", kRowFiles);
  ExpectSameFiles(dir / "whole", dir / "resumed", {"events.csv", "events.json"});
  ExpectResumedComplete(dir / "resumed", 20, at);
  const auto whole_json = ReadJsonFile(dir / "whole" / "summary.json");
  const auto resumed_json = ReadJsonFile(dir / "resumed" / "summary.json");
  ASSERT_TRUE(whole_json && resumed_json);
  for (const char* key : {"rows", "detector_runs", "calibrated_frames", "cuts", "carried_boxes",
                          "auto_calibration", "players", "teams"}) {
    EXPECT_EQ((*whole_json)[key], (*resumed_json)[key]) << key;
  }
}

// Stopped as at a reboot (SIGTERM): the run finalises as "interrupted"
// with its checkpoint beside the outputs, and --resume continues from it.
TEST(AnalyzeCli, SigtermedRunResumedGivesTheRowsOfAnUninterruptedRun) {
  const fs::path dir = testing::TempDir();
  WriteLongClip(dir);
  auto args = [&](const fs::path& out) {
    auto a = AnalyzeArgs(dir, out);
    a.insert(a.end(), {"--checkpoint-every", "1", "--max-frames", "600"});
    return a;
  };
  auto whole = testing::RunTouchline(CommandLine(args(dir / "whole")));
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const Json manifest = SignalledRun(dir, args(dir / "out"), SIGTERM);
  ASSERT_TRUE(manifest.is_object());
  const auto json = ReadJsonFile(dir / "out" / "summary.json");
  ASSERT_TRUE(json);
  EXPECT_EQ((*json)["status"], "interrupted");
  // A run without --resume is refused, and told how to continue.
  auto again = testing::RunTouchline(CommandLine(args(dir / "out")));
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.err.find("use --resume to continue it"), std::string::npos) << again.err;
  auto resumed = testing::RunTouchline(CommandLine(args(dir / "out"), "--resume"));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  ExpectSameFiles(dir / "whole", dir / "out", kRowFiles);
  ExpectResumedComplete(dir / "out", 600, manifest["frames"]);
}

TEST(AnalyzeCli, ResumeRefusesWhatDoesNotMatchAndKeepsTheRun) {
  const fs::path dir = testing::TempDir();
  WriteLongClip(dir);
  const fs::path out = dir / "out";
  const auto base = AnalyzeArgs(dir, out);
  auto args = base;
  args.insert(args.end(), {"--checkpoint-every", "1", "--max-frames", "600"});
  const Json manifest = SignalledRun(dir, args);
  ASSERT_TRUE(manifest.is_object());
  const fs::path staging = StagingDir(out);
  ASSERT_FALSE(staging.empty());
  auto snapshot = [&] {
    std::map<std::string, std::string> files;
    for (const auto& e : fs::directory_iterator(staging)) {
      files[e.path().filename().string()] = ReadFileToString(e.path()).value_or("?");
    }
    return files;
  };
  const auto before = snapshot();
  auto refused = [&](const std::string& line, const std::string& expected) {
    auto r = testing::RunTouchline(line);
    EXPECT_NE(r.exit_code, 0) << line;
    EXPECT_NE(r.err.find(expected), std::string::npos) << line << "\n" << r.err;
    EXPECT_TRUE(snapshot() == before) << "the run to resume changed: " << line;
  };
  refused(CommandLine(args, "--resume --detection-hz 5"), "detection_hz: checkpoint 10.0, now 5.0");
  refused(CommandLine(args, "--resume --max-frames 100"), "max_frames: checkpoint 600, now 100");
  refused(CommandLine(args, "--resume --overwrite"), "give one");
  // Another input: the detections file with one box moved.
  std::string other = ReadFileToString(dir / "detections.jsonl").value();
  other.replace(other.find("[40,36,8,18]"), 12, "[41,36,8,18]");
  ASSERT_TRUE(WriteFileAtomic(dir / "other.jsonl", other));
  auto moved = args;
  moved[5] = (dir / "other.jsonl").string();
  refused(CommandLine(moved, "--resume"), "detections: checkpoint {");
  // A damaged checkpoint: refused, not misread.
  {
    std::string bytes = before.at("checkpoint.bin");
    bytes[bytes.size() - 3] ^= 0x5a;
    ASSERT_TRUE(
        WriteFileAtomic(dir / "damaged" / ".touchline-staging-1-x" / "checkpoint.bin", bytes));
    for (const char* name : {"frames.csv", "tracks_pass1.csv"}) {
      fs::copy_file(staging / name, dir / "damaged" / ".touchline-staging-1-x" / name);
    }
    auto damaged = args;
    damaged[3] = (dir / "damaged").string();
    auto r = testing::RunTouchline(CommandLine(damaged, "--resume"));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("is damaged"), std::string::npos) << r.err;
    EXPECT_TRUE(fs::exists(dir / "damaged" / ".touchline-staging-1-x" / "checkpoint.bin"));
  }
  // Row files shorter than the checkpoint says (a disk that lost them):
  // refused, not continued with a hole.
  {
    const fs::path copy = dir / "short" / ".touchline-staging-1-x";
    fs::create_directories(copy);
    for (const char* name : {"checkpoint.bin", "frames.csv", "tracks_pass1.csv"}) {
      fs::copy_file(staging / name, copy / name);
    }
    fs::resize_file(copy / "tracks_pass1.csv", 10);
    auto shorter = args;
    shorter[3] = (dir / "short").string();
    auto r = testing::RunTouchline(CommandLine(shorter, "--resume"));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("tracks_pass1.csv' is 10 bytes"), std::string::npos) << r.err;
    EXPECT_EQ(fs::file_size(copy / "tracks_pass1.csv"), 10u);
  }
  // Nothing to resume: an empty folder, and a complete run.
  auto empty = args;
  empty[3] = (dir / "empty").string();
  refused(CommandLine(empty, "--resume"), "nothing to resume");
  // The matching resume continues, and the run is complete.
  auto r = testing::RunTouchline(CommandLine(args, "--resume"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ExpectResumedComplete(out, 600, manifest["frames"]);
  r = testing::RunTouchline(CommandLine(args, "--resume"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("it holds a complete run"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace touchline
