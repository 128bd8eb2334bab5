#include "touchline/pipeline/write_stage.h"

#include <gtest/gtest.h>

#include "touchline/testing/test_data.h"
#include "touchline/util/file.h"
#include "touchline/util/strings.h"

namespace touchline {
namespace {

FrameWork Frame(int f, bool calibrated) {
  FrameWork w;
  w.frame.index = f;
  w.frame.time_ms = f * 40.0;
  w.cut = f == 2;
  if (calibrated) {
    w.homography = *Homography::FromImageFromPitch(cv::Matx33d(10, 0, 5, 0, 10, 3, 0, 0, 1));
    w.calibration.alignment = 0.8;
  }
  TrackingRow row;
  row.frame = f;
  row.time_ms = w.frame.time_ms;
  row.track_id = 7;
  row.role = Role::kPlayer;
  row.team = "A";
  row.box = Box{10, 20, 10, 30};
  row.foot_px = row.box.FootPoint();
  row.x_m = 1.0 * f;  // 25 m/s would be a sprint; 1 m per 40 ms frame.
  row.y_m = 2.0;
  row.speed_mps = 25.0;
  row.confidence = 0.9;
  w.rows.push_back(row);
  return w;
}

size_t Lines(const std::filesystem::path& path) {
  const auto text = ReadFileToString(path);
  EXPECT_TRUE(text) << path;
  if (!text) return 0;
  size_t n = 0;
  for (const auto& line : Split(*text, '\n')) n += line.empty() ? 0 : 1;
  return n;
}

TEST(WriteStage, NominalPassOneWritesFramesAndRawRows) {
  const auto dir = testing::TempDir();
  WriteStageOptions o;
  o.dir = dir;
  auto stage = WriteStage::Open(o);
  ASSERT_TRUE(stage) << stage.error().ToString();
  for (int f = 0; f < 4; ++f) {
    FrameWork w = Frame(f, f != 1);
    ASSERT_TRUE((*stage)->Process(w));
  }
  ASSERT_TRUE((*stage)->Close());
  ASSERT_TRUE((*stage)->Close());  // Twice is harmless.
  EXPECT_EQ((*stage)->rows_written(), 4);
  EXPECT_EQ(Lines(dir / "frames.csv"), 5u);  // Header + every frame.
  EXPECT_EQ(Lines(dir / "tracks_pass1.csv"), 5u);
  EXPECT_FALSE(std::filesystem::exists(dir / "tracks.csv"));
  // frames.csv says which frames were calibrated and where the cut is.
  auto reader = TrackingStreamReader::Open(dir / "frames.csv", dir / "tracks_pass1.csv");
  ASSERT_TRUE(reader) << reader.error().ToString();
  for (int f = 0; f < 4; ++f) {
    auto read = reader->Next();
    ASSERT_TRUE(read) << read.error().ToString();
    const auto& next = *read;
    ASSERT_TRUE(next);
    EXPECT_EQ(next->first.frame, f);
    EXPECT_EQ(next->first.calibrated, f != 1);
    EXPECT_EQ(next->first.cut, f == 2);
    ASSERT_EQ(next->second.size(), 1u);
    EXPECT_EQ(next->second[0].track_id, 7);
  }
}

TEST(WriteStage, NominalRealTimeWritesTheFinalOutputsAndStatistics) {
  const auto dir = testing::TempDir();
  WriteStageOptions o;
  o.dir = dir;
  o.final_outputs = true;
  o.video_name = "clip.mp4";
  auto stage = WriteStage::Open(o);
  ASSERT_TRUE(stage);
  for (int f = 0; f < 50; ++f) {
    FrameWork w = Frame(f, true);
    ASSERT_TRUE((*stage)->Process(w));
  }
  ASSERT_TRUE((*stage)->Close());
  for (const char* file : {"tracks.csv", "mot_results.txt", "soccernet_gsr.json", "frames.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / file)) << file;
  }
  EXPECT_EQ(Lines(dir / "tracks.csv"), 51u);
  const auto& p = (*stage)->players().at(7);
  EXPECT_EQ(p.frames, 50);
  EXPECT_NEAR(p.distance_m, 49.0, 1e-6);  // 1 m a frame, 49 steps.
  EXPECT_EQ(p.sprints, 1);                // 25 m/s for 2 s: one sprint (>= 7 m/s for >= 1 s).
}

TEST(WriteStage, InvalidInputNamesTheFile) {
  const auto dir = testing::TempDir();
  WriteStageOptions o;
  EXPECT_NE(o.Validate().error().message.find("output folder"), std::string::npos);
  o.dir = dir / "no" / "such" / "folder";
  const auto missing = WriteStage::Open(o);
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("frames.csv"), std::string::npos);
}

}  // namespace
}  // namespace touchline
