// `analyze` on the robustness corpus (scripts/make_video_corpus.sh) and its
// run-folder guarantees: every broken or unusual video ends "complete" with
// the repairs counted in summary.json, or with an error naming the file and
// the problem; a failed run keeps its rows and says "failed"; a second run
// into the same folder is refused unless overwriting. Detections come from a
// file (two fixed boxes a frame), so no detector runs.
#include <filesystem>
#include <fstream>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "touchline/detect/detections_file.h"
#include "touchline/pipeline/analyze.h"
#include "touchline/pipeline/run_folder.h"
#include "touchline/testing/test_data.h"
#include "touchline/track/tracking_table.h"
#include "touchline/util/file.h"

namespace touchline {
namespace {

namespace fs = std::filesystem;

// Two people standing still, boxes relative to the frame size, on frames
// 0..frames-1.
fs::path WriteDetections(const fs::path& dir, int frames, int width_px, int height_px) {
  std::vector<FrameDetections> all;
  for (int f = 0; f < frames; ++f) {
    FrameDetections fd;
    fd.frame = f;
    fd.width_px = width_px;
    fd.height_px = height_px;
    for (double x : {0.25, 0.6}) {
      const Box box{x * width_px, 0.4 * height_px, 0.04 * width_px + 2, 0.2 * height_px + 4};
      fd.detections.push_back({box, 0.9f, Role::kPerson, 0});
    }
    all.push_back(fd);
  }
  const fs::path path = dir / "detections.jsonl";
  EXPECT_TRUE(WriteDetectionsFile(path, all));
  return path;
}

AnalyzeOptions CorpusOptions(const std::string& name, const fs::path& out) {
  AnalyzeOptions o;
  o.video = (testing::VideoCorpusDir() / name).string();
  o.out_dir = out.string();
  o.auto_calibration = false;
  o.write_videos = false;
  o.team_fit_samples = 10;
  o.team_fit_min_frames = 3;
  // More lines than any corpus clip has frames: the file may outlast the video.
  o.detections = WriteDetections(out.parent_path(), 400, 320, 180).string();
  return o;
}

std::set<std::string> Names(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir))
    names.insert(entry.path().filename().string());
  return names;
}

bool HasStagingFolder(const fs::path& dir) {
  for (const auto& name : Names(dir)) {
    if (name.starts_with(kStagingPrefix)) return true;
  }
  return false;
}

// The failure: OpenCV reports 0 ms for the last frames of the libx264
// re-encode of the DFL clip, and analyze used to stop there with "frame time
// 0 ms is not after the previous frame's".
TEST(AnalyzeCorpus, ZeroTimestampAtTheLastFrameCompletes) {
  const fs::path out = testing::TempDir() / "out";
  const auto summary = RunAnalyze(CorpusOptions("pts_zero_end.mp4", out));
  ASSERT_TRUE(summary) << summary.error().ToString();
  const auto json = ReadJsonFile(out / "summary.json");
  ASSERT_TRUE(json) << json.error().ToString();
  EXPECT_EQ((*json)["status"], "complete");
  EXPECT_FALSE(json->contains("reason"));
  EXPECT_GE((*json)["timestamp_repairs"]["total"].get<int>(), 1);
  EXPECT_EQ((*json)["timestamp_repairs"]["zero"], 2);
  EXPECT_EQ((*json)["decode_errors"], 0);
  EXPECT_EQ((*json)["truncated"], false);
  EXPECT_EQ((*json)["frames"], 169);
  EXPECT_NEAR((*json)["duration_s"].get<double>(), 169 * 0.04, 1e-6);
  EXPECT_GT((*json)["rows"].get<int>(), 0);
  // The repaired frames carry the times they should have had.
  const auto rows = ReadTrackingCsv(out / "tracks.csv");
  ASSERT_TRUE(rows) << rows.error().ToString();
  bool last_seen = false;
  for (const auto& r : *rows) {
    if (r.frame == 168) {
      EXPECT_NEAR(r.time_ms, 6720.0, 0.5);
      last_seen = true;
    }
  }
  EXPECT_TRUE(last_seen);
  EXPECT_FALSE(HasStagingFolder(out));
}

struct CorpusCase {
  std::string file;
  long long frames;         // -1: a range, checked with the decode errors.
  long long repairs;        // timestamp_repairs.total
  long long decode_errors;  // -1: at least one
  bool truncated;
  bool videos = false;  // Also run the render pass (it decodes the file again).
};

// Test names and failure messages show the file, not the struct's bytes.
void PrintTo(const CorpusCase& c, std::ostream* os) { *os << c.file; }

