#include "touchline/metrics/image_calibration_eval.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "touchline/calib/homography_estimation.h"
#include "touchline/io/calibration_labels.h"
#include "touchline/metrics/line_calibration_eval.h"
#include "touchline/util/file.h"
#include "touchline/util/log.h"

namespace touchline {

namespace fs = std::filesystem;

Status ImageCalibrationEvalOptions::Validate() const {
  if (split.empty()) return InvalidArgument("eval option 'split' must not be empty");
  if (methods.empty()) return InvalidArgument("eval option 'methods' must not be empty");
  if (original_size_px.width <= 0 || original_size_px.height <= 0 || working_size_px.width <= 0 ||
      working_size_px.height <= 0) {
    return InvalidArgument(
        "eval options 'original_size_px' and 'working_size_px' must be positive");
  }
  if (min_points < 1) return InvalidArgument("eval option 'min_points' must be >= 1");
  if (!(correct_px > 0)) return InvalidArgument("eval option 'correct_px' must be > 0");
  if (max_images < 0) return InvalidArgument("eval option 'max_images' must be >= 0");
  return calibration.Validate();
}

namespace {

double Ms(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void Score(const Homography& working_h, const cv::Matx33d& to_original,
           const std::vector<Correspondence>& points, ImageCalibrationResult* r) {
  auto h = Homography::FromImageFromPitch(to_original * working_h.image_from_pitch);
  if (!h) {
    r->accepted = false;
    r->error = h.error().message;
    return;
  }
  KeypointErrors(*h, points, &r->mean_px, &r->mean_m);
}

ImageCalibrationResult FromCalibration(const ImageCalibration& c) {
  ImageCalibrationResult r;
  r.accepted = true;
  r.source = c.source;
  r.quality = c.quality;
  r.precision = c.precision;
  r.precision_wide = c.precision_wide;
  r.rms_px = c.landmark_rms_px;
  r.landmarks = c.landmarks;
  r.inliers = c.landmark_inliers;
  r.supported_markings = c.supported_markings;
  return r;
}

}  // namespace

Result<ImageCalibrationEvalReport> EvaluateImageCalibration(const fs::path& dataset_dir,
                                                            const ImageCalibrationEvalOptions& o) {
  TL_RETURN_IF_ERROR(o.Validate());
  const fs::path labels_dir = dataset_dir / o.split / "labels";
  const fs::path images_dir = dataset_dir / o.split / "images";
  if (!fs::is_directory(labels_dir)) {
    return NotFound(fmt::format("{}: no labels folder (expected a pitch-keypoints split)",
                                labels_dir.string()));
  }
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(labels_dir)) {
    if (e.is_regular_file() && e.path().extension() == ".txt") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty())
    return NotFound(fmt::format("{}: no label files (*.txt)", labels_dir.string()));
  std::vector<size_t> picked;
  if (o.max_images == 0 || o.max_images >= static_cast<int>(files.size())) {
    for (size_t i = 0; i < files.size(); ++i) picked.push_back(i);
  } else {
    for (int k = 0; k < o.max_images; ++k) picked.push_back(k * files.size() / o.max_images);
  }
  bool need_model = false, need_lines = false;
  for (auto m : o.methods) {
    need_model |= m != ImageCalibrationMethod::kLines;
    need_lines |= m != ImageCalibrationMethod::kModel;
  }
  ImageCalibrationOptions model_options = o.calibration;
  model_options.method = ImageCalibrationMethod::kModel;
  ImageCalibrationOptions lines_options = o.calibration;
  lines_options.method = ImageCalibrationMethod::kLines;
  std::unique_ptr<ImageCalibrator> model_calibrator, lines_calibrator;
  if (need_model) {
    TL_ASSIGN_OR_RETURN(model_calibrator, ImageCalibrator::Create(model_options));
  }
  if (need_lines) {
    TL_ASSIGN_OR_RETURN(lines_calibrator, ImageCalibrator::Create(lines_options));
  }

