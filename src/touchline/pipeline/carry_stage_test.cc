#include "touchline/pipeline/carry_stage.h"

#include <gtest/gtest.h>

#include <cstdint>

#include <opencv2/imgproc.hpp>

namespace touchline {
namespace {

// A grey frame with textured "players" (seeded noise patches, drawn at
// whole-pixel offsets so the true motion is exact).
cv::Mat Scene(const std::vector<cv::Point>& at, const std::vector<cv::Mat>& patches) {
  cv::Mat frame(240, 320, CV_8UC3, cv::Scalar(60, 140, 60));
  for (size_t i = 0; i < at.size(); ++i)
    patches[i].copyTo(frame(cv::Rect(at[i], patches[i].size())));
  return frame;
}

cv::Mat Gray(const cv::Mat& bgr) {
  cv::Mat g;
  cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
  return g;
}

// `n` textured "players" of `size` (seeded noise, lightly blurred).
std::vector<cv::Mat> Patches(std::uint64_t seed, int n, cv::Size size) {
  cv::RNG rng(seed);
  std::vector<cv::Mat> patches;
  for (int i = 0; i < n; ++i) {
    cv::Mat p(size, CV_8UC3);
    rng.fill(p, cv::RNG::UNIFORM, 0, 255);
    cv::GaussianBlur(p, p, {3, 3}, 0.8);
    patches.push_back(p);
  }
  return patches;
}

TEST(CarryStage, NominalBoxesFollowTheirPlayersAndAFlatBoxIsNotCarried) {
  const std::vector<cv::Mat> patches = Patches(7, 2, {16, 40});
  const std::vector<cv::Point> before = {{50, 60}, {200, 100}};
  const std::vector<cv::Point> after = {{53, 58}, {196, 101}};  // (+3, -2) and (-4, +1) px.
  FrameWork detected;
  detected.frame.image = Scene(before, patches);
  detected.detected = true;
  for (const auto& p : before)
    detected.people.push_back({Box{double(p.x), double(p.y), 16, 40}, 0.9f, Role::kPerson, 0});
  // A box over plain grass: nothing to follow.
  detected.people.push_back({Box{120, 180, 16, 40}, 0.8f, Role::kPerson, 0});
  CarryStage stage(CarryStageOptions{});
  ASSERT_TRUE(stage.Process(detected));
  EXPECT_EQ(detected.people.size(), 3u);  // A detected frame is left as it is.

  FrameWork next;
  next.frame.image = Scene(after, patches);
  ASSERT_TRUE(stage.Process(next));
  ASSERT_EQ(next.people.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(next.people[i].box.x_px, after[i].x, 0.25) << i;
    EXPECT_NEAR(next.people[i].box.y_px, after[i].y, 0.25) << i;
    EXPECT_EQ(next.people[i].box.w_px, 16);
    EXPECT_LT(next.people[i].score, 0.9f);  // Decays: never outranks a detection.
  }
  EXPECT_EQ(stage.carried_boxes(), 2);
  EXPECT_EQ(stage.lost_boxes(), 1);

  // After a cut nothing is carried into the new shot.
  stage.OnCut();
  FrameWork after_cut;
  after_cut.frame.image = Scene(after, patches);
  ASSERT_TRUE(stage.Process(after_cut));
  EXPECT_TRUE(after_cut.people.empty());
}

// The stage keeps each carried frame's pyramid for the next one: over a run
// of carried frames its boxes are exactly those of carrying each pair of
// frames from scratch.
TEST(CarryStage, ReusedPyramidsCarryExactlyAsFromScratch) {
  const std::vector<cv::Mat> patches = Patches(11, 3, {20, 48});
  std::vector<std::vector<cv::Point>> at;
  for (int t = 0; t < 5; ++t)
    at.push_back({{40 + 3 * t, 50 - t}, {150 - 2 * t, 90 + 2 * t}, {240 + t, 150}});
  FrameWork first;
  first.frame.image = Scene(at[0], patches);
  first.detected = true;
  for (const auto& p : at[0])
    first.people.push_back({Box{double(p.x), double(p.y), 20, 48}, 0.9f, Role::kPerson, 0});
  CarryStage stage(CarryStageOptions{});
  ASSERT_TRUE(stage.Process(first));
  std::vector<Detection> expected = first.people;
  cv::Mat previous = Gray(first.frame.image);
  for (int t = 1; t < 5; ++t) {
    FrameWork next;
    next.frame.image = Scene(at[t], patches);
    ASSERT_TRUE(stage.Process(next));
    const cv::Mat gray = Gray(next.frame.image);
    expected = CarryBoxes(previous, gray, expected, CarryStageOptions{});
    previous = gray;
    ASSERT_EQ(next.people.size(), expected.size()) << t;
    ASSERT_EQ(next.people.size(), 3u) << t;
    for (size_t i = 0; i < expected.size(); ++i) {
      EXPECT_EQ(next.people[i].box.x_px, expected[i].box.x_px) << t << " " << i;
      EXPECT_EQ(next.people[i].box.y_px, expected[i].box.y_px) << t << " " << i;
      EXPECT_NEAR(next.people[i].box.x_px, at[t][i].x, 0.25) << t << " " << i;
      EXPECT_NEAR(next.people[i].box.y_px, at[t][i].y, 0.25) << t << " " << i;
    }
  }
}

// A 1080p frame is worked at 960 px (max_width_px): the players' motion
// comes back in frame pixels within a quarter pixel, as at full
// resolution, and a carried box keeps its detection's size exactly.
TEST(CarryStage, AWideFrameIsWorkedShrunkAndItsMotionScaledBack) {
  const std::vector<cv::Mat> patches = Patches(5, 3, {40, 100});
  const std::vector<cv::Point> before = {{300, 400}, {900, 600}, {1500, 300}};
  const std::vector<cv::Point> after = {{306, 396}, {892, 603}, {1511, 300}};
  auto scene = [&](const std::vector<cv::Point>& at) {
    cv::Mat frame(1080, 1920, CV_8UC3, cv::Scalar(60, 140, 60));
    for (size_t i = 0; i < at.size(); ++i) patches[i].copyTo(frame(cv::Rect(at[i], patches[i].size())));
    return frame;
  };
  EXPECT_DOUBLE_EQ(CarryScale(CarryStageOptions{}, 1920), 0.5);
  EXPECT_DOUBLE_EQ(CarryScale(CarryStageOptions{}, 848), 1.0);  // The DFL clip: unchanged.
  CarryStageOptions full;
  full.max_width_px = 0;
  EXPECT_DOUBLE_EQ(CarryScale(full, 1920), 1.0);
  for (const CarryStageOptions& o : {CarryStageOptions{}, full}) {
    CarryStage stage(o);
    FrameWork detected;
    detected.frame.image = scene(before);
    detected.detected = true;
    for (const auto& p : before)
      detected.people.push_back({Box{double(p.x), double(p.y), 40, 100}, 0.9f, Role::kPerson, 0});
    ASSERT_TRUE(stage.Process(detected));
    FrameWork next;
    next.frame.image = scene(after);
    ASSERT_TRUE(stage.Process(next));
    ASSERT_EQ(next.people.size(), 3u) << o.max_width_px;
    for (size_t i = 0; i < 3; ++i) {
      EXPECT_NEAR(next.people[i].box.x_px, after[i].x, 0.25) << o.max_width_px << " " << i;
      EXPECT_NEAR(next.people[i].box.y_px, after[i].y, 0.25) << o.max_width_px << " " << i;
      EXPECT_EQ(next.people[i].box.w_px, 40);
      EXPECT_EQ(next.people[i].box.h_px, 100);
    }
  }
}

TEST(CarryStage, WarmUpLeavesTheStageAsItWas) {
  const cv::Mat patch = Patches(3, 1, {16, 40})[0];
  CarryStage fresh(CarryStageOptions{}), warmed(CarryStageOptions{});
  warmed.WarmUp(cv::Size(320, 240));
  warmed.WarmUp(cv::Size(10, 10));  // Too small to carry anything: nothing done.
  for (CarryStage* stage : {&fresh, &warmed}) {
    FrameWork detected;
    detected.frame.image = Scene({{60, 50}}, {patch});
    detected.detected = true;
    detected.people.push_back({Box{60, 50, 16, 40}, 0.9f, Role::kPerson, 0});
    ASSERT_TRUE(stage->Process(detected));
  }
  FrameWork a, b;
  a.frame.image = Scene({{62, 51}}, {patch});
  b.frame.image = a.frame.image.clone();
  ASSERT_TRUE(fresh.Process(a));
  ASSERT_TRUE(warmed.Process(b));
  ASSERT_EQ(a.people.size(), 1u);
  ASSERT_EQ(b.people.size(), 1u);
  EXPECT_EQ(a.people[0].box.x_px, b.people[0].box.x_px);
  EXPECT_EQ(a.people[0].box.y_px, b.people[0].box.y_px);
  EXPECT_EQ(warmed.carried_boxes(), 1);
  EXPECT_EQ(warmed.lost_boxes(), 0);
}

TEST(CarryStage, InvalidInputNamesTheField) {
  CarryStageOptions o;
  o.min_points = 0;
  EXPECT_NE(o.Validate().error().message.find("min_points"), std::string::npos);
  o = {};
  o.max_fb_error_px = 0;
  EXPECT_NE(o.Validate().error().message.find("max_fb_error_px"), std::string::npos);
  o = {};
  o.score_decay = 1.5;
  EXPECT_NE(o.Validate().error().message.find("score_decay"), std::string::npos);
  o = {};
  o.max_width_px = -1;
  EXPECT_NE(o.Validate().error().message.find("max_width_px"), std::string::npos);
  EXPECT_TRUE(CarryStageOptions{}.Validate());
  // Frames of different sizes carry nothing.
  EXPECT_TRUE(CarryBoxes(cv::Mat(10, 10, CV_8U), cv::Mat(20, 20, CV_8U), {}, {}).empty());
}

}  // namespace
}  // namespace touchline