class AnalyzeCorpusCase : public ::testing::TestWithParam<CorpusCase> {};

TEST_P(AnalyzeCorpusCase, CompletesWithItsCounts) {
  const CorpusCase& c = GetParam();
  const fs::path out = testing::TempDir() / "out";
  AnalyzeOptions o = CorpusOptions(c.file, out);
  o.write_videos = c.videos;
  const auto summary = RunAnalyze(o);
  ASSERT_TRUE(summary) << summary.error().ToString();
  const auto json = ReadJsonFile(out / "summary.json");
  ASSERT_TRUE(json) << json.error().ToString();
  EXPECT_EQ((*json)["status"], "complete");
  EXPECT_EQ((*json)["timestamp_repairs"]["total"], c.repairs);
  EXPECT_EQ((*json)["truncated"], c.truncated);
  const long long frames = (*json)["frames"];
  if (c.decode_errors >= 0) {
    EXPECT_EQ((*json)["decode_errors"], c.decode_errors);
  } else {
    // Every frame the container declares is either analysed or counted.
    EXPECT_GE((*json)["decode_errors"].get<long long>(), 1);
    EXPECT_EQ(frames + (*json)["decode_errors"].get<long long>(), 25);
  }
  if (c.frames >= 0) {
    EXPECT_EQ(frames, c.frames);
  }
  // frames.csv: one line per analysed frame, times strictly increasing.
  std::ifstream in(out / "frames.csv");
  std::string line;
  std::getline(in, line);
  double previous_ms = -1e18;
  long long lines = 0;
  while (std::getline(in, line)) {
    const double t = std::stod(line.substr(line.find(',') + 1));
    EXPECT_GT(t, previous_ms) << line;
    previous_ms = t;
    ++lines;
  }
  EXPECT_EQ(lines, frames);
  if (c.videos) {
    EXPECT_TRUE(fs::exists(out / "annotated.mp4"));
  }
  EXPECT_FALSE(HasStagingFolder(out));
}

INSTANTIATE_TEST_SUITE_P(Corpus, AnalyzeCorpusCase,
                         ::testing::Values(CorpusCase{"pts_repeated_end.mkv", 12, 1, 0, false},
                                           CorpusCase{"pts_repeated_mid.mkv", 12, 1, 0, false},
                                           CorpusCase{"pts_reset_mid.ts", 16, 1, 0, false},
                                           CorpusCase{"pts_jump_mid.ts", 16, 1, 0, false},
                                           CorpusCase{"vfr.mkv", 12, 0, 0, false},
                                           CorpusCase{"wrong_rate.mkv", 12, 0, 0, false},
                                           // The last frames before the cut come without a PTS
                                           // (zero 2) and the cut packet fails to decode.
                                           CorpusCase{"truncated.mp4", 15, 2, 1, true, true},
                                           CorpusCase{"corrupt_mid.mp4", -1, 2, -1, false, true},
                                           CorpusCase{"size_853x480.mp4", 6, 2, 0, false},
                                           CorpusCase{"size_7680x128.mp4", 6, 2, 0, false},
                                           CorpusCase{"rotated_90.mp4", 6, 2, 0, false},
                                           CorpusCase{"interlaced.mkv", 12, 0, 0, false}),
                         [](const ::testing::TestParamInfo<CorpusCase>& info) {
                           std::string name = info.param.file;
                           for (char& ch : name) {
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           }
                           return name;
                         });

// Files that hold no analysable video: an error naming the file and the
// problem, and the output folder is left as it was (not even created).
TEST(AnalyzeCorpus, InvalidInputNamesTheFileAndTheProblem) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"audio_only.mp4", "no decodable video stream"},
      {"zero_length.mp4", "empty file (0 bytes)"},
      {"not_video.mp4", "a text file, not a video"},
      {"size_1x1.mp4", "frames are 1x1 px; analyze needs at least 32x32"},
  };
  for (const auto& [file, problem] : cases) {
    SCOPED_TRACE(file);
    const fs::path out = testing::TempDir() / "out";
    const auto summary = RunAnalyze(CorpusOptions(file, out));
    ASSERT_FALSE(summary);
    EXPECT_NE(summary.error().message.find(file), std::string::npos) << summary.error().message;
    EXPECT_NE(summary.error().message.find(problem), std::string::npos) << summary.error().message;
    EXPECT_FALSE(fs::exists(out));
  }
}

