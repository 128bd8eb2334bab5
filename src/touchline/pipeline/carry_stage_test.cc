#include "touchline/pipeline/carry_stage.h"

#include <gtest/gtest.h>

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

TEST(CarryStage, NominalBoxesFollowTheirPlayersAndAFlatBoxIsNotCarried) {
  cv::RNG rng(7);
  std::vector<cv::Mat> patches;
  for (int i = 0; i < 2; ++i) {
    cv::Mat p(40, 16, CV_8UC3);
    rng.fill(p, cv::RNG::UNIFORM, 0, 255);
    cv::GaussianBlur(p, p, {3, 3}, 0.8);
    patches.push_back(p);
  }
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
  EXPECT_TRUE(CarryStageOptions{}.Validate());
  // Frames of different sizes carry nothing.
  EXPECT_TRUE(CarryBoxes(cv::Mat(10, 10, CV_8U), cv::Mat(20, 20, CV_8U), {}, {}).empty());
}

}  // namespace
}  // namespace touchline
