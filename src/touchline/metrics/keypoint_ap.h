// Human keypoint (pose) average precision by object keypoint similarity (OKS),
// the COCO keypoint evaluation (Lin et al. 2014, "Microsoft COCO"; definition
// at cocodataset.org/#keypoints-eval; the reference implementation is
// pycocotools' COCOeval with iouType='keypoints'). OKS plays the role IoU
// plays for boxes: per image, predictions sorted by score and cut to the 20
// best are matched greedily to ground-truth people at OKS thresholds
// 0.50:0.05:0.95; crowd regions and people without labelled keypoints are
// ignored; AP is the 101-point interpolated precision envelope. doc/metrics.md
// states every convention and the hand-computed test cases.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "touchline/math/box.h"
#include "touchline/pose/coco_keypoint_data.h"
#include "touchline/util/status.h"

namespace touchline {

// Inclusive range of ground-truth `area` (px^2), as COCOeval's areaRng.
struct AreaRange {
  double min_px2 = 0;
  double max_px2 = 1e10;
};

struct KeypointEvalOptions {
  // Per-keypoint OKS constants sigma_i (COCO's, from the spread of human
  // re-annotation of 5000 images; kappa_i = 2 sigma_i). Must be > 0.
  KeypointSigmas sigmas = CocoSigmas();
  // Predictions kept per image, best scores first; COCO keypoints' maxDets = 20.
  int max_detections = 20;
  // OKS thresholds, strictly increasing in (0, 1]; COCO's 0.50, 0.55, ...,
  // 0.95 computed as np.linspace(.5, .95, 10). 1.0 is applied as 1 - 1e-10.
  std::vector<double> oks_thresholds = DefaultOksThresholds();
  // Evenly spaced recall points in [0, 1] (np.linspace(0, 1, n)); COCO: 101.
  int recall_points = 101;
  // COCO keypoint area ranges on the ground-truth `area`: all, medium
  // [32^2, 96^2], large [96^2, 1e10] (1e5^2). COCO has no "small" range for
  // keypoints: people that small are not annotated with keypoints.
  AreaRange all_area = {0, 1e10};
  AreaRange medium_area = {32.0 * 32.0, 96.0 * 96.0};
  AreaRange large_area = {96.0 * 96.0, 1e10};

  static KeypointSigmas CocoSigmas();
  static std::vector<double> DefaultOksThresholds();
  Status Validate() const;
};

struct KeypointEvalResult {
  // COCOeval.summarize() for keypoints (stats[0..9]); nullopt where it
  // prints -1 (no non-ignored ground truth in that area range, or, for
  // ap50/ap75, no threshold equal to 0.5/0.75).
  std::optional<double> ap;         // AP@[.50:.95], area all.
  std::optional<double> ap50;       // AP@.50.
  std::optional<double> ap75;       // AP@.75.
  std::optional<double> ap_medium;  // AP@[.50:.95], area medium.
  std::optional<double> ap_large;   // AP@[.50:.95], area large.
  std::optional<double> ar;         // Recall averaged over thresholds, area all.
  std::optional<double> ar50;
  std::optional<double> ar75;
  std::optional<double> ar_medium;
  std::optional<double> ar_large;
  // Area all, one value per threshold (empty when ap is nullopt).
  std::vector<double> ap_per_threshold;
  std::vector<double> ar_per_threshold;

  int num_gt = 0;           // Ground truth people not ignored (area all): recall's denominator.
  int num_gt_ignored = 0;   // Crowd regions and people without labelled keypoints.
  int num_predictions = 0;  // Evaluated (after the per-image cap).
  int num_predictions_dropped = 0;  // Beyond max_detections in their image.
  int num_images = 0;               // Images with ground truth or predictions.
};

// COCOeval's OKS of one prediction against one ground-truth person:
//   OKS = mean over labelled keypoints i of exp(-d_i^2 / (2 s^2 kappa_i^2)),
// d_i the pixel distance, s^2 = gt.area (+ machine epsilon), kappa_i =
// 2 sigma_i. When the gt has no labelled keypoint (crowd regions), d_i is the
// distance from each predicted keypoint to the gt box enlarged by its own
// width/height on every side ([x - w, x + 2w] x [y - h, y + 2h]) and the mean
// runs over all 17 keypoints. Assumes finite inputs (EvaluateKeypoints checks).
double ComputeOks(const KeypointGroundTruth& gt, const KeypointPrediction& prediction,
                  const KeypointSigmas& sigmas);

// COCO keypoint AP/AR of predictions against ground truth, exactly as
// COCOeval (iouType='keypoints') evaluate/accumulate/summarize compute them,
// for one category (person). The evaluated images are those with ground
// truth or predictions, in ascending id order; predictions on an image without
// ground truth are false positives. (pycocotools' loadRes refuses predictions
// on images absent from the ground-truth file; CheckPredictionImages in
// io/coco_keypoints.h does the same check for a file.) Within an image,
// ground truth and predictions keep their input order among ties, as
// pycocotools keeps file order. Errors (InvalidArgument, naming the entry and
// field): invalid options, non-finite numbers, v outside {0, 1, 2},
// num_keypoints not equal to the count of v > 0, negative area or box size,
// duplicate or zero ground-truth ids.
Result<KeypointEvalResult> EvaluateKeypoints(const std::vector<KeypointGroundTruth>& ground_truth,
                                             const std::vector<KeypointPrediction>& predictions,
                                             const KeypointEvalOptions& options = {});

}  // namespace touchline
