#include "touchline/metrics/calibration_eval.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "touchline/calib/calibration_file.h"
#include "touchline/geometry/camera.h"
#include "touchline/geometry/pitch_model.h"
#include "touchline/testing/test_data.h"
#include "touchline/util/file.h"

namespace touchline {
namespace {

// numpy.percentile([1, 2, 3, 4], [50, 90]) = [2.5, 3.7].
TEST(Summarise, MatchesNumpyPercentile) {
  const Distribution d = Summarise({4, 1, 3, 2});
  EXPECT_DOUBLE_EQ(d.median, 2.5);
  EXPECT_NEAR(d.p90, 3.7, 1e-12);
  EXPECT_DOUBLE_EQ(d.mean, 2.5);
  EXPECT_EQ(d.count, 4);
  EXPECT_DOUBLE_EQ(Percentile({7}, 90), 7);
  EXPECT_TRUE(std::isnan(Summarise({}).median));
}

Homography BroadcastGt() {
  auto cam = LookAtCamera({1280, 720}, 1500, {52.5, 115, -20}, {60, 34, 0});
  return *HomographyFromCamera(*cam);
}

// est = gt o S with S a pitch translation by dx: G(T) = T shifted, so the
// IoU is (L - dx) / (L + dx); clipped to the template it is (L - dx) / L.
TEST(IouWhole, HandComputedTranslation) {
  const Homography gt = BroadcastGt();
  const double dx = 2.0;
  const cv::Matx33d shift(1, 0, -dx, 0, 1, 0, 0, 0, 1);
  auto est = Homography::FromImageFromPitch(gt.image_from_pitch * shift);
  ASSERT_TRUE(est);
  auto exact = IouWholeExact(gt, *est, 105, 68);
  ASSERT_TRUE(exact);
  EXPECT_NEAR(*exact, 103.0 / 107.0, 1e-6);
  EXPECT_NEAR(IouWhole(gt, *est, 105, 68, {.cell_m = 0.25}), 103.0 / 107.0, 2e-3);
  EXPECT_NEAR(IouWhole(gt, *est, 105, 68, {.cell_m = 0.25, .clip_to_pitch = true}), 103.0 / 105.0,
              2e-3);
  EXPECT_NEAR(IouWhole(gt, gt, 105, 68), 1.0, 1e-12);
  EXPECT_NEAR(*IouPart(gt, gt, {1280, 720}, 105, 68), 1.0, 1e-6);
}

// Raster and polygon computations agree on perturbed homographies.
TEST(IouWhole, RandomRasterMatchesPolygon) {
  const Homography gt = BroadcastGt();
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0, 1);
  int compared = 0;
  for (int t = 0; t < 10; ++t) {
    cv::Matx33d p = cv::Matx33d::eye();
    p(0, 2) = n(rng);
    p(1, 2) = n(rng);
    p(0, 0) += 0.02 * n(rng);
    p(1, 1) += 0.02 * n(rng);
    p(2, 0) = 1e-4 * n(rng);
    auto est = Homography::FromImageFromPitch(gt.image_from_pitch * p);
    ASSERT_TRUE(est);
    auto exact = IouWholeExact(gt, *est, 105, 68);
    if (!exact) continue;
    EXPECT_NEAR(IouWhole(gt, *est, 105, 68, {.cell_m = 0.25}), *exact, 5e-3);
    ++compared;
  }
  EXPECT_GT(compared, 7);
}

TEST(EvaluateCalibration, WorldCupNoiseFreeIsExactAndNoiseScales) {
  auto dir = testing::RequireData("worldcup2014-homographies");
  CalibrationEvalOptions o;
  o.split = "test";
  o.max_images = 30;
  o.noise_px = 0;
  auto exact = EvaluateCalibration(dir, o);
  ASSERT_TRUE(exact) << exact.error().ToString();
  EXPECT_EQ(exact->images_total, 186);
  EXPECT_GE(exact->images, 25);
  EXPECT_LT(exact->pitch_error_m.p90, 1e-3);
  EXPECT_LT(exact->reprojection_px.p90, 1e-2);
  ASSERT_TRUE(exact->iou_whole);
  EXPECT_GT(exact->iou_whole->median, 0.995);
  o.noise_px = 1;
  auto one = EvaluateCalibration(dir, o);
  o.noise_px = 2;
  auto two = EvaluateCalibration(dir, o);
  ASSERT_TRUE(one && two);
  // Sensible bounds for 1 px noise on ~13 keypoints per 720p frame.
  EXPECT_GT(one->pitch_error_m.median, 0.02);
  EXPECT_LT(one->pitch_error_m.median, 0.5);
  EXPECT_GT(one->iou_whole->median, 0.95);
  // First-order error propagation: twice the noise, about twice the error.
  EXPECT_NEAR(two->pitch_error_m.median / one->pitch_error_m.median, 2.0, 0.3);
  EXPECT_NEAR(two->reprojection_px.median / one->reprojection_px.median, 2.0, 0.3);
}

TEST(EvaluateCalibration, PitchKeypointsValidMatchesIndependentDlt) {
  auto dir = testing::RequireData("pitch-keypoints");
  CalibrationEvalOptions o;
  o.split = "valid";
  auto r = EvaluateCalibration(dir, o);
  ASSERT_TRUE(r) << r.error().ToString();
  EXPECT_EQ(r->images_total, 60);
  EXPECT_GT(r->images, 40);
  EXPECT_GT(r->points, 400);
  // Leave-one-out errors of a few px / tens of cm on real broadcast labels.
  EXPECT_GT(r->reprojection_px.median, 1.0);
  EXPECT_LT(r->reprojection_px.median, 10.0);
  EXPECT_LT(r->pitch_error_m.median, 1.0);
  // SOURCES.md lists valid/worldcup2_400 (53.9 px mean residual) as mislabelled.
  bool found = false;
  for (const auto& f : r->flagged) found |= f.rfind("worldcup2_400", 0) == 0;
  EXPECT_TRUE(found);
  // Independent: the in-sample mean residual of our own normalised DLT per
  // image, over the same images, has nearly the same median (LM can only lower it).
  std::vector<double> dlt_means;
  for (const auto& e : std::filesystem::directory_iterator(dir / "valid" / "labels")) {
    auto text = ReadFileToString(e.path());
    ASSERT_TRUE(text);
    auto label = ParseKeypointLabel(*text, e.path().string(), {1920, 1080});
    ASSERT_TRUE(label);
    if (label->points.size() < 6) continue;
    auto h = NormalisedDlt(label->points);
    ASSERT_TRUE(h);
    auto hom = Homography::FromImageFromPitch(*h);
    ASSERT_TRUE(hom);
    const auto res = ComputeResiduals(*hom, label->points, 1e9);
    double sum = 0;
    for (double v : res.residuals_px) sum += v;
    dlt_means.push_back(sum / res.residuals_px.size());
  }
  const double reported = r->extra["in_sample_px"]["median"].get<double>();
  const double dlt = Summarise(dlt_means).median;
  EXPECT_LE(reported, dlt * 1.02);
  EXPECT_GT(reported, dlt * 0.8);
  // SOURCES.md: plain-DLT per-image mean residual median 2.66 px (train+valid).
  EXPECT_NEAR(dlt, 2.66, 0.6);
}

TEST(EvaluateCalibration, SoccerTrackDistortionHelps) {
  auto dir = testing::RequireData("soccertrack-wide-cameras");
  auto left = ReadCvatPoints(dir / "left_keypoints.xml");
  ASSERT_TRUE(left) << left.error().ToString();
  EXPECT_EQ(left->points.size(), 38u);
  EXPECT_EQ(left->image_size_px, cv::Size(3072, 1728));
  auto right = ReadCvatPoints(dir / "right_keypoints.xml");
  ASSERT_TRUE(right);
  EXPECT_EQ(right->duplicates.size(), 2u);  // "(105,14.84)" and "(99.5,0)" are given twice.
  CalibrationEvalOptions o;
  auto r = EvaluateCalibration(dir, o);
  ASSERT_TRUE(r) << r.error().ToString();
  EXPECT_EQ(r->layout, CalibrationDatasetLayout::kCvatPoints);
  const double with = r->extra["with_distortion"]["reprojection_px"]["median"].get<double>();
  EXPECT_LT(with, 0.25 * r->reprojection_px.median);
  EXPECT_LT(with, 10);
}

TEST(EvaluateCalibration, InvalidInput) {
  CalibrationEvalOptions o;
  auto r = EvaluateCalibration(testing::TempDir() / "missing", o);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kNotFound);
  r = EvaluateCalibration(testing::TempDir(), o);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("not a calibration dataset"), std::string::npos);
  auto dir = testing::RequireData("pitch-keypoints");
  o.split = "test";  // Kept outside the shared folder (SOURCES.md).
  r = EvaluateCalibration(dir, o);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("split 'test'"), std::string::npos);
  o.split = "valid";
  o.min_points = 4;
  r = EvaluateCalibration(dir, o);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("min_points"), std::string::npos);
}

