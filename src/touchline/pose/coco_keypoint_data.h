// COCO person-keypoint annotations and results as data (Lin et al. 2014,
// "Microsoft COCO"; cocodataset.org/#format-data): what the COCO readers of
// io/coco_keypoints.h fill and the OKS evaluation of metrics/keypoint_ap.h
// scores.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "touchline/math/box.h"

namespace touchline {

// COCO's 17 person keypoints, in the order of the `keypoints` arrays of
// person_keypoints_*.json (nose first, ankles last); the same order as
// pose/keypoints.h.
inline constexpr int kCocoNumKeypoints = 17;
inline constexpr std::array<std::string_view, kCocoNumKeypoints> kCocoKeypointNames = {
    "nose",           "left_eye",   "right_eye",   "left_ear",   "right_ear",   "left_shoulder",
    "right_shoulder", "left_elbow", "right_elbow", "left_wrist", "right_wrist", "left_hip",
    "right_hip",      "left_knee",  "right_knee",  "left_ankle", "right_ankle"};

// One (x, y, third value) triple per COCO keypoint, image pixels. The third
// value is the visibility flag in ground truth and a confidence in predictions.
using KeypointTriples = std::array<std::array<double, 3>, kCocoNumKeypoints>;
using KeypointSigmas = std::array<double, kCocoNumKeypoints>;

// One annotated person (a COCO `annotations` entry of the person category).
struct KeypointGroundTruth {
  std::int64_t image_id = 0;
  // Annotation id: unique, and not 0 (pycocotools stores matches by gt id and
  // reads 0 as "unmatched", so a match to id 0 would silently count as a
  // false positive; EvaluateKeypoints refuses it instead).
  std::int64_t id = 0;
  Box box;               // COCO `bbox` x, y, w, h in pixels.
  double area = 0;       // COCO `area` (segment area, px^2): the OKS scale s^2 and the area range.
  bool iscrowd = false;  // Crowd region: ignored; may absorb any number of predictions.
  // x, y, v with v = 0 not labelled, 1 labelled but hidden, 2 visible. Only
  // keypoints with v > 0 enter OKS.
  KeypointTriples keypoints{};
  // Number of keypoints with v > 0 (COCO stores it separately; a person with
  // none is ignored).
  int num_keypoints = 0;
};

// One predicted person (a COCO results entry: image_id, keypoints, score).
struct KeypointPrediction {
  std::int64_t image_id = 0;
  KeypointTriples keypoints{};  // x, y, per-keypoint confidence (unused by OKS).
  double score = 0;             // Person confidence: the ranking key.
};

}  // namespace touchline
