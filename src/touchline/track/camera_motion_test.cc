#include "touchline/track/camera_motion.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "touchline/testing/test_data.h"
#include "touchline/util/random.h"
#include "touchline/video/frame_source.h"

namespace touchline {
namespace {

// Blurred noise: plenty of corners, like grass and stands at broadcast scale.
cv::Mat Texture(int w, int h, std::uint64_t seed) {
  cv::Mat noise(h, w, CV_8U);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 255);
  cv::Mat out;
  cv::GaussianBlur(noise, out, cv::Size(0, 0), 2.0);
  cv::normalize(out, out, 0, 255, cv::NORM_MINMAX);
  return out;
}

cv::Mat Warp(const cv::Mat& img, const cv::Matx23d& m) {
  cv::Mat out;
  cv::warpAffine(img, out, cv::Mat(m), img.size(), cv::INTER_LINEAR, cv::BORDER_REFLECT);
  return out;
}

TEST(CameraMotion, NominalRecoversPanRotationAndZoom) {
  const cv::Mat prev = Texture(640, 360, 3);
  const double th = 0.01, s = 1.01;
  const cv::Matx23d truth(s * std::cos(th), -s * std::sin(th), 12.5, s * std::sin(th), s * std::cos(th), -7.0);
  const cv::Mat cur = Warp(prev, truth);
  auto est = EstimateCameraMotion(prev, cur, {}, CameraMotionOptions{});
  ASSERT_TRUE(est) << est.error().ToString();
  ASSERT_TRUE(est->valid);
  EXPECT_GT(est->inliers, 100);
  // Compare where the transform sends the frame corners.
  for (cv::Point2d p : {cv::Point2d(0, 0), cv::Point2d(640, 0), cv::Point2d(0, 360), cv::Point2d(640, 360)}) {
    const cv::Vec3d hp(p.x, p.y, 1);
    const cv::Vec2d a = truth * hp, b = est->image_from_previous * hp;
    EXPECT_NEAR(a[0], b[0], 0.5);
    EXPECT_NEAR(a[1], b[1], 0.5);
  }
}

// A 1080p frame is worked at max_width_px (640: shrunk 3x, not 2x); the
// motion it gives is the full-resolution one, as without the cap.
TEST(CameraMotion, NominalWideFrameIsWorkedAtTheCappedWidth) {
  EXPECT_DOUBLE_EQ(CameraMotionDownscale(CameraMotionOptions{}, 1920), 3.0);
  EXPECT_DOUBLE_EQ(CameraMotionDownscale(CameraMotionOptions{}, 848), 2.0);  // The DFL clip.
  CameraMotionOptions uncapped;
  uncapped.max_width_px = 0;
  EXPECT_DOUBLE_EQ(CameraMotionDownscale(uncapped, 1920), 2.0);
  const cv::Mat prev = Texture(1920, 1080, 5);
  const double th = 0.004, s = 1.005;
  const cv::Matx23d truth(s * std::cos(th), -s * std::sin(th), -21.0, s * std::sin(th), s * std::cos(th), 9.0);
  const cv::Mat cur = Warp(prev, truth);
  for (const CameraMotionOptions& o : {CameraMotionOptions{}, uncapped}) {
    auto est = EstimateCameraMotion(prev, cur, {}, o);
    ASSERT_TRUE(est) << est.error().ToString();
    ASSERT_TRUE(est->valid);
    for (cv::Point2d p : {cv::Point2d(0, 0), cv::Point2d(1920, 0), cv::Point2d(0, 1080), cv::Point2d(1920, 1080)}) {
      const cv::Vec3d hp(p.x, p.y, 1);
      const cv::Vec2d a = truth * hp, b = est->image_from_previous * hp;
      EXPECT_NEAR(a[0], b[0], 1.0) << o.max_width_px;
      EXPECT_NEAR(a[1], b[1], 1.0) << o.max_width_px;
    }
  }
}

TEST(CameraMotion, NominalMovingObjectsAreMaskedOut) {
  // The background pans 10 px right while a large textured "player" region
  // moves 40 px left. With the player's box masked the pan is recovered.
  cv::Mat background = Texture(640, 360, 5);
  const cv::Mat player = Texture(200, 300, 9);
  cv::Mat prev = background.clone();
  player.copyTo(prev(cv::Rect(300, 30, 200, 300)));
  cv::Mat cur = Warp(background, cv::Matx23d(1, 0, 10, 0, 1, 0));
  player.copyTo(cur(cv::Rect(260, 30, 200, 300)));
  CameraMotionOptions o;
  o.box_margin = 0.25;
  auto est = EstimateCameraMotion(prev, cur, {Box{300, 30, 200, 300}}, o);
  ASSERT_TRUE(est) << est.error().ToString();
  ASSERT_TRUE(est->valid);
  EXPECT_NEAR(est->image_from_previous(0, 2), 10.0, 0.5);
  EXPECT_NEAR(est->image_from_previous(1, 2), 0.0, 0.5);
  EXPECT_NEAR(est->image_from_previous(0, 0), 1.0, 0.005);
}

TEST(CameraMotion, NominalTrackerClassKeepsPreviousFrame) {
  const cv::Mat a = Texture(320, 240, 11);
  const cv::Mat b = Warp(a, cv::Matx23d(1, 0, -6, 0, 1, 4));
  CameraMotionTracker tracker(CameraMotionOptions{});
  auto first = tracker.Process(a, {});
  ASSERT_TRUE(first);
  EXPECT_FALSE(first->valid);  // Nothing to compare with yet.
  auto second = tracker.Process(b, {});
  ASSERT_TRUE(second);
  ASSERT_TRUE(second->valid);
  EXPECT_NEAR(second->image_from_previous(0, 2), -6.0, 0.5);
  EXPECT_NEAR(second->image_from_previous(1, 2), 4.0, 0.5);
  tracker.Reset();
  auto after_cut = tracker.Process(a, {});
  ASSERT_TRUE(after_cut);
  EXPECT_FALSE(after_cut->valid);
}

TEST(CameraMotion, NominalRealBroadcastClipIsConsistent) {
  // Real Bundesliga broadcast (panning camera): the motion over two frames
  // estimated directly must agree with the composition of the two one-frame
  // estimates (no ground truth exists for this clip, so consistency is checked).
  FrameSourceOptions vo;
  vo.uri = testing::RequireData("videos/dfl-bundesliga-08fd33_4/08fd33_4.mp4").string();
  auto source = FrameSource::Create(vo);
  ASSERT_TRUE(source) << source.error().ToString();
  std::vector<cv::Mat> frames;
  for (int i = 0; i < 13; ++i) {
    auto f = (*source)->Next();
    ASSERT_TRUE(f && f->has_value());
    frames.push_back((*f)->image);
  }
  auto to3 = [](const cv::Matx23d& m) {
    return cv::Matx33d(m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), 0, 0, 1);
  };
  double max_translation = 0;
  for (int k = 0; k + 2 < static_cast<int>(frames.size()); k += 2) {
    auto a = EstimateCameraMotion(frames[k], frames[k + 1], {}, CameraMotionOptions{});
    auto b = EstimateCameraMotion(frames[k + 1], frames[k + 2], {}, CameraMotionOptions{});
    auto ab = EstimateCameraMotion(frames[k], frames[k + 2], {}, CameraMotionOptions{});
    ASSERT_TRUE(a && b && ab);
    ASSERT_TRUE(a->valid && b->valid && ab->valid) << "frame " << k;
    const cv::Matx33d composed = to3(b->image_from_previous) * to3(a->image_from_previous);
    const cv::Matx33d direct = to3(ab->image_from_previous);
    for (cv::Vec3d p : {cv::Vec3d(0, 0, 1), cv::Vec3d(848, 0, 1), cv::Vec3d(424, 239, 1), cv::Vec3d(848, 478, 1)}) {
      const cv::Vec3d c = composed * p, d = direct * p;
      EXPECT_NEAR(c[0], d[0], 1.5) << "frame " << k;
      EXPECT_NEAR(c[1], d[1], 1.5) << "frame " << k;
    }
    max_translation = std::max(max_translation, std::hypot(ab->image_from_previous(0, 2), ab->image_from_previous(1, 2)));
  }
  EXPECT_GT(max_translation, 0.5) << "the clip pans; a zero estimate would pass the consistency check";
}

