// `touchline eval pose`: runs the top-down pose estimator on a COCO person
// keypoints dataset (annotations JSON + images) and scores it with COCO's
// OKS keypoint AP (metrics/keypoint_ap.h), on ground-truth person boxes (the
// pose model alone) or on boxes from Touchline's detector (the pipeline).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "touchline/detect/detector.h"
#include "touchline/metrics/keypoint_ap.h"
#include "touchline/pose/pose_estimator.h"
#include "touchline/util/json.h"
#include "touchline/util/status.h"

namespace touchline {

enum class PoseEvalBoxes { kGroundTruth, kDetected };
std::string_view ToString(PoseEvalBoxes boxes);  // "gt", "detected"
Result<PoseEvalBoxes> PoseEvalBoxesFromString(std::string_view text);

struct PoseEvalOptions {
  // Folder with person_keypoints.json and images/ (the layout of
  // ../shared/data/pose-coco-mini), or annotations given explicitly.
  std::filesystem::path dataset_dir;
  std::filesystem::path annotations;  // Default: dataset_dir/person_keypoints.json.
  std::filesystem::path images_dir;   // Default: dataset_dir/images.
  PoseEvalBoxes boxes = PoseEvalBoxes::kGroundTruth;
  PoseOptions pose;
  // Detector for kDetected; its person (or player/goalkeeper/referee)
  // detections become the boxes. A low threshold as for AP (a ranked list).
  DetectorOptions detector;
  // Instance score = box score x the mean score of the keypoints above the
  // pose's keypoint threshold (the SimpleBaseline rescoring), so that AP
  // ranks confident full poses first.
  // Also write the predictions as a COCO results JSON (checkable with
  // pycocotools' COCOeval elsewhere).
  std::filesystem::path results_path;

  PoseEvalOptions() { detector.confidence_threshold = 0.05f; }
  Status Validate() const;
};

struct PoseEvalReport {
  KeypointEvalResult metrics;
  PoseEvalBoxes boxes = PoseEvalBoxes::kGroundTruth;
  int images = 0;
  int instances = 0;  // Ground-truth people scored (not ignored).
  int predictions = 0;
  double ms_per_person = 0;        // Pose estimator only (crop + forward + decode).
  double ms_per_image_detect = 0;  // Detector, kDetected only.
  std::string model_path;
  bool flip_test = false;

  OrderedJson ToJson() const;
};

Result<PoseEvalReport> EvaluatePose(const PoseEvalOptions& options);

}  // namespace touchline
