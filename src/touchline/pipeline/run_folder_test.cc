#include "touchline/pipeline/run_folder.h"

#include <csignal>
#include <filesystem>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "touchline/pipeline/run_status.h"
#include "touchline/testing/test_data.h"
#include "touchline/util/file.h"

namespace touchline {
namespace {

namespace fs = std::filesystem;

std::set<std::string> Names(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir))
    names.insert(entry.path().filename().string());
  return names;
}

std::string Read(const fs::path& path) { return ReadFileToString(path).value_or("<missing>"); }

TEST(RunFolder, NominalStagesThenPublishes) {
  const fs::path out = testing::TempDir() / "out";
  auto folder = RunFolder::Open(out, false);
  ASSERT_TRUE(folder) << folder.error().ToString();
  const fs::path staging = folder->staging_dir();
  EXPECT_EQ(staging.parent_path(), out);
  EXPECT_TRUE(staging.filename().string().starts_with(kStagingPrefix));
  ASSERT_TRUE(WriteFileAtomic(staging / "tracks.csv", "rows"));
  ASSERT_TRUE(WriteFileAtomic(staging / "summary.json", "{}"));
  ASSERT_TRUE(WriteFileAtomic(staging / "soccernet_gsr.images.part", "x"));
  // Nothing appears in the output folder before the end of the run.
  EXPECT_EQ(Names(out), std::set<std::string>{staging.filename().string()});
  ASSERT_TRUE(folder->Publish());
  EXPECT_EQ(Names(out), (std::set<std::string>{"summary.json", "tracks.csv"}));
  EXPECT_EQ(Read(out / "tracks.csv"), "rows");
}

TEST(RunFolder, RefusesTheOutputsOfAnotherRun) {
  const fs::path out = testing::TempDir();
  ASSERT_TRUE(WriteFileAtomic(out / "summary.json", "{\"run\": 1}"));
  ASSERT_TRUE(WriteFileAtomic(out / "clip.mp4", "the user's video"));
  auto folder = RunFolder::Open(out, false);
  ASSERT_FALSE(folder);
  EXPECT_NE(folder.error().message.find("holds the outputs of another run (summary.json)"),
            std::string::npos)
      << folder.error().message;
  EXPECT_NE(folder.error().message.find("--overwrite"), std::string::npos);
  // Refused means untouched: no staging folder is left behind.
  EXPECT_EQ(Names(out), (std::set<std::string>{"clip.mp4", "summary.json"}));
  // A folder with only the user's own files is fine.
  fs::remove(out / "summary.json");
  EXPECT_TRUE(RunFolder::Open(out, false));
}

// --overwrite replaces exactly analyze's outputs: the earlier run's files
// that this run does not write go too (the folder holds one run), the
// user's own files stay.
TEST(RunFolder, OverwriteReplacesOnlyAnalyzeOutputs) {
  const fs::path out = testing::TempDir();
  for (const char* name : {"tracks.csv", "tracks_pass1.csv", "annotated.mp4", "summary.json"}) {
    ASSERT_TRUE(WriteFileAtomic(out / name, "old"));
  }
  ASSERT_TRUE(WriteFileAtomic(out / "notes.txt", "mine"));
  ASSERT_TRUE(WriteFileAtomic(out / "clip.mp4", "mine"));
  auto folder = RunFolder::Open(out, true);
  ASSERT_TRUE(folder) << folder.error().ToString();
  ASSERT_TRUE(WriteFileAtomic(folder->staging_dir() / "tracks.csv", "new"));
  ASSERT_TRUE(WriteFileAtomic(folder->staging_dir() / "summary.json", "new"));
  ASSERT_TRUE(folder->Publish());
  EXPECT_EQ(Names(out),
            (std::set<std::string>{"clip.mp4", "notes.txt", "summary.json", "tracks.csv"}));
  EXPECT_EQ(Read(out / "tracks.csv"), "new");
  EXPECT_EQ(Read(out / "summary.json"), "new");
  EXPECT_EQ(Read(out / "notes.txt"), "mine");
}

