#include "touchline/pipeline/decode_stage.h"

#include <gtest/gtest.h>

#include "touchline/testing/test_data.h"
#include "touchline/util/log.h"
#include "touchline/video/video_writer.h"

namespace touchline {
namespace {

std::filesystem::path WriteVideo(const std::filesystem::path& dir, cv::Size size, int frames) {
  VideoWriterOptions vo;
  vo.fps = 25;
  const auto path = dir / "clip.mp4";
  auto writer = VideoWriter::Open(path, size, vo);
  EXPECT_TRUE(writer) << writer.error().ToString();
  for (int f = 0; f < frames; ++f)
    EXPECT_TRUE(writer->Write(cv::Mat(size, CV_8UC3, cv::Scalar(f * 10, 100, 50))));
  EXPECT_TRUE(writer->Close());
  return path;
}

TEST(DecodeStage, NominalStopsAtMaxFramesWithIncreasingTimes) {
  const auto dir = testing::TempDir();
  DecodeStageOptions o;
  o.video = WriteVideo(dir, {64, 48}, 10).string();
  o.max_frames = 4;
  auto stage = DecodeStage::Open(o);
  ASSERT_TRUE(stage) << stage.error().ToString();
  EXPECT_FALSE((*stage)->live());
  double last = -1;
  int n = 0;
  while (true) {
    auto f = (*stage)->Next();
    ASSERT_TRUE(f);
    if (!*f) break;
    EXPECT_EQ((*f)->index, n);
    EXPECT_GT((*f)->time_ms, last);
    last = (*f)->time_ms;
    ++n;
  }
  EXPECT_EQ(n, 4);
  EXPECT_EQ((*stage)->frames_read(), 4);
}

// A live file is read at its own rate: 8 frames at 25 fps take at least the
// 7 frame intervals between the first and the last (a lower bound, which
// holds however loaded the machine is), and each frame's arrival is its due
// time on the feed.
TEST(DecodeStage, LiveFileIsPacedByItsTimestamps) {
  const auto dir = testing::TempDir();
  DecodeStageOptions o;
  o.video = WriteVideo(dir, {64, 48}, 8).string();
  o.live = true;
  auto stage = DecodeStage::Open(o);
  ASSERT_TRUE(stage);
  EXPECT_TRUE((*stage)->live());
  const double t0 = MonotonicSeconds();
  double first_arrival = 0, arrival = 0;
  double first_ms = 0, last_ms = 0;
  for (int i = 0; i < 8; ++i) {
    auto f = (*stage)->Next(&arrival);
    ASSERT_TRUE(f && *f);
    if (i == 0) {
      first_arrival = arrival;
      first_ms = (*f)->time_ms;
    }
    last_ms = (*f)->time_ms;
    EXPECT_NEAR(arrival - first_arrival, ((*f)->time_ms - first_ms) / 1000.0, 1e-6);
  }
  EXPECT_GE(MonotonicSeconds() - t0, (last_ms - first_ms) / 1000.0 - 0.002);
  EXPECT_NEAR(last_ms - first_ms, 7 * 40.0, 1.0);
}

TEST(DecodeStage, InvalidInputNamesTheFileAndTheProblem) {
  const auto dir = testing::TempDir();
  DecodeStageOptions o;
  EXPECT_NE(o.Validate().error().message.find("input video"), std::string::npos);
  o.video = (dir / "missing.mp4").string();
  const auto missing = DecodeStage::Open(o);
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("missing.mp4"), std::string::npos);
  o.video = WriteVideo(dir, {64, 48}, 2).string();
  o.min_side_px = 50;
  const auto small = DecodeStage::Open(o);
  ASSERT_FALSE(small);
  EXPECT_NE(small.error().message.find("frames are 64x48 px; analyze needs at least 50x50"),
            std::string::npos);
  o.min_side_px = 32;
  o.max_frames = -1;
  EXPECT_NE(o.Validate().error().message.find("max_frames"), std::string::npos);
}

}  // namespace
}  // namespace touchline
