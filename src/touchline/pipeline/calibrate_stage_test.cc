#include "touchline/pipeline/calibrate_stage.h"

#include <gtest/gtest.h>

#include "touchline/calib/calibration_file.h"
#include "touchline/calib/synthetic_pitch.h"
#include "touchline/testing/test_data.h"

namespace touchline {
namespace {

const cv::Size kSize(640, 360);

Homography CameraAt(double t) {
  return BroadcastHomography({52.5, 68 + 35, -25}, {40 + 10 * t, 30}, 700, kSize);
}

FrameWork Frame(const cv::Mat& texture, int f, double t) {
  FrameWork w;
  w.frame.index = f;
  w.frame.time_ms = f * 40.0;
  w.frame.image = RenderPitchView(texture, DefaultPitchModel(), CameraAt(t), kSize);
  return w;
}

double CornerErrorPx(const Homography& a, const Homography& b) {
  double worst = 0;
  for (const cv::Point2d p :
       {cv::Point2d(35, 20), cv::Point2d(60, 20), cv::Point2d(35, 50), cv::Point2d(60, 50)}) {
    worst = std::max(worst, cv::norm(*ProjectToImage(a, p) - *ProjectToImage(b, p)));
  }
  return worst;
}

TEST(CalibrateStage, NominalGivenCalibrationFollowedWithAndWithoutLines) {
  const cv::Mat texture = MakePitchTexture(DefaultPitchModel());
  CalibrateStage stage(DefaultPitchModel(), CameraAt(0), CalibrateStageOptions{});
  for (int f = 0; f < 8; ++f) {
    const double t = f / 8.0;  // The camera pans 10 m over the clip.
    FrameWork w = Frame(texture, f, t);
    w.plan.anchor_given = f == 0;
    w.plan.refine_lines = f % 4 == 0;
    ASSERT_TRUE(stage.Process(w));
    EXPECT_EQ(w.calibration_step, f == 0 ? CalibrationStep::kGiven : CalibrationStep::kTracked);
    ASSERT_TRUE(w.homography) << f;
    ASSERT_TRUE(w.region);
    EXPECT_LT(CornerErrorPx(*w.homography, CameraAt(t)), 3.0) << f;
    if (!w.plan.refine_lines) {
      EXPECT_FALSE(w.calibration.refined);
    }
  }
  EXPECT_EQ(stage.calibrated_frames(), 8);
  // The policy drops the calibration: the last homography re-anchors it.
  FrameWork dropped = Frame(texture, 8, 1.0);
  dropped.plan.drop_calibration = true;
  ASSERT_TRUE(stage.Process(dropped));
  EXPECT_EQ(dropped.calibration_step, CalibrationStep::kFromLast);
  EXPECT_TRUE(dropped.homography);
  // A cut forgets it; with the lines not due and the last homography of the
  // same view it re-anchors again, else the frame stays uncalibrated.
  stage.OnCut();
  FrameWork grass;
  grass.frame.index = 9;
  grass.frame.image = cv::Mat(kSize, CV_8UC3, cv::Scalar(50, 140, 60));  // No lines at all.
  ASSERT_TRUE(stage.Process(grass));
  EXPECT_EQ(grass.calibration_step, CalibrationStep::kLastFailed);
  EXPECT_FALSE(grass.homography);
  EXPECT_EQ(stage.line_tries(), 0);
}

TEST(CalibrateStage, InvalidInputNamesTheFile) {
  const auto dir = testing::TempDir();
  Calibration calib;
  calib.image_size_px = {1280, 720};
  calib.homography = CameraAt(0);
  ASSERT_TRUE(SaveCalibration(calib, dir / "calib.json"));
  const auto wrong = LoadGivenCalibration((dir / "calib.json").string(), 640, 360, "clip.mp4");
  ASSERT_FALSE(wrong);
  EXPECT_NE(
      wrong.error().message.find("calibration is for 1280x720 images but 'clip.mp4' is 640x360"),
      std::string::npos);
  const auto right = LoadGivenCalibration((dir / "calib.json").string(), 1280, 720, "clip.mp4");
  ASSERT_TRUE(right) << right.error().ToString();
  EXPECT_EQ(right->pitch.length_m(), 105);
  const auto missing = LoadGivenCalibration((dir / "none.json").string(), 640, 360, "clip.mp4");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("none.json"), std::string::npos);
  CalibrateStageOptions o;
  o.pitch_tracker.min_inliers = -1;
  EXPECT_FALSE(o.Validate());
}

}  // namespace
}  // namespace touchline