  ImageCalibrationEvalReport r;
  r.dataset = dataset_dir.string();
  r.split = o.split;
  r.correct_px = o.correct_px;
  const cv::Matx33d to_original(
      static_cast<double>(o.original_size_px.width) / o.working_size_px.width, 0, 0, 0,
      static_cast<double>(o.original_size_px.height) / o.working_size_px.height, 0, 0, 0, 1);
  Progress progress("images", static_cast<long long>(picked.size()));
  long long done = 0;
  for (size_t idx : picked) {
    progress.Update(++done);
    TL_ASSIGN_OR_RETURN(std::string text, ReadFileToString(files[idx]));
    TL_ASSIGN_OR_RETURN(KeypointLabel label,
                        ParseKeypointLabel(text, files[idx].string(), o.original_size_px));
    if (static_cast<int>(label.points.size()) < o.min_points) continue;
    fs::path image_path;
    for (const char* ext : {".jpg", ".jpeg", ".png"}) {
      const fs::path p = images_dir / (files[idx].stem().string() + ext);
      if (fs::exists(p)) {
        image_path = p;
        break;
      }
    }
    if (image_path.empty()) {
      return NotFound(fmt::format("{}: no image beside label {}", images_dir.string(),
                                  files[idx].filename().string()));
    }
    cv::Mat image = cv::imread(image_path.string(), cv::IMREAD_COLOR);
    if (image.empty()) return IoError(fmt::format("{}: cannot decode image", image_path.string()));
    cv::resize(image, image, o.working_size_px, 0, 0, cv::INTER_AREA);
    ImageCalibrationEvalImage ir;
    ir.image = label.image_name;
    ir.points = static_cast<int>(label.points.size());
    if (label.points.size() >= 4) {
      if (auto fit = EstimateHomography(label.points, HomographyOptions{})) {
        double unused = 0;
        KeypointErrors(fit->homography, label.points, &ir.label_fit_px, &unused);
      }
    }
    ImageCalibrationResult model_r, lines_r;
    if (model_calibrator) {
      ImageCalibration attempt;
      const auto t0 = std::chrono::steady_clock::now();
      auto c = model_calibrator->Calibrate(image, DefaultPitchModel(), {}, &attempt);
      model_r.ms = Ms(t0);
      ir.model_tried = true;
      ir.model_attempt = FromCalibration(attempt);
      ir.model_attempt.accepted = c.has_value();
      if (!c) ir.model_attempt.error = c.error().message;
      if (attempt.landmarks >= 4)
        Score(attempt.homography, to_original, label.points, &ir.model_attempt);
      if (c) {
        const double ms = model_r.ms;
        model_r = FromCalibration(*c);
        model_r.ms = ms;
        Score(c->homography, to_original, label.points, &model_r);
      } else {
        model_r.error = c.error().message;
      }
    }
    const bool lines_asked = std::find(o.methods.begin(), o.methods.end(),
                                       ImageCalibrationMethod::kLines) != o.methods.end();
    if (lines_calibrator && (lines_asked || !model_r.accepted)) {
      const auto t0 = std::chrono::steady_clock::now();
      auto c = lines_calibrator->Calibrate(image, DefaultPitchModel(), {});
      const double ms = Ms(t0);
      if (c) {
        lines_r = FromCalibration(*c);
        Score(c->homography, to_original, label.points, &lines_r);
      } else {
        lines_r.error = c.error().message;
      }
      lines_r.ms = ms;
    }
    for (auto m : o.methods) {
      if (m == ImageCalibrationMethod::kModel) {
        ir.results.push_back(model_r);
      } else if (m == ImageCalibrationMethod::kLines) {
        ir.results.push_back(lines_r);
      } else {
        ImageCalibrationResult both = model_r.accepted ? model_r : lines_r;
        both.ms = model_r.ms + (model_r.accepted ? 0.0 : lines_r.ms);
        if (!model_r.accepted && !lines_r.accepted)
          both.error = model_r.error + "; " + lines_r.error;
        ir.results.push_back(both);
      }
    }
    r.per_image.push_back(std::move(ir));
  }
  const auto scorable = [&](const ImageCalibrationEvalImage& img) {
    return img.label_fit_px <= o.correct_px;
  };
  for (const auto& img : r.per_image) {
    if (!scorable(img)) r.unscorable_images.push_back(img.image);
  }
  const auto summarise = [&](size_t k, bool scorable_only) {
    ImageCalibrationMethodReport mr;
    mr.method = o.methods[k];
    std::vector<double> px, m;
    double ms = 0;
    for (const auto& img : r.per_image) {
      if (scorable_only && !scorable(img)) continue;
      const auto& res = img.results[k];
      ++mr.images;
      ms += res.ms;
      if (!res.accepted) continue;
      ++mr.accepted;
      (res.source == ImageCalibrationMethod::kLines ? mr.from_lines : mr.from_model)++;
      if (res.mean_px <= o.correct_px) ++mr.correct;
      px.push_back(res.mean_px);
      m.push_back(res.mean_m);
    }
    mr.reprojection_px = Summarise(px);
    mr.pitch_error_m = Summarise(m);
    mr.ms_per_image = mr.images ? ms / mr.images : 0;
    return mr;
  };
  for (size_t k = 0; k < o.methods.size(); ++k) {
    ImageCalibrationMethodReport mr = summarise(k, false);
    mr.scorable.push_back(summarise(k, true));
    r.methods.push_back(std::move(mr));
  }
  return r;
}

namespace {

OrderedJson Dist(const Distribution& d) {
  OrderedJson j;
  j["count"] = d.count;
  j["median"] = d.count ? OrderedJson(d.median) : OrderedJson();
  j["p90"] = d.count ? OrderedJson(d.p90) : OrderedJson();
  j["mean"] = d.count ? OrderedJson(d.mean) : OrderedJson();
  return j;
}

OrderedJson MethodJson(const ImageCalibrationMethodReport& m) {
  OrderedJson j;
  j["method"] = std::string(ToString(m.method));
  j["images"] = m.images;
  j["accepted"] = m.accepted;
  j["correct"] = m.correct;
  j["accepted_from_model"] = m.from_model;
  j["accepted_from_lines"] = m.from_lines;
  j["reprojection_px"] = Dist(m.reprojection_px);
  j["pitch_error_m"] = Dist(m.pitch_error_m);
  j["ms_per_image"] = m.ms_per_image;
  if (!m.scorable.empty()) j["scorable"] = MethodJson(m.scorable.front());
  return j;
}

OrderedJson ResultJson(const ImageCalibrationResult& r) {
  OrderedJson e;
  e["accepted"] = r.accepted;
  if (r.accepted || r.landmarks >= 4) {
    e["source"] = std::string(ToString(r.source));
    e["mean_px"] = r.mean_px;
    e["mean_m"] = r.mean_m;
  }
  if (!r.error.empty()) e["error"] = r.error;
  e["landmarks"] = r.landmarks;
  e["inliers"] = r.inliers;
  e["precision"] = r.precision;
  e["precision_wide"] = r.precision_wide;
  e["landmark_rms_px"] = r.rms_px;
  e["supported_markings"] = r.supported_markings;
  e["quality"] = r.quality;
  e["ms"] = r.ms;
  return e;
}

}  // namespace

OrderedJson ImageCalibrationEvalReport::ToJson(bool with_images) const {
  OrderedJson j = methods.empty() ? OrderedJson::object() : MethodJson(methods.front());
  j["dataset"] = dataset;
  j["split"] = split;
  j["correct_px"] = correct_px;
  OrderedJson all = OrderedJson::object();
  for (const auto& m : methods) all[std::string(ToString(m.method))] = MethodJson(m);
  j["methods"] = std::move(all);
  OrderedJson audit;
  audit["max_label_fit_px"] = correct_px;
  audit["unscorable_images"] = unscorable_images;
  j["label_audit"] = std::move(audit);
  if (with_images) {
    OrderedJson list = OrderedJson::array();
    for (const auto& img : per_image) {
      OrderedJson e;
      e["image"] = img.image;
      e["points"] = img.points;
      e["label_fit_px"] = img.label_fit_px;
      if (img.model_tried) e["model_attempt"] = ResultJson(img.model_attempt);
      OrderedJson res = OrderedJson::object();
      for (size_t k = 0; k < methods.size() && k < img.results.size(); ++k) {
        res[std::string(ToString(methods[k].method))] = ResultJson(img.results[k]);
      }
      e["results"] = std::move(res);
      list.push_back(std::move(e));
    }
    j["per_image"] = std::move(list);
  }
  return j;
}

}  // namespace touchline