// The detections file ends at frame 8 of 12: the run fails there, and still
// leaves the rows of frames 0-7 and a summary.json that says so.
TEST(RunAnalyze, FailedRunKeepsItsRowsAndSaysFailed) {
  for (AnalyzeMode mode : {AnalyzeMode::kPostMatch, AnalyzeMode::kRealTime}) {
    SCOPED_TRACE(std::string(ToString(mode)));
    const fs::path dir = testing::TempDir();
    AnalyzeOptions o = CorpusOptions("pts_repeated_mid.mkv", dir / "out");
    o.mode = mode;
    o.detections = WriteDetections(dir, 8, 320, 180).string();
    const auto summary = RunAnalyze(o);
    ASSERT_FALSE(summary);
    EXPECT_NE(summary.error().message.find("no detections for frame 8"), std::string::npos)
        << summary.error().message;
    EXPECT_NE(summary.error().message.find("summary.json says \"failed\""), std::string::npos)
        << summary.error().message;
    const fs::path out = dir / "out";
    const auto json = ReadJsonFile(out / "summary.json");
    ASSERT_TRUE(json) << json.error().ToString();
    EXPECT_EQ((*json)["status"], "failed");
    EXPECT_NE((*json)["reason"].get<std::string>().find("detections.jsonl"), std::string::npos);
    EXPECT_EQ((*json)["frame"], 8);
    EXPECT_EQ((*json)["frames"], 8);
    EXPECT_EQ((*json)["timestamp_repairs"]["repeated"], 1);
    // Post-match: pass one's rows (its later passes never ran); real time:
    // the rows as written, in every streamed format.
    const fs::path rows_file =
        out / (mode == AnalyzeMode::kPostMatch ? "tracks_pass1.csv" : "tracks.csv");
    const auto rows = ReadTrackingCsv(rows_file);
    ASSERT_TRUE(rows) << rows.error().ToString();
    EXPECT_GT(rows->size(), 0u);
    for (const auto& r : *rows) EXPECT_LT(r.frame, 8);
    EXPECT_TRUE(fs::exists(out / "frames.csv"));
    if (mode == AnalyzeMode::kRealTime) {
      EXPECT_TRUE(fs::exists(out / "mot_results.txt"));
    }
    for (const auto& name : Names(out)) {
      EXPECT_FALSE(name.ends_with(".part")) << name;
      EXPECT_FALSE(name.starts_with(kStagingPrefix)) << name;
    }
  }
}

TEST(RunAnalyze, SecondRunIsRefusedUnlessOverwrite) {
  const fs::path dir = testing::TempDir();
  const fs::path out = dir / "out";
  AnalyzeOptions o = CorpusOptions("vfr.mkv", out);
  ASSERT_TRUE(RunAnalyze(o));
  ASSERT_TRUE(WriteFileAtomic(out / "notes.txt", "the user's own file"));
  const auto first_summary = ReadFileToString(out / "summary.json");
  ASSERT_TRUE(first_summary);

  const auto refused = RunAnalyze(o);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("holds the outputs of another run"), std::string::npos)
      << refused.error().message;
  EXPECT_EQ(ReadFileToString(out / "summary.json").value_or(""), *first_summary);
  EXPECT_FALSE(HasStagingFolder(out));

  // Overwriting with a real-time run: its outputs replace the post-match
  // ones, the post-match-only tracks_pass1.csv goes, the user's file stays.
  o.overwrite = true;
  o.mode = AnalyzeMode::kRealTime;
  const auto replaced = RunAnalyze(o);
  ASSERT_TRUE(replaced) << replaced.error().ToString();
  EXPECT_EQ(Names(out),
            (std::set<std::string>{"frames.csv", "mot_results.txt", "notes.txt",
                                   "soccernet_gsr.json", "summary.json", "tracks.csv"}));
  const auto json = ReadJsonFile(out / "summary.json");
  ASSERT_TRUE(json);
  EXPECT_EQ((*json)["mode"], "realtime");
  EXPECT_EQ(ReadFileToString(out / "notes.txt").value_or(""), "the user's own file");
}

// A stop requested before the first frame leaves nothing (there is nothing
// to keep); mid-run stops by signal are tested on the binary
// (exe/analyze_cli_test.cc).
TEST(RunAnalyze, StopBeforeTheFirstFrame) {
  const fs::path out = testing::TempDir() / "out";
  StopFlag stop{2};
  const auto summary = RunAnalyze(CorpusOptions("vfr.mkv", out), &stop);
  ASSERT_FALSE(summary);
  EXPECT_NE(summary.error().message.find("interrupted before the first frame"), std::string::npos)
      << summary.error().message;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace touchline