// Whole commands: calibrate a generated points file, draw it, and score a
// small subset, through the binary.
TEST(CalibrationCommands, CalibrateDrawAndEval) {
  const auto dir = testing::TempDir();
  auto cam = LookAtCamera({1280, 720}, 1500, {52.5, 115, -20}, {60, 34, 0});
  ASSERT_TRUE(cam);
  OrderedJson points;
  points["image_size"] = {{"width", 1280}, {"height", 720}};
  points["points"] = OrderedJson::array();
  for (const char* name :
       {"centre_spot", "halfway_far", "halfway_near", "right_penalty_area_far_corner",
        "right_penalty_area_near_corner", "right_penalty_spot", "centre_circle_right"}) {
    const auto k = FindKeypoint(DefaultPitchModel(), name);
    auto px = ProjectPoint(*cam, {k->position_m.x, k->position_m.y, 0});
    ASSERT_TRUE(px) << name;
    points["points"].push_back({{"image_px", {px->x, px->y}}, {"keypoint", name}});
  }
  ASSERT_TRUE(WriteFileAtomic(dir / "points.json", points.dump()));
  auto run = testing::RunTouchline(fmt::format("calibrate --points {} --out {} --json",
                                               (dir / "points.json").string(),
                                               (dir / "calib.json").string()));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  auto summary = ParseJson(run.out);
  ASSERT_TRUE(summary) << run.out;
  EXPECT_NEAR((*summary)["camera"]["focal_length_px"].get<double>(), 1500, 1);
  EXPECT_NEAR((*summary)["camera"]["height_m"].get<double>(), 20, 0.01);
  auto calib = LoadCalibration(dir / "calib.json");
  ASSERT_TRUE(calib) << calib.error().ToString();
  EXPECT_LT(calib->rms_px, 1e-3);

  cv::Mat frame(720, 1280, CV_8UC3, cv::Scalar(40, 120, 40));
  std::vector<uchar> png;
  ASSERT_TRUE(cv::imencode(".png", frame, png));
  ASSERT_TRUE(WriteFileAtomic(dir / "frame.png", std::string(png.begin(), png.end())));
  run = testing::RunTouchline(
      fmt::format("draw pitch --image {} --calib {} --out {}", (dir / "frame.png").string(),
                  (dir / "calib.json").string(), (dir / "overlay.png").string()));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "overlay.png"));

  // Errors: missing file (1), bad flag value (2), malformed points file (1).
  run = testing::RunTouchline(fmt::format("calibrate --points {} --out {}",
                                          (dir / "nope.json").string(), (dir / "c.json").string()));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("nope.json"), std::string::npos);
  run =
      testing::RunTouchline(fmt::format("calibrate --points {} --out {} --method lmeds",
                                        (dir / "points.json").string(), (dir / "c.json").string()));
  EXPECT_EQ(run.exit_code, 2);
  ASSERT_TRUE(WriteFileAtomic(
      dir / "bad.json", "{\"points\": [ {\"image_px\": [1, 2], \"keypoint\": \"nowhere\"} ]}"));
  run = testing::RunTouchline(fmt::format("calibrate --points {} --out {} --image-size 1280x720",
                                          (dir / "bad.json").string(), (dir / "c.json").string()));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("unknown keypoint 'nowhere'"), std::string::npos);

  run = testing::RunTouchline(
      fmt::format("eval calibration --dataset {} --split test --noise-px 1 --seed 3 "
                  "--max-images 10 --json",
                  testing::RequireData("worldcup2014-homographies").string()));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  auto report = ParseJson(run.out);
  ASSERT_TRUE(report) << run.out;
  for (const char* key :
       {"images", "points", "reprojection_px", "pitch_error_m", "iou_whole", "flagged"}) {
    EXPECT_TRUE(report->contains(key)) << key;
  }
  EXPECT_EQ((*report)["images"].get<int>(), 10);
  EXPECT_TRUE((*report)["reprojection_px"].contains("median"));
  EXPECT_TRUE((*report)["reprojection_px"].contains("p90"));
  EXPECT_TRUE((*report)["iou_whole"].contains("median"));
}

}  // namespace
}  // namespace touchline
