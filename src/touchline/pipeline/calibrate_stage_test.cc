#include "touchline/pipeline/calibrate_stage.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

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

TEST(CalibrateStage, AffineFromHomographyIsExactForAnAffineMotionAndCloseForAPan) {
  // An affine homography is returned as it is.
  const cv::Matx33d affine(1.01, 0.002, -3.5, -0.001, 0.99, 2.25, 0, 0, 1);
  const cv::Matx23d a = AffineFromHomography(affine, kSize);
  for (int r = 0; r < 2; ++r) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a(r, c), affine(r, c), 1e-9);
  }
  // One frame of a pan at 25 fps (0.3 m of the camera's target, the true
  // image-to-image motion of the camera): the affine map lands every image
  // point within half a pixel of it.
  const cv::Matx33d pan = CameraAt(0.03).image_from_pitch * CameraAt(0).image_from_pitch.inv();
  const cv::Matx23d fit = AffineFromHomography(pan, kSize);
  for (int x = 0; x <= kSize.width; x += 80) {
    for (int y = 0; y <= kSize.height; y += 60) {
      const cv::Vec3d p = pan * cv::Vec3d(x, y, 1);
      const cv::Vec2d q = fit * cv::Vec3d(x, y, 1);
      EXPECT_LT(std::hypot(q[0] - p[0] / p[2], q[1] - p[1] / p[2]), 0.5) << x << "," << y;
    }
  }
}

TEST(CalibrateStage, FollowedFramesGiveTheCameraMotionOfTheFlowFit) {
  // The track stage takes the motion from here (no second flow estimate):
  // every frame followed by flow carries it, and it matches the camera's
  // true frame-to-frame motion on the synthetic pan.
  const cv::Mat texture = MakePitchTexture(DefaultPitchModel());
  CalibrateStage stage(DefaultPitchModel(), CameraAt(0), CalibrateStageOptions{});
  for (int f = 0; f < 6; ++f) {
    const double t = f / 8.0;
    FrameWork w = Frame(texture, f, t);
    w.plan.anchor_given = f == 0;
    w.plan.refine_lines = f % 3 == 0;
    ASSERT_TRUE(stage.Process(w));
    if (f == 0) {
      EXPECT_FALSE(w.camera_motion);  // The anchor frame has no previous frame.
      continue;
    }
    ASSERT_TRUE(w.camera_motion) << f;
    const cv::Matx33d truth =
        CameraAt(t).image_from_pitch * CameraAt((f - 1) / 8.0).image_from_pitch.inv();
    for (const cv::Point2d p :
         {cv::Point2d(100, 200), cv::Point2d(320, 180), cv::Point2d(560, 300)}) {
      const cv::Vec3d e = truth * cv::Vec3d(p.x, p.y, 1);
      const cv::Vec2d m = *w.camera_motion * cv::Vec3d(p.x, p.y, 1);
      EXPECT_LT(std::hypot(m[0] - e[0] / e[2], m[1] - e[1] / e[2]), 1.5) << f;
    }
  }
  // Uncalibrated frames leave the motion to the track stage.
  FrameWork cut = Frame(texture, 6, 0.75);
  stage.OnCut();
  ASSERT_TRUE(stage.Process(cut));
  EXPECT_FALSE(cut.camera_motion);
}

// The centre view of calib/line_calibration_test.cc (found from its lines
// alone), the camera panning `pan_m` along the halfway line.
const cv::Size kWide(960, 540);
Homography CentreView(double pan_m) {
  return BroadcastHomography({52.5, 68 + 38, -21}, {52.5 + pan_m, 36}, 720, kWide);
}

double MeanCornerPx(const Homography& a, const Homography& b) {
  double sum = 0;
  const cv::Point2d pts[] = {{40, 20}, {65, 20}, {40, 50}, {65, 50}};
  for (const auto& p : pts) sum += cv::norm(*ProjectToImage(a, p) - *ProjectToImage(b, p));
  return sum / 4;
}

