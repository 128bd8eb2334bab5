#include "touchline/metrics/detection_ap.h"

#include <gtest/gtest.h>

#include <cmath>

namespace touchline {
namespace {

Box B(double x, double y, double w = 10, double h = 10) { return {x, y, w, h}; }

TEST(EvaluateClassAp, NominalPerfectDetections) {
  ImageBoxes image{{B(0, 0), B(50, 50)}, {{B(0, 0), 0.9}, {B(50, 50), 0.8}}};
  const auto r = EvaluateClassAp({image});
  EXPECT_DOUBLE_EQ(r.ap50, 1.0);
  EXPECT_DOUBLE_EQ(r.ap, 1.0);
  EXPECT_DOUBLE_EQ(r.precision, 1.0);
  EXPECT_DOUBLE_EQ(r.recall, 1.0);
  EXPECT_DOUBLE_EQ(r.score_threshold, 0.8);
}

TEST(EvaluateClassAp, NominalHandComputedEnvelope) {
  // 3 truths; detections by score: TP, FP, TP, FP.
  // recall 1/3, 1/3, 2/3, 2/3; precision 1, 1/2, 2/3, 1/2; envelope 1, 2/3, 2/3, 1/2.
  // Recall points 0.00..0.33 (34 of them) read 1, 0.34..0.66 (33) read 2/3,
  // 0.67..1.00 (34) are unreachable and read 0: AP = (34 + 22) / 101.
  ImageBoxes image{{B(0, 0), B(100, 0), B(200, 0)},
                   {{B(0, 0), 0.9}, {B(300, 0), 0.8}, {B(100, 0), 0.7}, {B(400, 0), 0.6}}};
  ApOptions at50;
  at50.iou_thresholds = {0.5};
  const auto r = EvaluateClassAp({image}, at50);
  EXPECT_NEAR(r.ap50, 56.0 / 101.0, 1e-12);
  // Best F1: cut after the 3rd detection: P = 2/3, R = 2/3, F1 = 2/3 (the
  // first cut has P = 1, R = 1/3, F1 = 1/2).
  EXPECT_NEAR(r.best_f1, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(r.precision, 2.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.score_threshold, 0.7);
}

TEST(EvaluateClassAp, NominalOperatingPoint) {
  // Scores 0.9 TP, 0.8 FP, 0.7 TP, 0.6 FP against 3 truths; cut at 0.75:
  // 1 TP of 2 kept -> precision 1/2, recall 1/3.
  ImageBoxes image{{B(0, 0), B(100, 0), B(200, 0)},
                   {{B(0, 0), 0.9}, {B(300, 0), 0.8}, {B(100, 0), 0.7}, {B(400, 0), 0.6}}};
  ApOptions options;
  options.operating_score = 0.75;
  const auto r = EvaluateClassAp({image}, options);
  EXPECT_NEAR(r.precision_at_operating, 0.5, 1e-12);
  EXPECT_NEAR(r.recall_at_operating, 1.0 / 3.0, 1e-12);
  options.operating_score = 0.95;
  EXPECT_DOUBLE_EQ(EvaluateClassAp({image}, options).precision_at_operating, 0.0);
}

TEST(EvaluateClassAp, DegenerateNoDetectionsAndNoTruth) {
  const auto none = EvaluateClassAp({ImageBoxes{{B(0, 0)}, {}}});
  EXPECT_DOUBLE_EQ(none.ap50, 0.0);
  EXPECT_DOUBLE_EQ(none.ap, 0.0);
  EXPECT_DOUBLE_EQ(none.recall, 0.0);
  // No ground truth: AP is undefined (pycocotools -1), even with detections.
  const auto no_truth = EvaluateClassAp({ImageBoxes{{}, {{B(0, 0), 0.9}}}});
  EXPECT_TRUE(std::isnan(no_truth.ap50));
  EXPECT_TRUE(std::isnan(no_truth.ap));
  EXPECT_TRUE(std::isnan(EvaluateClassAp({}).ap));
  // An image without truth still contributes its false positives.
  const auto with_fp =
      EvaluateClassAp({ImageBoxes{{B(0, 0)}, {{B(0, 0), 0.5}}}, ImageBoxes{{}, {{B(0, 0), 0.9}}}},
                      {.iou_thresholds = {0.5}});
  // Sorted: FP (0.9), TP (0.5): recall 0, 1; precision 0, 1/2; envelope 1/2, 1/2.
  EXPECT_NEAR(with_fp.ap50, 0.5, 1e-12);
}

TEST(EvaluateClassAp, NominalDuplicatesAreFalsePositives) {
  // A lower-scored duplicate cannot lower AP: the envelope keeps precision 1
  // up to recall 1.
  const auto low_dup = EvaluateClassAp({ImageBoxes{{B(0, 0)}, {{B(0, 0), 0.9}, {B(0, 0), 0.8}}}});
  EXPECT_DOUBLE_EQ(low_dup.ap, 1.0);
  EXPECT_DOUBLE_EQ(low_dup.precision, 1.0);  // Best F1 cut drops the duplicate.
  // A loose box scored above a tight one: at IoU 0.5 the loose box (IoU
  // 8x10/(2*100-80) = 0.667) matches and the tight one is a duplicate; at
  // 0.7 and above the loose one is a FP first: recall 0, 1; precision 0, 1/2
  // -> AP 0.5. AP@[.5:.95] = (1 + 1 + 1 + 1 + 6 x 0.5) / 10 = 0.7 (0.5, 0.55,
  // 0.6, 0.65 < 0.667).
  const auto loose_first =
      EvaluateClassAp({ImageBoxes{{B(0, 0)}, {{B(2, 0), 0.9}, {B(0, 0), 0.8}}}});
  EXPECT_DOUBLE_EQ(loose_first.ap50, 1.0);
  EXPECT_DOUBLE_EQ(loose_first.ap75, 0.5);
  EXPECT_NEAR(loose_first.ap, 0.7, 1e-12);
}

TEST(EvaluateClassAp, DegenerateTiedScoresKeepInputOrder) {
  // Equal scores: a stable sort keeps input order, as pycocotools' mergesort.
  ApOptions at50;
  at50.iou_thresholds = {0.5};
  const auto fp_first =
      EvaluateClassAp({ImageBoxes{{B(0, 0)}, {{B(100, 0), 0.5}, {B(0, 0), 0.5}}}}, at50);
  EXPECT_NEAR(fp_first.ap50, 0.5, 1e-12);
  const auto tp_first =
      EvaluateClassAp({ImageBoxes{{B(0, 0)}, {{B(0, 0), 0.5}, {B(100, 0), 0.5}}}}, at50);
  EXPECT_NEAR(tp_first.ap50, 1.0, 1e-12);
  // The best-F1 cut treats the tie as one block: P = 1/2, R = 1.
  EXPECT_NEAR(tp_first.precision, 0.5, 1e-12);
  EXPECT_NEAR(tp_first.recall, 1.0, 1e-12);
}

TEST(EvaluateClassAp, NominalCrowdOfBoxesGreedyMatching) {
  // Truths A = [0,10], B = [5,15] overlap (IoU 1/3). Detection 1 (0.9) at
  // [3,13]: IoU with A 7/13 = 0.538, with B 8/12 = 0.667 -> takes B.
  // Detection 2 (0.8) at [1,11]: IoU with A 9/11 = 0.818 -> takes A.
  ImageBoxes crowd{{B(0, 0), B(5, 0)}, {{B(3, 0), 0.9}, {B(1, 0), 0.8}}};
  ApOptions two;
  two.iou_thresholds = {0.5, 0.7};
  const auto r = EvaluateClassAp({crowd}, two);
  EXPECT_DOUBLE_EQ(r.ap_per_iou[0], 1.0);
  // At 0.7 detection 1 matches nothing: recall 0, 1/2; precision 0, 1/2;
  // recall points 0..0.50 (51) read 1/2: AP = 25.5 / 101.
  EXPECT_NEAR(r.ap_per_iou[1], 25.5 / 101.0, 1e-12);

  // Greedy by score, not optimal assignment: A = [0,10], B = [3,13].
  // Detection 1 (0.9) at [1,11]: IoU A 9/11 = 0.818, B 8/12 = 0.667 -> takes A.
  // Detection 2 (0.8) at [-2,8]: IoU A 8/12 = 0.667, B 5/15 = 0.333 -> nothing
  // left, a false positive, although det1 -> B, det2 -> A would match both.
  ImageBoxes steal{{B(0, 0), B(3, 0)}, {{B(1, 0), 0.9}, {B(-2, 0), 0.8}}};
  ApOptions at50;
  at50.iou_thresholds = {0.5};
  const auto greedy = EvaluateClassAp({steal}, at50);
  EXPECT_NEAR(greedy.recall, 0.5, 1e-12);
  EXPECT_NEAR(greedy.ap50, 51.0 / 101.0, 1e-12);
}

TEST(EvaluateClassAp, NominalMaxDetectionsPerImage) {
  ImageBoxes image;
  image.truth = {B(0, 0)};
  for (int i = 0; i < 100; ++i) image.detections.push_back({B(1000 + 20 * i, 0), 0.9});
  image.detections.push_back({B(0, 0), 0.1});  // The only TP ranks 101st.
  EXPECT_DOUBLE_EQ(EvaluateClassAp({image}).ap50, 0.0);
  ApOptions more;
  more.max_detections_per_image = 101;
  // Recall reaches 1 only at rank 101: precision 1/101 everywhere.
  EXPECT_NEAR(EvaluateClassAp({image}, more).ap50, 1.0 / 101.0, 1e-12);
}

TEST(EvaluateClassAp, NominalAcrossImagesSortedGlobally) {
  // Image 1: one TP at 0.6. Image 2: one FP at 0.9 and one TP at 0.3.
  // Global order: FP .9, TP .6, TP .3 -> recall 0, 1/2, 1; precision 0, 1/2,
  // 2/3; envelope 2/3, 2/3, 2/3 -> AP 2/3.
  const auto r = EvaluateClassAp({ImageBoxes{{B(0, 0)}, {{B(0, 0), 0.6}}},
                                  ImageBoxes{{B(0, 0)}, {{B(50, 0), 0.9}, {B(0, 0), 0.3}}}},
                                 {.iou_thresholds = {0.5}});
  EXPECT_NEAR(r.ap50, 2.0 / 3.0, 1e-12);
  EXPECT_EQ(r.num_truth, 2);
  EXPECT_EQ(r.num_detections, 3);
}

TEST(ApOptions, DefaultsAndInvalidInput) {
  const auto t = ApOptions::DefaultIouThresholds();
  ASSERT_EQ(t.size(), 10u);
  EXPECT_DOUBLE_EQ(t[0], 0.5);
  EXPECT_NEAR(t[9], 0.95, 1e-12);
  ApOptions bad;
  bad.recall_points = 1;
  EXPECT_NE(bad.Validate().error().message.find("recall_points"), std::string::npos);
  EXPECT_TRUE(std::isnan(MeanIgnoringNan({NAN})));
  EXPECT_DOUBLE_EQ(MeanIgnoringNan({0.2, NAN, 0.4}), 0.3);
}

}  // namespace
}  // namespace touchline
