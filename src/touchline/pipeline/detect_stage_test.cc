#include "touchline/pipeline/detect_stage.h"

#include <gtest/gtest.h>

#include "touchline/detect/detections_file.h"
#include "touchline/testing/test_data.h"
#include "touchline/util/file.h"

namespace touchline {
namespace {

// Frame f has one person at x = 10 f and, on even frames, a ball.
std::filesystem::path WriteFile(const std::filesystem::path& dir, int frames) {
  std::vector<FrameDetections> all;
  for (int f = 0; f < frames; ++f) {
    FrameDetections fd;
    fd.frame = f;
    fd.time_ms = f * 40.0;
    fd.width_px = 320;
    fd.height_px = 240;
    fd.detections.push_back({Box{10.0 * f, 50, 10, 30}, 0.9f, Role::kPlayer, 0});
    if (f % 2 == 0) fd.detections.push_back({Box{100, 100, 4, 4}, 0.6f, Role::kBall, 32});
    all.push_back(fd);
  }
  const auto path = dir / "detections.jsonl";
  EXPECT_TRUE(WriteDetectionsFile(path, all));
  return path;
}

FrameWork Work(int index, bool detect) {
  FrameWork w;
  w.frame.index = index;
  w.frame.time_ms = index * 40.0;
  w.frame.image = cv::Mat(240, 320, CV_8UC3, cv::Scalar(0, 128, 0));
  w.plan.detect = detect;
  return w;
}

TEST(DetectStage, NominalFileFollowsTheFramesAndOnlyPlannedFramesAreDetected) {
  const auto dir = testing::TempDir();
  DetectStageOptions o;
  o.detections_file = WriteFile(dir, 6).string();
  auto stage = DetectStage::Create(o);
  ASSERT_TRUE(stage) << stage.error().ToString();
  for (int f = 0; f < 6; ++f) {
    FrameWork w = Work(f, f % 3 == 0);
    ASSERT_TRUE((*stage)->Process(w)) << f;
    EXPECT_EQ(w.detected, f % 3 == 0);
    if (!w.detected) {
      EXPECT_TRUE(w.people.empty());
      continue;
    }
    ASSERT_EQ(w.people.size(), 1u);
    EXPECT_EQ(w.people[0].box.x_px, 10.0 * f);  // This frame's line, not the next one.
    EXPECT_EQ(w.balls.size(), f % 2 == 0 ? 1u : 0u);
  }
  EXPECT_EQ((*stage)->runs(), 2);
}

TEST(DetectStage, SkipsTheLinesOfDroppedFramesOnlyWhenAsked) {
  const auto dir = testing::TempDir();
  DetectStageOptions o;
  o.detections_file = WriteFile(dir, 6).string();
  auto strict = DetectStage::Create(o);
  ASSERT_TRUE(strict);
  FrameWork w = Work(2, true);  // Frames 0 and 1 never arrived.
  const Status gap = (*strict)->Process(w);
  ASSERT_FALSE(gap);
  EXPECT_NE(gap.error().message.find(
                "detections.jsonl:1: detections of frame 0 where frame 2 was expected"),
            std::string::npos)
      << gap.error().message;
  auto live = DetectStage::Create(o);
  ASSERT_TRUE(live);
  (*live)->SkipDroppedFrames(true);
  FrameWork w2 = Work(2, true);
  ASSERT_TRUE((*live)->Process(w2));
  ASSERT_EQ(w2.people.size(), 1u);
  EXPECT_EQ(w2.people[0].box.x_px, 20.0);
}

TEST(DetectStage, InvalidInputNamesTheFileAndFrame) {
  const auto dir = testing::TempDir();
  DetectStageOptions o;
  o.detections_file = (dir / "missing.jsonl").string();
  const auto missing = DetectStage::Create(o);
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("missing.jsonl"), std::string::npos);
  o.detections_file = WriteFile(dir, 1).string();
  auto stage = DetectStage::Create(o);
  ASSERT_TRUE(stage);
  FrameWork first = Work(0, true);
  ASSERT_TRUE((*stage)->Process(first));
  FrameWork beyond = Work(1, true);
  const Status ended = (*stage)->Process(beyond);
  ASSERT_FALSE(ended);
  EXPECT_NE(ended.error().message.find("no detections for frame 1 (file ended)"),
            std::string::npos);
  EXPECT_NE(ended.error().ToString().find("frame 1"), std::string::npos);
  // Without a file the detector's options are checked (a missing model is
  // named).
  DetectStageOptions model;
  model.detector.model_path = (dir / "no_such_model.onnx").string();
  const auto no_model = DetectStage::Create(model);
  ASSERT_FALSE(no_model);
  EXPECT_NE(no_model.error().ToString().find("no_such_model.onnx"), std::string::npos);
}

// The warm-up runs the committed detector once on a grey frame: no run is
// counted, the next real frame is detected as usual; with a detections file
// it does nothing; a zero size is refused.
TEST(DetectStage, WarmUpIsNotARunAndLeavesTheFramesAlone) {
  DetectStageOptions o;
  o.detector.model_path = DefaultDetectorModel();
  o.detector.input_width_px = 320;
  o.detector.input_height_px = 192;
  auto stage = DetectStage::Create(o);
  ASSERT_TRUE(stage) << stage.error().ToString();
  ASSERT_TRUE((*stage)->WarmUp(cv::Size(320, 240)));
  EXPECT_EQ((*stage)->runs(), 0);
  FrameWork w = Work(0, true);
  ASSERT_TRUE((*stage)->Process(w));
  EXPECT_TRUE(w.detected);
  EXPECT_EQ((*stage)->runs(), 1);
  const Status bad = (*stage)->WarmUp(cv::Size(0, 240));
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("frame size"), std::string::npos);

  const auto dir = testing::TempDir();
  DetectStageOptions file;
  file.detections_file = WriteFile(dir, 2).string();
  auto from_file = DetectStage::Create(file);
  ASSERT_TRUE(from_file);
  ASSERT_TRUE((*from_file)->WarmUp(cv::Size(320, 240)));
  FrameWork first = Work(0, true);
  ASSERT_TRUE((*from_file)->Process(first));  // Still frame 0's line.
  EXPECT_EQ(first.people.size(), 1u);
}

TEST(DetectStage, SplitKeepsPeopleAndBallsOnly) {
  std::vector<Detection> people, balls;
  SplitDetections({{Box{0, 0, 1, 1}, 0.5f, Role::kReferee, 0},
                   {Box{0, 0, 1, 1}, 0.5f, Role::kBall, 0},
                   {Box{0, 0, 1, 1}, 0.5f, Role::kUnknown, 5},
                   {Box{0, 0, 1, 1}, 0.5f, Role::kGoalkeeper, 0}},
                  &people, &balls);
  EXPECT_EQ(people.size(), 2u);
  EXPECT_EQ(balls.size(), 1u);
}

}  // namespace
}  // namespace touchline
