#include "touchline/render/render.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "touchline/testing/test_data.h"

namespace touchline {
namespace {

bool Near(const cv::Vec3b& px, const cv::Scalar& bgr, int tol = 30) {
  for (int k = 0; k < 3; ++k) {
    if (std::abs(px[k] - static_cast<int>(bgr[k])) > tol) return false;
  }
  return true;
}

TEST(RenderRadar, NominalPlayersAtTheirPitchPositions) {
  const PitchModel& pitch = DefaultPitchModel();
  RenderStyle style;
  RadarOptions options;
  std::vector<RenderObject> objects(4);
  objects[0] = {7, Role::kPlayer, 0, {}, Point2{20, 30}};
  objects[1] = {8, Role::kPlayer, 1, {}, Point2{80, 10}};
  objects[2] = {9, Role::kReferee, std::nullopt, {}, Point2{60, 50}};
  objects[3] = {10, Role::kBall, std::nullopt, {}, Point2{40, 60}};
  objects[0].track_id = kInvalidTrackId;  // No id text over the colour we probe.
  objects[1].track_id = kInvalidTrackId;
  objects[2].track_id = kInvalidTrackId;
  const cv::Mat radar = RenderRadar(pitch, objects, {}, style, options);
  EXPECT_EQ(radar.size(), RadarSize(pitch, options));
  EXPECT_EQ(radar.cols % 2, 0);
  auto at = [&](double x, double y) {
    const cv::Point2d p = RadarFromPitch({x, y}, options);
    return radar.at<cv::Vec3b>(static_cast<int>(p.y), static_cast<int>(p.x));
  };
  EXPECT_TRUE(Near(at(20, 30), style.team_bgr[0]));
  EXPECT_TRUE(Near(at(80, 10), style.team_bgr[1]));
  EXPECT_TRUE(Near(at(60, 50), style.referee_bgr));
  EXPECT_TRUE(Near(at(40, 60), style.ball_bgr));
  EXPECT_TRUE(Near(at(52.5, 20), style.line_bgr, 60));  // Halfway line.
  EXPECT_TRUE(Near(at(30, 20), style.grass_bgr));       // Empty grass.
  cv::imwrite((testing::TempDir() / "radar.png").string(), radar);
}

TEST(DrawAnnotations, NominalBoxInTeamColour) {
  cv::Mat frame(200, 300, CV_8UC3, cv::Scalar(60, 130, 60));
  RenderStyle style;
  RenderObject player{3, Role::kPlayer, 1, Box{100, 80, 30, 60}};
  player.trail_px = {{50, 150}, {80, 145}, {115, 140}};
  RenderObject ball{4, Role::kBall, std::nullopt, Box{200, 150, 6, 6}};
  DrawAnnotations(frame, {player, ball}, style);
  EXPECT_TRUE(Near(frame.at<cv::Vec3b>(110, 100), style.team_bgr[1]));  // Left edge of the box.
  EXPECT_TRUE(Near(frame.at<cv::Vec3b>(110, 115), cv::Scalar(60, 130, 60)));  // Inside untouched.
  EXPECT_TRUE(Near(frame.at<cv::Vec3b>(140, 203), style.ball_bgr));        // Marker above the ball.
  EXPECT_TRUE(Near(frame.at<cv::Vec3b>(150, 50), style.team_bgr[1], 80));  // Trail start.
}

TEST(DrawPitchOverlay, NominalKnownHomography) {
  // 10 px per metre with a 20 px offset: the halfway line is at x = 545 px.
  const cv::Matx33d image_from_pitch(10, 0, 20, 0, 10, 20, 0, 0, 1);
  const auto h = Homography::FromImageFromPitch(image_from_pitch);
  ASSERT_TRUE(h);
  cv::Mat frame(720, 1100, CV_8UC3, cv::Scalar(0, 0, 0));
  DrawPitchOverlay(frame, DefaultPitchModel(), *h, cv::Scalar(255, 255, 255), 1);
  EXPECT_GT(frame.at<cv::Vec3b>(200, 545)[0], 100);
  EXPECT_EQ(frame.at<cv::Vec3b>(200, 300)[0], 0);
  EXPECT_GT(frame.at<cv::Vec3b>(20, 300)[0], 100);  // Far touchline, y = 0.
}

TEST(RadarOptions, InvalidInput) {
  RadarOptions o;
  o.pixels_per_metre = 0;
  EXPECT_NE(o.Validate().error().message.find("pixels_per_metre"), std::string::npos);
}

}  // namespace
}  // namespace touchline

namespace touchline {
namespace {

TEST(DrawSkeleton, LimbsBetweenSeenKeypointsOnly) {
  cv::Mat frame(200, 200, CV_8UC3, cv::Scalar(0, 0, 0));
  PoseKeypoints pose;
  pose.reliable = true;
  for (auto& k : pose.keypoints) k = {0, 0, 0};
  // Left hip -> left knee (a COCO limb), both seen; left knee -> left ankle
  // with the ankle below the score threshold.
  pose[CocoKeypoint::kLeftHip] = {100.5, 50.5, 0.9};
  pose[CocoKeypoint::kLeftKnee] = {100.5, 120.5, 0.8};
  pose[CocoKeypoint::kLeftAnkle] = {100.5, 190.5, 0.1};
  const cv::Scalar red(0, 0, 255);
  DrawSkeleton(frame, pose, red, 0.3);
  EXPECT_EQ(frame.at<cv::Vec3b>(85, 100), cv::Vec3b(0, 0, 255));      // Mid-thigh: the limb.
  EXPECT_EQ(frame.at<cv::Vec3b>(160, 100), cv::Vec3b(0, 0, 0));       // Mid-shin: ankle not seen.
  EXPECT_EQ(frame.at<cv::Vec3b>(50, 100), cv::Vec3b(255, 255, 255));  // Joint dot.
  // Unreliable poses are dotted: some of the thigh stays dark.
  cv::Mat dotted(200, 200, CV_8UC3, cv::Scalar(0, 0, 0));
  pose.reliable = false;
  DrawSkeleton(dotted, pose, red, 0.3);
  int lit = 0, dark = 0;
  for (int y = 56; y < 115; ++y) (dotted.at<cv::Vec3b>(y, 100)[2] > 100 ? lit : dark)++;
  EXPECT_GT(lit, 10);
  EXPECT_GT(dark, 10);
}

}  // namespace
}  // namespace touchline