// Corners followed from frame to frame (refill_fraction 0.5) against corners
// found afresh on every frame (BoT-SORT, refill_fraction 1) on the real
// panning broadcast clip: the estimated motion is the same within a pixel
// at the frame's corners on every frame pair, and the corners are found
// afresh on a minority of the frames.
TEST(CameraMotion, NominalFollowedCornersGiveTheFreshCornersMotion) {
  FrameSourceOptions vo;
  vo.uri = testing::RequireData("videos/dfl-bundesliga-08fd33_4/08fd33_4.mp4").string();
  auto source = FrameSource::Create(vo);
  ASSERT_TRUE(source) << source.error().ToString();
  CameraMotionOptions fresh_options;
  fresh_options.max_corners = 500;
  CameraMotionOptions followed_options = fresh_options;
  followed_options.refill_fraction = 0.5;
  CameraMotionTracker fresh(fresh_options), followed(followed_options);
  int pairs = 0, refills = 0;
  double worst = 0, moved = 0;
  for (int i = 0; i < 60; ++i) {
    auto f = (*source)->Next();
    ASSERT_TRUE(f && f->has_value());
    const cv::Mat& image = (*f)->image;
    const bool will_refill = followed.carried_corners().empty();
    auto a = fresh.Process(image, {});
    auto b = followed.Process(image, {});
    ASSERT_TRUE(a && b);
    if (i == 0) continue;
    ASSERT_TRUE(a->valid && b->valid) << "frame " << i;
    ++pairs;
    refills += will_refill ? 1 : 0;
    for (cv::Vec3d p : {cv::Vec3d(0, 0, 1), cv::Vec3d(image.cols, 0, 1), cv::Vec3d(0, image.rows, 1),
                        cv::Vec3d(image.cols, image.rows, 1)}) {
      const cv::Vec2d pa = a->image_from_previous * p, pb = b->image_from_previous * p;
      worst = std::max(worst, cv::norm(pa - pb));
      moved = std::max(moved, cv::norm(pa - cv::Vec2d(p[0], p[1])));
    }
  }
  std::printf("followed corners: %d pairs, %d found afresh, worst corner difference %.3f px, largest motion %.2f px\n",
              pairs, refills, worst, moved);
  EXPECT_LT(worst, 1.0);
  EXPECT_GT(moved, 2.0) << "the clip pans";
  EXPECT_LT(refills, pairs / 3);
  followed.Reset();
  EXPECT_TRUE(followed.carried_corners().empty());
}

