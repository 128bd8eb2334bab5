#include "touchline/metrics/keypoint_ap.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "touchline/io/coco_keypoints.h"
#include "touchline/testing/test_data.h"

namespace touchline {
namespace {

// A standing person: keypoint k at (x + 3k, y + 7k), all visible. Its
// prediction's keypoint extent is 48 x 112 = 5376 px^2 (COCO "medium").
KeypointTriples Skeleton(double x, double y, double third = 2) {
  KeypointTriples kp{};
  for (int k = 0; k < kCocoNumKeypoints; ++k) kp[k] = {x + 3 * k, y + 7 * k, third};
  return kp;
}

KeypointGroundTruth Person(std::int64_t image, std::int64_t id, double x, double y,
                           double area = 5000) {
  KeypointGroundTruth g;
  g.image_id = image;
  g.id = id;
  g.box = {x, y, 50, 120};
  g.area = area;
  g.keypoints = Skeleton(x, y);
  g.num_keypoints = kCocoNumKeypoints;
  return g;
}

// A crowd region (or, with crowd = false, a person without keypoints):
// all keypoints unlabelled, as COCO stores them.
KeypointGroundTruth Unlabelled(std::int64_t image, std::int64_t id, Box box, bool crowd) {
  KeypointGroundTruth g;
  g.image_id = image;
  g.id = id;
  g.box = box;
  g.area = box.Area();
  g.iscrowd = crowd;
  return g;
}

KeypointPrediction Guess(std::int64_t image, double x, double y, double score) {
  return {image, Skeleton(x, y, 0.5), score};
}

KeypointPrediction Copy(const KeypointGroundTruth& g, double score) {
  KeypointPrediction p{g.image_id, g.keypoints, score};
  for (auto& k : p.keypoints) k[2] = 1;
  return p;
}

// Only the nose labelled, at (x, y); area 10000.
KeypointGroundTruth NoseOnly(std::int64_t image, std::int64_t id, double x, double y) {
  KeypointGroundTruth g;
  g.image_id = image;
  g.id = id;
  g.box = {x - 10, y - 10, 100, 100};
  g.area = 10000;
  g.keypoints[0] = {x, y, 2};
  g.num_keypoints = 1;
  return g;
}

// Displacement of the nose that gives OKS 0.72 against NoseOnly:
// d^2 = -ln(0.72) * 2 * area * (2 sigma_nose)^2.
double NoseShiftForOks072() { return std::sqrt(-std::log(0.72) * 2 * 10000 * 0.052 * 0.052); }

KeypointEvalResult Eval(const std::vector<KeypointGroundTruth>& gts,
                        const std::vector<KeypointPrediction>& preds,
                        const KeypointEvalOptions& options = {}) {
  auto r = EvaluateKeypoints(gts, preds, options);
  EXPECT_TRUE(r) << r.error().ToString();
  return r ? *r : KeypointEvalResult{};
}

TEST(ComputeOks, NominalOneKeypointDisplaced) {
  // Nose exact, left shoulder 5 px off (3, 4); area 10000; other keypoints
  // unlabelled, so a prediction far off there changes nothing.
  // OKS = (1 + exp(-25 / (2 * 10000 * (2 * 0.079)^2))) / 2.
  KeypointGroundTruth g = NoseOnly(1, 1, 50, 50);
  g.keypoints[5] = {60, 70, 1};
  g.num_keypoints = 2;
  KeypointPrediction p{1, {}, 1};
  p.keypoints[0] = {50, 50, 1};
  p.keypoints[5] = {63, 74, 1};
  p.keypoints[16] = {900, -900, 1};
  const double sigmas_ls = 0.079;
  const double expected = (1 + std::exp(-25.0 / (2 * 10000 * std::pow(2 * sigmas_ls, 2)))) / 2;
  const double oks = ComputeOks(g, p, KeypointEvalOptions::CocoSigmas());
  EXPECT_NEAR(oks, expected, 1e-15);
  EXPECT_NEAR(oks, 0.9755804198445521, 1e-15);  // Value from Python with the same formula.
  EXPECT_DOUBLE_EQ(ComputeOks(g, Copy(g, 1), KeypointEvalOptions::CocoSigmas()), 1.0);
}

TEST(ComputeOks, NominalUnlabelledUsesEnlargedBox) {
  // Box (100, 100, 50, 80) grown by its size: x in [50, 200], y in [20, 260].
  const KeypointGroundTruth crowd = Unlabelled(1, 1, {100, 100, 50, 80}, true);
  const auto& sigmas = KeypointEvalOptions::CocoSigmas();
  KeypointPrediction inside{1, {}, 1};
  for (auto& k : inside.keypoints) k = {60, 250, 1};  // Outside the box, inside the grown box.
  EXPECT_DOUBLE_EQ(ComputeOks(crowd, inside, sigmas), 1.0);
  // All keypoints at (210, 10): 10 px beyond x1 and 10 px above y0, so
  // d^2 = 200 for every keypoint and the mean runs over all 17.
  KeypointPrediction outside{1, {}, 1};
  for (auto& k : outside.keypoints) k = {210, 10, 1};
  double expected = 0;
  for (double s : sigmas) expected += std::exp(-200 / (4 * s * s) / 4000 / 2);
  expected /= 17;
  EXPECT_NEAR(ComputeOks(crowd, outside, sigmas), expected, 1e-15);
  EXPECT_NEAR(ComputeOks(crowd, outside, sigmas), 0.27544412194296336, 1e-15);
}

TEST(KeypointEvalOptions, NominalCocoDefaults) {
  const KeypointEvalOptions o;
  ASSERT_TRUE(o.Validate());
  EXPECT_DOUBLE_EQ(o.sigmas[0], 0.026);
  EXPECT_DOUBLE_EQ(o.sigmas[11], 0.107);
  EXPECT_DOUBLE_EQ(o.sigmas[16], 0.089);
  ASSERT_EQ(o.oks_thresholds.size(), 10u);
  EXPECT_EQ(o.oks_thresholds[0], 0.5);
  EXPECT_EQ(o.oks_thresholds[5], 0.75);  // Exactly, so ap75 is found as in summarize().
  EXPECT_EQ(o.oks_thresholds[9], 0.95);
  EXPECT_EQ(o.max_detections, 20);
  EXPECT_EQ(o.recall_points, 101);
  EXPECT_EQ(o.medium_area.min_px2, 1024);
  EXPECT_EQ(o.medium_area.max_px2, 9216);
}

TEST(KeypointEvalOptions, InvalidInput) {
  const auto expect_bad = [](KeypointEvalOptions o, const std::string& needle) {
    const auto s = o.Validate();
    ASSERT_FALSE(s) << needle;
    EXPECT_NE(s.error().message.find(needle), std::string::npos) << s.error().message;
    EXPECT_FALSE(EvaluateKeypoints({}, {}, o));
  };
  KeypointEvalOptions o;
  o.sigmas[3] = 0;
  expect_bad(o, "sigmas[3] (left_ear)");
  o = {};
  o.max_detections = 0;
  expect_bad(o, "max_detections: 0");
  o = {};
  o.oks_thresholds = {};
  expect_bad(o, "oks_thresholds: empty");
  o.oks_thresholds = {0.5, 1.5};
  expect_bad(o, "oks_thresholds[1]: 1.5");
  o.oks_thresholds = {0.6, 0.5};
  expect_bad(o, "strictly increasing");
  o = {};
  o.recall_points = 1;
  expect_bad(o, "recall_points: 1");
  o = {};
  o.medium_area = {100, 10};
  expect_bad(o, "medium_area");
}

TEST(EvaluateKeypoints, NominalPerfectPredictions) {
  const std::vector<KeypointGroundTruth> gts = {Person(1, 1, 0, 0), Person(1, 2, 200, 0),
                                                Person(2, 3, 0, 0)};
  const auto r = Eval(gts, {Copy(gts[0], 0.9), Copy(gts[1], 0.8), Copy(gts[2], 0.7)});
  EXPECT_DOUBLE_EQ(r.ap.value_or(-1), 1.0);
  EXPECT_DOUBLE_EQ(r.ap50.value_or(-1), 1.0);
  EXPECT_DOUBLE_EQ(r.ap75.value_or(-1), 1.0);
  EXPECT_DOUBLE_EQ(r.ar.value_or(-1), 1.0);
  EXPECT_DOUBLE_EQ(r.ap_medium.value_or(-1), 1.0);  // All three have area 5000.
  EXPECT_DOUBLE_EQ(r.ar_medium.value_or(-1), 1.0);
  EXPECT_FALSE(r.ap_large.has_value());  // No large person: COCO prints -1.
  EXPECT_FALSE(r.ar_large.has_value());
  ASSERT_EQ(r.ap_per_threshold.size(), 10u);
  EXPECT_EQ(r.num_gt, 3);
  EXPECT_EQ(r.num_predictions, 3);
  EXPECT_EQ(r.num_images, 2);
}

TEST(EvaluateKeypoints, NominalFalsePositiveAboveTruePositive) {
  // Two people; a far-off guess (0.9) ranks above the copy of one (0.8):
  // recall 0, 1/2; precision 0, 1/2; envelope 1/2, 1/2. Recall points
  // 0.00..0.50 (51) read 1/2, the rest are unreachable: AP = 25.5 / 101 at
  // every threshold.
  const std::vector<KeypointGroundTruth> gts = {Person(1, 1, 0, 0), Person(1, 2, 200, 0)};
  const auto r = Eval(gts, {Guess(1, 1000, 1000, 0.9), Copy(gts[0], 0.8)});
  EXPECT_DOUBLE_EQ(r.ap.value_or(-1), 25.5 / 101);
  EXPECT_DOUBLE_EQ(r.ap50.value_or(-1), 25.5 / 101);
  EXPECT_DOUBLE_EQ(r.ar.value_or(-1), 0.5);
}

TEST(EvaluateKeypoints, NominalHandComputedEnvelope) {
  // Three people; TP, FP, TP, FP by score: recall 1/3, 1/3, 2/3, 2/3;
  // precision 1, 1/2, 2/3, 1/2; envelope 1, 2/3, 2/3, 1/2. Points 0..0.33
  // (34) read 1, 0.34..0.66 (33) read 2/3: AP = (34 + 22) / 101. COCO's
  // precision is TP / (TP + FP + eps), so the first 1 is 1 - 2.2e-16.
  const std::vector<KeypointGroundTruth> gts = {Person(1, 1, 0, 0), Person(1, 2, 200, 0),
                                                Person(1, 3, 400, 0)};
  const auto r = Eval(gts, {Copy(gts[0], 0.9), Guess(1, 1000, 1000, 0.8), Copy(gts[1], 0.7),
                            Guess(1, 2000, 1000, 0.6)});
  EXPECT_NEAR(r.ap.value_or(-1), 56.0 / 101, 1e-12);
  EXPECT_NEAR(r.ar.value_or(-1), 2.0 / 3, 1e-15);
}

TEST(EvaluateKeypoints, NominalOksBetweenThresholds) {
  // OKS 0.72 matches at 0.50..0.70 (5 thresholds) and is a false positive
  // at 0.75..0.95: AP = 0.5, AP50 = 1, AP75 = 0, AR = 0.5.
  const KeypointGroundTruth g = NoseOnly(1, 1, 100, 100);
  KeypointPrediction p = Copy(g, 0.9);
  p.keypoints[0][0] += NoseShiftForOks072();
  ASSERT_NEAR(ComputeOks(g, p, KeypointEvalOptions::CocoSigmas()), 0.72, 1e-12);
  const auto r = Eval({g}, {p});
  EXPECT_NEAR(r.ap.value_or(-1), 0.5, 1e-12);
  EXPECT_NEAR(r.ap50.value_or(-1), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.ap75.value_or(-1), 0.0);
  EXPECT_DOUBLE_EQ(r.ar.value_or(-1), 0.5);
  EXPECT_DOUBLE_EQ(r.ar50.value_or(-1), 1.0);
  EXPECT_DOUBLE_EQ(r.ar75.value_or(-1), 0.0);
  ASSERT_EQ(r.ar_per_threshold.size(), 10u);
  EXPECT_DOUBLE_EQ(r.ar_per_threshold[4], 1.0);  // 0.70
  EXPECT_DOUBLE_EQ(r.ar_per_threshold[5], 0.0);  // 0.75
}

TEST(EvaluateKeypoints, NominalCrowdRegionAbsorbsPredictions) {
  // Two guesses inside a crowd region rank above the one true positive:
  // both are ignored (a crowd region can be matched any number of times),
  // so AP stays 1.
  const KeypointGroundTruth person = Person(1, 1, 0, 0);
  const KeypointGroundTruth crowd = Unlabelled(1, 2, {500, 500, 100, 100}, true);
  const std::vector<KeypointPrediction> preds = {Guess(1, 520, 520, 0.95), Guess(1, 530, 530, 0.9),
                                                 Copy(person, 0.8)};
  const auto r = Eval({person, crowd}, preds);
  EXPECT_NEAR(r.ap.value_or(-1), 1.0, 1e-12);
  EXPECT_EQ(r.num_gt, 1);
  EXPECT_EQ(r.num_gt_ignored, 1);
  // The same region as a person without keypoints (not crowd) is ignored
  // too but absorbs one prediction only: the second guess is a false
  // positive. Recall 0, 0, 1; precision 0, 0, 1/2: AP = 0.5.
  const KeypointGroundTruth unlabelled = Unlabelled(1, 2, {500, 500, 100, 100}, false);
  const auto r2 = Eval({person, unlabelled}, preds);
  EXPECT_DOUBLE_EQ(r2.ap.value_or(-1), 0.5);
  EXPECT_EQ(r2.num_gt, 1);
}

TEST(EvaluateKeypoints, NominalRegularPersonBeforeCrowd) {
  // A prediction with OKS 0.72 to a person standing in a crowd region (and
  // OKS 1 to the region) is that person's true positive at 0.50..0.70; at
  // 0.75..0.95 it falls to the crowd region and is ignored, not a false
  // positive. A second person is found perfectly at a lower score.
  // t <= 0.70: AP_t = 1. t >= 0.75: recall 0, 1/2; precision 0, 1: AP_t = 51/101.
  const KeypointGroundTruth near = NoseOnly(1, 1, 520, 520);
  const KeypointGroundTruth crowd = Unlabelled(1, 2, {500, 500, 100, 100}, true);
  const KeypointGroundTruth other = Person(1, 3, 0, 0);
  KeypointPrediction p = Guess(1, 520, 520, 0.9);
  p.keypoints[0] = {520 + NoseShiftForOks072(), 520, 1};
  const std::vector<KeypointPrediction> preds = {p, Copy(other, 0.8)};
  const auto r = Eval({near, crowd, other}, preds);
  EXPECT_NEAR(r.ap.value_or(-1), (5 + 5 * 51.0 / 101) / 10, 1e-12);
  // Without the crowd region the prediction is a false positive at t >=
  // 0.75: precision 0, 1/2, AP_t = 25.5/101.
  const auto r2 = Eval({near, other}, preds);
  EXPECT_NEAR(r2.ap.value_or(-1), (5 + 5 * 25.5 / 101) / 10, 1e-12);
}

TEST(EvaluateKeypoints, NominalPeopleWithoutKeypointsAreIgnored) {
  // A person with num_keypoints 0 and no prediction is not a miss.
  const KeypointGroundTruth person = Person(1, 1, 0, 0);
  const KeypointGroundTruth bare = Unlabelled(2, 2, {0, 0, 50, 100}, false);
  const auto r = Eval({person, bare}, {Copy(person, 0.5)});
  EXPECT_NEAR(r.ap.value_or(-1), 1.0, 1e-12);
  EXPECT_EQ(r.num_gt, 1);
  EXPECT_EQ(r.num_gt_ignored, 1);
  // Only ignored ground truth: AP undefined (COCO -1).
  const auto only = Eval({bare}, {});
  EXPECT_FALSE(only.ap.has_value());
  EXPECT_FALSE(only.ar.has_value());
  EXPECT_TRUE(only.ap_per_threshold.empty());
}

TEST(EvaluateKeypoints, NominalMaxDetectionsCut) {
  // 20 guesses rank above the true positive: cut at 20, it is never seen.
  const KeypointGroundTruth person = Person(1, 1, 0, 0);
  std::vector<KeypointPrediction> preds;
  for (int i = 0; i < 20; ++i) preds.push_back(Guess(1, 1000 + 100 * i, 1000, 0.9 - 0.01 * i));
  preds.push_back(Copy(person, 0.1));
  const auto r = Eval({person}, preds);
  EXPECT_DOUBLE_EQ(r.ap.value_or(-1), 0.0);
  EXPECT_DOUBLE_EQ(r.ar.value_or(-1), 0.0);
  EXPECT_EQ(r.num_predictions, 20);
  EXPECT_EQ(r.num_predictions_dropped, 1);
  // With room for 21 it is found last: precision 1/21 everywhere.
  KeypointEvalOptions options;
  options.max_detections = 21;
  const auto r21 = Eval({person}, preds, options);
  EXPECT_NEAR(r21.ap.value_or(-1), 1.0 / 21, 1e-12);
  EXPECT_DOUBLE_EQ(r21.ar.value_or(-1), 1.0);
}

TEST(EvaluateKeypoints, NominalMediumLargeSplit) {
  // A medium person (area 5000) found, a large one (20000) missed, and a
  // tiny guess (keypoint extent 9 x 8 = 72 px^2) ranked first.
  const KeypointGroundTruth medium = Person(1, 1, 0, 0, 5000);
  const KeypointGroundTruth large = Person(1, 2, 300, 0, 20000);
  KeypointPrediction tiny{1, {}, 0.95};
  for (int k = 0; k < kCocoNumKeypoints; ++k) {
    tiny.keypoints[k] = {900.0 + 3 * (k % 4), 900.0 + 2 * (k / 4), 1};
  }
  const auto r = Eval({medium, large}, {tiny, Copy(medium, 0.9)});
  // All: FP, TP against 2 people: AP = 25.5/101.
  EXPECT_DOUBLE_EQ(r.ap.value_or(-1), 25.5 / 101);
  EXPECT_DOUBLE_EQ(r.ar.value_or(-1), 0.5);
  // Medium: the large person is ignored, the unmatched tiny guess lies
  // outside the range and is ignored: AP 1.
  EXPECT_NEAR(r.ap_medium.value_or(-1), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.ar_medium.value_or(-1), 1.0);
  // Large: the copy matches the (ignored) medium person and is ignored, the
  // tiny guess too: nothing counts, AP 0, AR 0.
  EXPECT_DOUBLE_EQ(r.ap_large.value_or(-1), 0.0);
  EXPECT_DOUBLE_EQ(r.ar_large.value_or(-1), 0.0);
}

TEST(EvaluateKeypoints, NominalPredictionsOnImagesWithoutGroundTruth) {
  // Image 2 has no people; its prediction (0.9) is a false positive ranked
  // above image 1's true positive: precision 0, 1/2, envelope 1/2: AP 0.5.
  const KeypointGroundTruth person = Person(1, 1, 0, 0);
  const auto r = Eval({person}, {Copy(person, 0.5), Guess(2, 0, 0, 0.9)});
  EXPECT_DOUBLE_EQ(r.ap.value_or(-1), 0.5);
  EXPECT_EQ(r.num_images, 2);
  // No ground truth at all: undefined, whatever the predictions.
  const auto none = Eval({}, {Guess(2, 0, 0, 0.9)});
  EXPECT_FALSE(none.ap.has_value());
  EXPECT_EQ(none.num_predictions, 1);
}

TEST(EvaluateKeypoints, NominalTiedScoresKeepImageOrder) {
  // Equal scores across images: the stable sort keeps ascending image ids
  // (COCOeval's imgIds order), whatever the input order.
  const KeypointGroundTruth in3 = Person(3, 1, 0, 0);
  const auto tp_first = Eval({in3}, {Guess(5, 0, 0, 0.5), Copy(in3, 0.5)});
  EXPECT_NEAR(tp_first.ap.value_or(-1), 1.0, 1e-12);  // TP, FP: precision 1, 1/2.
  const KeypointGroundTruth in5 = Person(5, 1, 0, 0);
  const auto fp_first = Eval({in5}, {Copy(in5, 0.5), Guess(3, 0, 0, 0.5)});
  EXPECT_DOUBLE_EQ(fp_first.ap.value_or(-1), 0.5);  // FP, TP: envelope 1/2.
  // Within one image, ties keep the input order.
  const KeypointGroundTruth a = Person(1, 1, 0, 0);
  EXPECT_NEAR(Eval({a}, {Copy(a, 0.5), Guess(1, 900, 0, 0.5)}).ap.value_or(-1), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(Eval({a}, {Guess(1, 900, 0, 0.5), Copy(a, 0.5)}).ap.value_or(-1), 0.5);
}

TEST(EvaluateKeypoints, NominalDuplicateIsFalsePositive) {
  // A second copy of the same person cannot take it again; ranked below the
  // first it leaves AP at 1 (envelope), ranked above a second person's copy
  // it costs precision.
  const KeypointGroundTruth a = Person(1, 1, 0, 0);
  const KeypointGroundTruth b = Person(1, 2, 300, 0);
  EXPECT_NEAR(Eval({a}, {Copy(a, 0.9), Copy(a, 0.8)}).ap.value_or(-1), 1.0, 1e-12);
  // TP, FP, TP against 2: recall 1/2, 1/2, 1; precision 1, 1/2, 2/3;
  // envelope 1, 2/3, 2/3: (51 + 50 * 2/3) / 101.
  const auto r = Eval({a, b}, {Copy(a, 0.9), Copy(a, 0.8), Copy(b, 0.7)});
  EXPECT_NEAR(r.ap.value_or(-1), (51 + 50 * 2.0 / 3) / 101, 1e-12);
}

TEST(EvaluateKeypoints, DegenerateEmptyInput) {
  const auto empty = Eval({}, {});
  EXPECT_FALSE(empty.ap.has_value());
  EXPECT_FALSE(empty.ap50.has_value());
  EXPECT_FALSE(empty.ar.has_value());
  EXPECT_EQ(empty.num_images, 0);
  const auto missed = Eval({Person(1, 1, 0, 0)}, {});
  EXPECT_DOUBLE_EQ(missed.ap.value_or(-1), 0.0);
  EXPECT_DOUBLE_EQ(missed.ar.value_or(-1), 0.0);
  // Custom thresholds without 0.5 / 0.75: ap50 / ap75 undefined, as in summarize().
  KeypointEvalOptions options;
  options.oks_thresholds = {0.6, 0.9};
  const auto custom = Eval({Person(1, 1, 0, 0)}, {Copy(Person(1, 1, 0, 0), 1)}, options);
  EXPECT_DOUBLE_EQ(custom.ap.value_or(-1), 1.0 / (1 + std::numeric_limits<double>::epsilon()));
  EXPECT_FALSE(custom.ap50.has_value());
  EXPECT_FALSE(custom.ar75.has_value());
}

void ExpectInvalid(const std::vector<KeypointGroundTruth>& gts,
                   const std::vector<KeypointPrediction>& preds, const std::string& needle) {
  const auto r = EvaluateKeypoints(gts, preds);
  ASSERT_FALSE(r) << needle;
  EXPECT_EQ(r.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(r.error().message.find(needle), std::string::npos) << r.error().message;
}

TEST(EvaluateKeypoints, InvalidInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const KeypointGroundTruth ok = Person(1, 7, 0, 0);
  KeypointGroundTruth g = ok;
  g.keypoints[3][0] = nan;
  ExpectInvalid({g}, {}, "ground truth #0 (id 7, image 1): keypoint 3 (left_ear): x, y = nan");
  g = ok;
  g.keypoints[2][2] = 3;
  ExpectInvalid({g}, {}, "keypoint 2 (right_eye): v = 3 (must be 0, 1 or 2)");
  g.keypoints[2][2] = 0.5;
  ExpectInvalid({g}, {}, "v = 0.5");
  g = ok;
  g.area = -1;
  ExpectInvalid({g}, {}, "area -1");
  g.area = nan;
  ExpectInvalid({g}, {}, "area nan");
  g = ok;
  g.box.w_px = -3;
  ExpectInvalid({g}, {}, "bbox size -3 x 120");
  g.box.w_px = nan;
  ExpectInvalid({g}, {}, "bbox has a non-finite value");
  ExpectInvalid({ok, Person(2, 7, 0, 0)}, {}, "ground truth #1 (id 7, image 2): duplicate id");
  g = ok;
  g.id = 0;
  ExpectInvalid({g}, {}, "id 0");
  g = ok;
  g.num_keypoints = 16;
  ExpectInvalid({g}, {}, "num_keypoints 16 but 17 keypoints have v > 0");
  KeypointPrediction p = Copy(ok, nan);
  ExpectInvalid({ok}, {Copy(ok, 1), p}, "prediction #1 (image 1): score nan");
  p = Copy(ok, 1);
  p.keypoints[16][1] = std::numeric_limits<double>::infinity();
  ExpectInvalid({ok}, {p}, "prediction #0 (image 1): keypoint 16 (right_ankle)");
}

// The real pose-coco-mini annotations, read by io/coco_keypoints.h.
TEST(CocoKeypoints, NominalGroundTruthAsPredictionsScoresOne) {
  // Every person with keypoints predicted exactly (score 1): AP and AR are
  // exactly 1 overall and in both area ranges. Crowd regions and people
  // without keypoints are ignored and not predicted.
  const auto d = ReadCocoKeypoints(testing::RequireData("pose-coco-mini/person_keypoints.json"));
  ASSERT_TRUE(d) << d.error().ToString();
  std::vector<KeypointPrediction> preds;
  for (const KeypointGroundTruth& g : d->annotations) {
    if (g.iscrowd || g.num_keypoints == 0) continue;
    KeypointPrediction p{g.image_id, g.keypoints, 1.0};
    for (auto& k : p.keypoints) k[2] = 1;
    preds.push_back(p);
  }
  ASSERT_TRUE(CheckPredictionImages(*d, preds));
  const auto r = EvaluateKeypoints(d->annotations, preds);
  ASSERT_TRUE(r) << r.error().ToString();
  EXPECT_EQ(r->num_gt, 65);
  EXPECT_EQ(r->num_gt_ignored, 116 - 65);
  EXPECT_EQ(r->num_predictions, 65);
  for (const auto& [name, value] : {std::pair{"ap", r->ap},
                                    {"ap50", r->ap50},
                                    {"ap75", r->ap75},
                                    {"ap_medium", r->ap_medium},
                                    {"ap_large", r->ap_large},
                                    {"ar", r->ar},
                                    {"ar50", r->ar50},
                                    {"ar75", r->ar75},
                                    {"ar_medium", r->ar_medium},
                                    {"ar_large", r->ar_large}}) {
    ASSERT_TRUE(value.has_value()) << name;
    EXPECT_EQ(*value, 1.0) << name;
  }
}

}  // namespace
}  // namespace touchline
