#include "touchline/metrics/detection_eval.h"

#include <fmt/format.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>

#include "touchline/detect/yolo_dataset.h"
#include "touchline/util/log.h"

namespace touchline {
namespace {

bool IsHuman(Role r) {
  return r == Role::kPlayer || r == Role::kGoalkeeper || r == Role::kReferee || r == Role::kPerson;
}

OrderedJson ClassJson(const ClassApResult& r) {
  OrderedJson j;
  j["ap50"] = JsonOrNull(r.ap50);
  j["ap"] = JsonOrNull(r.ap);
  j["ap75"] = JsonOrNull(r.ap75);
  j["precision"] = r.precision;
  j["recall"] = r.recall;
  j["f1"] = r.best_f1;
  j["score_threshold"] = r.score_threshold;
  j["precision_at_operating"] = r.precision_at_operating;
  j["recall_at_operating"] = r.recall_at_operating;
  j["truth"] = r.num_truth;
  j["detections"] = r.num_detections;
  return j;
}

}  // namespace

Status DetectionEvalOptions::Validate() const {
  if (dataset_path.empty()) return InvalidArgument("DetectionEvalOptions.dataset_path: empty");
  if (split.empty()) return InvalidArgument("DetectionEvalOptions.split: empty");
  if (unstretch_size && (unstretch_size->width <= 0 || unstretch_size->height <= 0)) {
    return InvalidArgument("DetectionEvalOptions.unstretch_size: must be positive");
  }
  if (max_images < 0) return InvalidArgument("DetectionEvalOptions.max_images: must be >= 0");
  TL_RETURN_IF_ERROR(detector.Validate());
  TL_RETURN_IF_ERROR(ap.Validate());
  return OkStatus();
}

OrderedJson DetectionEvalReport::ToJson() const {
  OrderedJson j;
  j["images"] = images;
  j["model"] = model;
  j["layout"] = layout;
  j["input_size"] = {input_size.width, input_size.height};
  j["tile"] = tiling;
  j["pitch_mask"] = pitch_mask;
  j["operating_score"] = operating_score;
  j["map50"] = JsonOrNull(map50);
  j["map"] = JsonOrNull(map);
  OrderedJson cls = OrderedJson::object();
  for (const auto& [name, r] : classes) cls[name] = ClassJson(r);
  j["classes"] = cls;
  j["person"] = ClassJson(person);
  j["ball"] = ClassJson(ball);
  j["ms_per_image"] = {{"pre", ms_per_image.pre_ms},
                       {"forward", ms_per_image.forward_ms},
                       {"post", ms_per_image.post_ms}};
  return j;
}

Result<DetectionEvalReport> EvaluateDetectionOnDataset(const DetectionEvalOptions& options) {
  TL_RETURN_IF_ERROR(options.Validate());
  TL_ASSIGN_OR_RETURN(YoloDataset dataset, OpenYoloDataset(options.dataset_path));
  TL_ASSIGN_OR_RETURN(std::vector<YoloSample> samples, dataset.Samples(options.split));
  if (options.max_images > 0 && static_cast<int>(samples.size()) > options.max_images) {
    samples.resize(options.max_images);
  }
  const auto& names = dataset.yaml.class_names;
  std::vector<std::optional<Role>> dataset_roles;
  for (const auto& name : names) {
    dataset_roles.push_back(RoleFromClassName(name));
    if (!dataset_roles.back()) {
      LogWarning("dataset class '{}' maps to no Touchline role; its boxes are not evaluated", name);
    }
  }
  TL_ASSIGN_OR_RETURN(std::unique_ptr<Detector> detector, Detector::Create(options.detector));
  // The roles this model can output decide which classes are scored.
  std::set<Role> model_roles;
  for (Role r : detector->Card().class_roles) {
    if (r != Role::kUnknown) model_roles.insert(r);
  }

  std::map<Role, std::vector<ImageBoxes>> per_role;
  std::vector<ImageBoxes> person_images, ball_images;
  DetectorTiming total;
  Progress progress("images", static_cast<long long>(samples.size()));
  for (size_t i = 0; i < samples.size(); ++i) {
    const YoloSample& s = samples[i];
    cv::Mat image = cv::imread(s.image_path.string(), cv::IMREAD_COLOR);
    if (image.empty())
      return ParseError(fmt::format("{}: cannot decode image", s.image_path.string()));
    if (options.unstretch_size) {
      cv::resize(image, image, *options.unstretch_size, 0, 0, cv::INTER_LINEAR);
    }
    TL_ASSIGN_OR_RETURN(std::vector<YoloLabel> labels,
                        ReadYoloLabels(s.label_path, static_cast<int>(names.size())));
    TL_ASSIGN_OR_RETURN(std::vector<Detection> dets, detector->Detect(image));
    const DetectorTiming& t = detector->LastTiming();
    total.pre_ms += t.pre_ms;
    total.forward_ms += t.forward_ms;
    total.post_ms += t.post_ms;
    total.passes += t.passes;

    for (Role r : model_roles) {
      ImageBoxes boxes;
      for (const auto& l : labels) {
        const auto lr = dataset_roles[l.class_id];
        if (lr && (r == Role::kPerson ? IsHuman(*lr) : *lr == r)) {
          boxes.truth.push_back(l.ToBox(image.size()));
        }
      }
      for (const auto& d : dets) {
        if (d.role == r) boxes.detections.push_back({d.box, d.score});
      }
      per_role[r].push_back(std::move(boxes));
    }
    ImageBoxes person, ball;
    for (const auto& l : labels) {
      const auto lr = dataset_roles[l.class_id];
      if (!lr) continue;
      if (IsHuman(*lr)) person.truth.push_back(l.ToBox(image.size()));
      if (*lr == Role::kBall) ball.truth.push_back(l.ToBox(image.size()));
    }
    for (const auto& d : dets) {
      if (IsHuman(d.role)) person.detections.push_back({d.box, d.score});
      if (d.role == Role::kBall) ball.detections.push_back({d.box, d.score});
    }
    person_images.push_back(std::move(person));
    ball_images.push_back(std::move(ball));
    progress.Update(static_cast<long long>(i + 1));
  }
  progress.Finish();

  DetectionEvalReport report;
  report.images = static_cast<int>(samples.size());
  report.model = options.detector.model_path;
  report.layout = std::string(ToString(detector->Layout()));
  report.input_size = detector->InputSize();
  report.tiling = options.detector.tiling.enabled;
  report.pitch_mask = options.detector.pitch_mask.enabled;
  report.operating_score = options.ap.operating_score;
  std::vector<double> ap50s, aps;
  for (const auto& [role, images] : per_role) {
    ClassApResult r = EvaluateClassAp(images, options.ap);
    ap50s.push_back(r.ap50);
    aps.push_back(r.ap);
    report.classes[std::string(ToString(role))] = r;
  }
  report.map50 = MeanIgnoringNan(ap50s);
  report.map = MeanIgnoringNan(aps);
  report.person = EvaluateClassAp(person_images, options.ap);
  report.ball = EvaluateClassAp(ball_images, options.ap);
  const double n = std::max(1, report.images);
  report.ms_per_image = {total.pre_ms / n, total.forward_ms / n, total.post_ms / n, total.passes};
  return report;
}

}  // namespace touchline
