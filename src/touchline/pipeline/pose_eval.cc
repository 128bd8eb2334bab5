#include "touchline/pipeline/pose_eval.h"

#include <fmt/format.h>

#include <map>
#include <opencv2/imgcodecs.hpp>

#include "touchline/io/coco_keypoints.h"
#include "touchline/util/log.h"

namespace touchline {

std::string_view ToString(PoseEvalBoxes boxes) {
  return boxes == PoseEvalBoxes::kGroundTruth ? "gt" : "detected";
}

Result<PoseEvalBoxes> PoseEvalBoxesFromString(std::string_view text) {
  if (text == "gt") return PoseEvalBoxes::kGroundTruth;
  if (text == "detected") return PoseEvalBoxes::kDetected;
  return InvalidArgument(fmt::format("--boxes: expected gt or detected, got '{}'", text));
}

Status PoseEvalOptions::Validate() const {
  if (dataset_dir.empty() && annotations.empty())
    return InvalidArgument("eval pose: --dataset is required");
  TL_RETURN_IF_ERROR(pose.Validate());
  if (boxes == PoseEvalBoxes::kDetected) TL_RETURN_IF_ERROR(detector.Validate());
  return OkStatus();
}

Result<PoseEvalReport> EvaluatePose(const PoseEvalOptions& o) {
  TL_RETURN_IF_ERROR(o.Validate());
  const auto annotations =
      o.annotations.empty() ? o.dataset_dir / "person_keypoints.json" : o.annotations;
  const auto images_dir = o.images_dir.empty() ? o.dataset_dir / "images" : o.images_dir;
  TL_ASSIGN_OR_RETURN(CocoKeypointDataset dataset, ReadCocoKeypoints(annotations));
  TL_ASSIGN_OR_RETURN(auto estimator, PoseEstimator::Create(o.pose));
  std::unique_ptr<Detector> detector;
  if (o.boxes == PoseEvalBoxes::kDetected) {
    TL_ASSIGN_OR_RETURN(detector, Detector::Create(o.detector));
  }
  std::map<std::int64_t, std::vector<const KeypointGroundTruth*>> gt_of_image;
  for (const auto& a : dataset.annotations) gt_of_image[a.image_id].push_back(&a);

  PoseEvalReport report;
  report.boxes = o.boxes;
  report.model_path = estimator->Options().model_path;
  report.flip_test = estimator->Options().flip_test;
  std::vector<KeypointPrediction> predictions;
  double pose_ms = 0, detect_ms = 0;
  long long persons = 0;
  for (const CocoImage& image : dataset.images) {
    const auto path = images_dir / image.file_name;
    const cv::Mat bgr = cv::imread(path.string(), cv::IMREAD_COLOR);
    if (bgr.empty())
      return NotFound(fmt::format("{}: image {} ('{}') cannot be read", annotations.string(),
                                  image.id, path.string()));
    if (image.width_px > 0 && (bgr.cols != image.width_px || bgr.rows != image.height_px)) {
      return InvalidArgument(fmt::format("{}: image {} is {}x{} but the annotations say {}x{}",
                                         path.string(), image.id, bgr.cols, bgr.rows,
                                         image.width_px, image.height_px));
    }
    ++report.images;
    std::vector<Box> boxes;
    std::vector<double> box_scores;
    if (o.boxes == PoseEvalBoxes::kGroundTruth) {
      // Every non-crowd person box (those without labelled keypoints score
      // against ignored ground truth and are ignored, as in COCOeval).
      for (const auto* gt : gt_of_image[image.id]) {
        if (gt->iscrowd || gt->box.w_px < 1 || gt->box.h_px < 1) continue;
        boxes.push_back(gt->box);
        box_scores.push_back(1.0);
      }
    } else {
      const double t0 = MonotonicSeconds();
      TL_ASSIGN_OR_RETURN(auto dets, detector->Detect(bgr));
      detect_ms += 1000 * (MonotonicSeconds() - t0);
      for (const auto& d : dets) {
        if (d.role == Role::kBall || d.role == Role::kUnknown) continue;
        boxes.push_back(d.box);
        box_scores.push_back(d.score);
      }
    }
    TL_ASSIGN_OR_RETURN(auto poses, estimator->Estimate(bgr, boxes));
    const auto& t = estimator->LastTiming();
    pose_ms += t.crop_ms + t.forward_ms + t.decode_ms;
    persons += t.persons;
    for (size_t i = 0; i < poses.size(); ++i) {
      if (!poses[i]) continue;
      KeypointPrediction p;
      p.image_id = image.id;
      for (int k = 0; k < kNumCocoKeypoints; ++k) {
        const Keypoint& kp = poses[i]->keypoints[static_cast<size_t>(k)];
        p.keypoints[static_cast<size_t>(k)] = {kp.x_px, kp.y_px, kp.score};
      }
      p.score = box_scores[i] * poses[i]->score;
      predictions.push_back(p);
    }
  }
  if (!o.results_path.empty())
    TL_RETURN_IF_ERROR(WriteCocoKeypointResults(o.results_path, predictions));
  TL_ASSIGN_OR_RETURN(report.metrics, EvaluateKeypoints(dataset.annotations, predictions));
  report.instances = report.metrics.num_gt;
  report.predictions = static_cast<int>(predictions.size());
  report.ms_per_person = persons > 0 ? pose_ms / persons : 0;
  report.ms_per_image_detect = detector && report.images > 0 ? detect_ms / report.images : 0;
  return report;
}

OrderedJson PoseEvalReport::ToJson() const {
  OrderedJson j;
  j["instances"] = instances;
  j["ap"] = JsonOrNull(metrics.ap);
  j["ap50"] = JsonOrNull(metrics.ap50);
  j["ap75"] = JsonOrNull(metrics.ap75);
  j["ap_medium"] = JsonOrNull(metrics.ap_medium);
  j["ap_large"] = JsonOrNull(metrics.ap_large);
  j["ar"] = JsonOrNull(metrics.ar);
  j["ar50"] = JsonOrNull(metrics.ar50);
  j["ar75"] = JsonOrNull(metrics.ar75);
  j["boxes"] = std::string(ToString(boxes));
  j["images"] = images;
  j["predictions"] = predictions;
  j["ignored_gt"] = metrics.num_gt_ignored;
  j["ms_per_person"] = JsonOrNull(ms_per_person);
  if (boxes == PoseEvalBoxes::kDetected) j["ms_per_image_detect"] = JsonOrNull(ms_per_image_detect);
  j["model"] = model_path;
  j["flip_test"] = flip_test;
  return j;
}

}  // namespace touchline