TEST(CameraMotion, DegenerateTexturelessFrameGivesNoEstimate) {
  const cv::Mat flat(240, 320, CV_8U, cv::Scalar(90));
  auto est = EstimateCameraMotion(flat, flat, {}, CameraMotionOptions{});
  ASSERT_TRUE(est) << est.error().ToString();
  EXPECT_FALSE(est->valid);
  EXPECT_EQ(est->image_from_previous, cv::Matx23d(1, 0, 0, 0, 1, 0));
  // Everything masked: no estimate either.
  const cv::Mat tex = Texture(320, 240, 2);
  auto masked = EstimateCameraMotion(tex, tex, {Box{0, 0, 320, 240}}, CameraMotionOptions{});
  ASSERT_TRUE(masked);
  EXPECT_FALSE(masked->valid);
}

TEST(CameraMotion, InvalidInput) {
  const cv::Mat a = Texture(320, 240, 1);
  const cv::Mat b = Texture(160, 120, 1);
  auto size = EstimateCameraMotion(a, b, {}, CameraMotionOptions{});
  ASSERT_FALSE(size);
  EXPECT_NE(size.error().message.find("frame size changed"), std::string::npos);
  auto empty = EstimateCameraMotion(cv::Mat(), cv::Mat(), {}, CameraMotionOptions{});
  ASSERT_FALSE(empty);
  cv::Mat f32(240, 320, CV_32F, cv::Scalar(0));
  EXPECT_FALSE(EstimateCameraMotion(f32, f32, {}, CameraMotionOptions{}));
  CameraMotionOptions o;
  o.downscale = 0.5;
  auto bad = EstimateCameraMotion(a, a, {}, o);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("downscale"), std::string::npos);
  o = {};
  o.max_width_px = -1;
  auto bad_width = EstimateCameraMotion(a, a, {}, o);
  ASSERT_FALSE(bad_width);
  EXPECT_NE(bad_width.error().message.find("max_width_px"), std::string::npos);
}

}  // namespace
}  // namespace touchline