TEST(CalibrateStage, BackgroundCalibrationIsHandedOverAlongTheCameraMotion) {
  // Uncalibrated start, the image calibration run in the background and
  // handed over 4 frames later (deterministic hand-over): frames 0-3 stay
  // uncalibrated, frame 4 gets the start frame's homography carried along
  // the pan (1.5 m a frame, 6 m since the start: tens of px) to within a few
  // px of the truth.
  const cv::Mat texture = MakePitchTexture(DefaultPitchModel());
  CalibrateStageOptions o;
  o.background = true;
  o.handover_frames = 4;
  CalibrateStage stage(DefaultPitchModel(), std::nullopt, o);
  for (int f = 0; f <= 6; ++f) {
    FrameWork w;
    w.frame.index = f;
    w.frame.time_ms = f * 40.0;
    w.frame.image = RenderPitchView(texture, DefaultPitchModel(), CentreView(1.5 * f), kWide);
    w.plan.try_lines = f == 0;
    ASSERT_TRUE(stage.Process(w));
    if (f == 0) {
      EXPECT_EQ(w.calibration_step, CalibrationStep::kFromLines);  // Started.
    } else if (f < 4) {
      EXPECT_EQ(w.calibration_step, CalibrationStep::kLastFailed) << f;
    } else if (f == 4) {
      EXPECT_EQ(w.calibration_step, CalibrationStep::kFromLines);  // Handed over.
    } else {
      EXPECT_EQ(w.calibration_step, CalibrationStep::kTracked);
    }
    EXPECT_EQ(w.homography.has_value(), f >= 4) << f;
    if (w.homography) {
      EXPECT_LT(MeanCornerPx(*w.homography, CentreView(1.5 * f)), 3.0) << f;
      // 6 m of pan moves the markings by far more than that.
      if (f == 4) {
        EXPECT_GT(MeanCornerPx(CentreView(0), CentreView(6)), 30.0);
      }
    }
  }
  EXPECT_EQ(stage.line_tries(), 1);
  EXPECT_EQ(stage.line_calibrations(), 1);
  o.handover_frames = -1;
  EXPECT_FALSE(o.Validate());
}

TEST(CalibrateStage, BackgroundCalibrationInRealTimeNeverWaitsAndACutDropsIt) {
  // handover_frames 0 (real time): frames are answered uncalibrated until
  // the run is done, then the next frame takes it. A cut while it runs
  // drops it (it belongs to the other view).
  const cv::Mat texture = MakePitchTexture(DefaultPitchModel());
  CalibrateStageOptions o;
  o.background = true;
  CalibrateStage stage(DefaultPitchModel(), std::nullopt, o);
  const cv::Mat still = RenderPitchView(texture, DefaultPitchModel(), CentreView(0), kWide);
  // The shot before the cut: bare grass (its run finds nothing, quickly).
  const cv::Mat grass(kWide, CV_8UC3, cv::Scalar(50, 140, 60));
  auto frame = [&](int f, bool try_lines, const cv::Mat& image) {
    FrameWork w;
    w.frame.index = f;
    w.frame.time_ms = f * 40.0;
    w.frame.image = image;
    w.plan.try_lines = try_lines;
    EXPECT_TRUE(stage.Process(w));
    return w;
  };
  EXPECT_EQ(frame(0, true, grass).calibration_step, CalibrationStep::kFromLines);
  stage.OnCut();  // Dropped: never handed over.
  FrameWork after_cut = frame(1, false, still);
  EXPECT_FALSE(after_cut.homography);
  // Started again (after the dropped run has finished), then handed over
  // on the first frame after it is done: bounded by a minute of frames.
  int f = 2;
  FrameWork w = frame(f, true, still);
  for (; !w.homography && f < 6000; ++f) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    w = frame(f + 1, false, still);
  }
  ASSERT_TRUE(w.homography);
  EXPECT_LT(MeanCornerPx(*w.homography, CentreView(0)), 3.0);
  EXPECT_EQ(stage.line_calibrations(), 1);
  EXPECT_EQ(stage.line_tries(), 2);
}

// The warm-up (real time, before the feed) loads the landmark model and
// runs it once; it counts no try and leaves the stage uncalibrated, and the
// stage then calibrates a view as a fresh one does.
TEST(CalibrateStage, WarmUpCountsNoTryAndChangesNoCalibration) {
  const cv::Mat texture = MakePitchTexture(DefaultPitchModel());
  const cv::Mat still = RenderPitchView(texture, DefaultPitchModel(), CentreView(0), kWide);
  CalibrateStageOptions o;
  CalibrateStage fresh(DefaultPitchModel(), std::nullopt, o), warmed(DefaultPitchModel(), std::nullopt, o);
  ASSERT_TRUE(warmed.WarmUp(kWide));
  EXPECT_EQ(warmed.line_tries(), 0);
  EXPECT_EQ(warmed.calibrated_frames(), 0);
  std::vector<FrameWork> out;
  for (CalibrateStage* stage : {&fresh, &warmed}) {
    FrameWork w;
    w.frame.image = still;
    w.plan.try_lines = true;
    w.plan.line_search = true;
    ASSERT_TRUE(stage->Process(w));
    out.push_back(std::move(w));
  }
  ASSERT_TRUE(out[0].homography && out[1].homography);
  EXPECT_EQ(out[0].homography->image_from_pitch, out[1].homography->image_from_pitch);
  EXPECT_EQ(warmed.line_tries(), 1);
}

}  // namespace
}  // namespace touchline
