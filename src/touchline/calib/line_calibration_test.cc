#include "touchline/calib/line_calibration.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "touchline/calib/synthetic_pitch.h"

namespace touchline {
namespace {

const cv::Size kSize(960, 540);

// Mean image distance (px) between two homographies over the marking
// samples that the truth puts inside the image.
double MeanMarkingPx(const Homography& estimate, const Homography& truth) {
  const auto markings = SampleMarkings(DefaultPitchModel(), 1.0);
  EXPECT_TRUE(markings.has_value());
  if (!markings) return 1e9;
  double sum = 0;
  int n = 0;
  for (const auto& m : *markings) {
    for (const auto& p : m.points_m) {
      const auto t = ProjectToImage(truth, p);
      if (!t || t->x < 0 || t->y < 0 || t->x >= kSize.width || t->y >= kSize.height) continue;
      const auto e = ProjectToImage(estimate, p);
      sum += e ? cv::norm(*e - *t) : 1e4;
      ++n;
    }
  }
  return n ? sum / n : 1e9;
}

struct View {
  const char* name;
  cv::Point3d camera;
  cv::Point2d target;
  double focal_px;
};

class LineCalibrationViews : public ::testing::TestWithParam<View> {};

// Broadcast views of the kinds the main camera shows: the centre circle with
// both touchlines, a penalty area from a camera off the halfway line, and a
// tighter zoom on the other half. None of these cameras sits on the coarse
// grid (positions 25/50 m back, 14/28 m up, centred), so the pattern search
// has to move it.
INSTANTIATE_TEST_SUITE_P(
    Synthetic, LineCalibrationViews,
    ::testing::Values(View{"centre", {52.5, 68 + 38, -21}, {52.5, 36}, 720},
                      View{"left_box", {47.0, 68 + 30, -17}, {18, 38}, 800},
                      View{"right_half_zoom", {56.0, 68 + 42, -24}, {80, 30}, 1250}),
    [](const auto& info) { return std::string(info.param.name); });

TEST_P(LineCalibrationViews, RecoversTheHomographyFromLinesAlone) {
  const View v = GetParam();
  const Homography truth = BroadcastHomography(v.camera, v.target, v.focal_px, kSize);
  const cv::Mat frame = RenderPitchView(MakePitchTexture(DefaultPitchModel()), DefaultPitchModel(), truth, kSize);
  auto calib = CalibrateFromLines(frame, DefaultPitchModel());
  ASSERT_TRUE(calib) << calib.error().ToString();
  // The drawn markings are 2 px wide: a right pose lands on them.
  EXPECT_GT(calib->precision, 0.8);
  EXPECT_GT(calib->recall, 0.8);
  EXPECT_LT(MeanMarkingPx(calib->homography, truth), 2.0);
  // And the pitch positions under it: a foot point in the middle of the
  // image maps to within half a metre of the truth.
  const auto p_true = ProjectToPitch(truth, {kSize.width / 2.0, kSize.height * 0.7});
  const auto p_est = ProjectToPitch(calib->homography, {kSize.width / 2.0, kSize.height * 0.7});
  ASSERT_TRUE(p_true && p_est);
  EXPECT_LT(cv::norm(*p_true - *p_est), 0.5);
}

TEST(LineCalibration, RecallIsHighForTheTruthAndLowForAShiftedPose) {
  const Homography truth = BroadcastHomography({52.5, 68 + 38, -21}, {52.5, 36}, 720, kSize);
  const cv::Mat frame = RenderPitchView(MakePitchTexture(DefaultPitchModel()), DefaultPitchModel(), truth, kSize);
  const cv::Mat mask = DetectPitchLinePixels(frame, {});
  std::vector<cv::Point> nz;
  cv::findNonZero(mask, nz);
  ASSERT_GT(nz.size(), 500u);
  std::vector<cv::Point2f> pixels(nz.begin(), nz.end());
  // Every detected pixel of the drawn markings lies within the default
  // recall band of a marking under the true homography...
  EXPECT_GT(LineRecall(pixels, DefaultPitchModel(), truth, 5.0), 0.98);
  // ...and the band is tight: within 1 px only the centre of each line.
  EXPECT_LT(LineRecall(pixels, DefaultPitchModel(), truth, 1.0), 0.8);
  // 8 m along the pitch: the halfway line and circle move off their paint.
  const Homography shifted = BroadcastHomography({60.5, 68 + 38, -21}, {60.5, 36}, 720, kSize);
  EXPECT_LT(LineRecall(pixels, DefaultPitchModel(), shifted, 5.0), 0.6);
  EXPECT_EQ(LineRecall({}, DefaultPitchModel(), truth, 5.0), 0.0);
}

TEST(LineCalibration, BareGrassIsNotFound) {
  cv::Mat grass(kSize, CV_8UC3, cv::Scalar(40, 140, 50));
  auto calib = CalibrateFromLines(grass, DefaultPitchModel());
  ASSERT_FALSE(calib);
  EXPECT_EQ(calib.error().code, ErrorCode::kNotFound);
  EXPECT_NE(calib.error().message.find("pitch-line pixels"), std::string::npos) << calib.error().message;
}

TEST(LineCalibration, StraySpecksAreNotAPitch) {
  // Scattered white strokes on grass, long and thin enough to pass the
  // shape filter: enough line pixels to search, but no pose of the pitch
  // explains them, so the result is refused rather than guessed.
  cv::Mat frame(kSize, CV_8UC3, cv::Scalar(40, 140, 50));
  for (int i = 0; i < 12; ++i) {
    const cv::Point a(40 + 70 * i, 60 + (i * 97) % 400);
    cv::line(frame, a, a + cv::Point(60, (i % 5) * 7 - 14), cv::Scalar(255, 255, 255), 2);
  }
  const cv::Mat kept = KeepLineShapedComponents(DetectPitchLinePixels(frame, {}), {});
  ASSERT_GT(cv::countNonZero(kept), LineCalibrationOptions{}.min_line_pixels);
  auto calib = CalibrateFromLines(frame, DefaultPitchModel());
  ASSERT_FALSE(calib);
  EXPECT_EQ(calib.error().code, ErrorCode::kNotFound);
  EXPECT_EQ(calib.error().message.find("pitch-line pixels"), std::string::npos) << calib.error().message;
}

TEST(LineCalibration, TwoCrossingLinesAreTooFewToFixTheView) {
  // A tight zoom where the halfway line meets the near touchline: two lines
  // fit a whole family of homographies, so the result is refused.
  const Homography truth = BroadcastHomography({52.5, 68 + 30, -20}, {52.5, 66}, 3000, kSize);
  const cv::Mat frame = RenderPitchView(MakePitchTexture(DefaultPitchModel()), DefaultPitchModel(), truth, kSize);
  auto calib = CalibrateFromLines(frame, DefaultPitchModel());
  ASSERT_FALSE(calib);
  EXPECT_EQ(calib.error().code, ErrorCode::kNotFound);
  EXPECT_NE(calib.error().message.find("marking"), std::string::npos) << calib.error().message;
}

// The thinned first pass over the coarse grid (grid_prefilter_keep) only
// decides which cells are scored in full: on every view the search ends on
// the same homography as scoring all of them.
TEST_P(LineCalibrationViews, ThePrefilteredGridFindsTheSameCameraAsTheFullGrid) {
  const View v = GetParam();
  const Homography truth = BroadcastHomography(v.camera, v.target, v.focal_px, kSize);
  const cv::Mat frame = RenderPitchView(MakePitchTexture(DefaultPitchModel()), DefaultPitchModel(), truth, kSize);
  LineCalibrationOptions full;
  full.grid_prefilter_keep = 0;
  auto thinned = CalibrateFromLines(frame, DefaultPitchModel());
  auto every = CalibrateFromLines(frame, DefaultPitchModel(), {}, full);
  ASSERT_TRUE(thinned && every);
  EXPECT_LT(MeanMarkingPx(thinned->homography, every->homography), 0.01);
  EXPECT_DOUBLE_EQ(thinned->precision, every->precision);
  EXPECT_DOUBLE_EQ(thinned->recall, every->recall);
}

TEST(LineCalibration, EmptyFrameAndBadOptionsAreInvalidArguments) {
  auto empty = CalibrateFromLines(cv::Mat(), DefaultPitchModel());
  ASSERT_FALSE(empty);
  EXPECT_EQ(empty.error().code, ErrorCode::kInvalidArgument);
  LineCalibrationOptions bad;
  bad.min_fov_deg = 50;
  bad.max_fov_deg = 40;
  auto r = CalibrateFromLines(cv::Mat(kSize, CV_8UC3, cv::Scalar(0, 128, 0)), DefaultPitchModel(), {}, bad);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(r.error().message.find("fov"), std::string::npos);
  LineCalibrationOptions negative;
  negative.grid_prefilter_keep = -1;
  auto k = CalibrateFromLines(cv::Mat(kSize, CV_8UC3, cv::Scalar(0, 128, 0)), DefaultPitchModel(), {}, negative);
  ASSERT_FALSE(k);
  EXPECT_NE(k.error().message.find("grid_prefilter_keep"), std::string::npos);
}

}  // namespace
}  // namespace touchline