TEST(RunFolder, SecondConcurrentRunIsRefused) {
  const fs::path out = testing::TempDir();
  auto first = RunFolder::Open(out, true);
  ASSERT_TRUE(first) << first.error().ToString();
  auto second = RunFolder::Open(out, true);
  ASSERT_FALSE(second);
  EXPECT_NE(second.error().message.find("another touchline analyze is writing into"),
            std::string::npos)
      << second.error().message;
}

TEST(RunFolder, DiscardLeavesTheFolderAsItWas) {
  const fs::path base = testing::TempDir();
  {
    auto folder = RunFolder::Open(base / "new", false);
    ASSERT_TRUE(folder);
    ASSERT_TRUE(WriteFileAtomic(folder->staging_dir() / "frames.csv", "header"));
    folder->Discard();
  }
  EXPECT_FALSE(fs::exists(base / "new"));
  ASSERT_TRUE(WriteFileAtomic(base / "kept" / "notes.txt", "mine"));
  auto folder = RunFolder::Open(base / "kept", false);
  ASSERT_TRUE(folder);
  folder->Discard();
  EXPECT_EQ(Names(base / "kept"), std::set<std::string>{"notes.txt"});
}

// A run that was killed leaves its staging folder; the next run keeps it
// (it may hold the only copy of the work) and is not blocked by it.
TEST(RunFolder, StagingOfAKilledRunIsKept) {
  const fs::path out = testing::TempDir();
  const fs::path stale = out / (std::string(kStagingPrefix) + "999999-abcdef");
  ASSERT_TRUE(WriteFileAtomic(stale / "tracks_pass1.csv", "rows of a killed run"));
  auto folder = RunFolder::Open(out, false);
  ASSERT_TRUE(folder) << folder.error().ToString();
  ASSERT_TRUE(WriteFileAtomic(folder->staging_dir() / "summary.json", "{}"));
  ASSERT_TRUE(folder->Publish());
  EXPECT_EQ(Read(stale / "tracks_pass1.csv"), "rows of a killed run");
  EXPECT_TRUE(fs::exists(out / "summary.json"));
}

TEST(RunFolder, InvalidInputOutIsAFile) {
  const fs::path file = testing::TempDir() / "out.txt";
  ASSERT_TRUE(WriteFileAtomic(file, "x"));
  auto folder = RunFolder::Open(file, false);
  ASSERT_FALSE(folder);
  EXPECT_NE(folder.error().message.find("out.txt' is a file"), std::string::npos);
}

TEST(RunStatus, RoundTripAndSummaryKeys) {
  for (auto s : {RunStatus::kComplete, RunStatus::kFailed, RunStatus::kInterrupted}) {
    EXPECT_EQ(RunStatusFromString(ToString(s)), s);
  }
  EXPECT_FALSE(RunStatusFromString("done"));
  OrderedJson j;
  WriteRunOutcome({}, &j);
  EXPECT_EQ(j.dump(), "{\"status\":\"complete\"}");
  StopFlag stop{0};
  RunOutcome outcome;
  EXPECT_FALSE(CheckStop(&stop, "analysis", 3, &outcome));
  EXPECT_FALSE(CheckStop(nullptr, "analysis", 3, &outcome));
  stop = SIGTERM;
  EXPECT_TRUE(CheckStop(&stop, "analysis", 7, &outcome));
  EXPECT_TRUE(CheckStop(&stop, "rendering", 9, &outcome));  // The first stop's place is kept.
  WriteRunOutcome(outcome, &j);
  EXPECT_EQ(j["status"], "interrupted");
  EXPECT_EQ(j["reason"], "interrupted by SIGTERM (analysis)");
  EXPECT_EQ(j["frame"], 7);
  DecodeReport report;
  report.timestamp_repairs[TimestampRepairKind::kZero] = 2;
  report.decode_errors = 5;
  WriteDecodeReport(report, &j);
  EXPECT_EQ(j["timestamp_repairs"]["total"], 2);
  EXPECT_EQ(j["timestamp_repairs"]["zero"], 2);
  EXPECT_EQ(j["timestamp_repairs"]["jump"], 0);
  EXPECT_EQ(j["decode_errors"], 5);
  EXPECT_EQ(j["truncated"], false);
}

}  // namespace
}  // namespace touchline
