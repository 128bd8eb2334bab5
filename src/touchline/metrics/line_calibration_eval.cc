#include "touchline/metrics/line_calibration_eval.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "touchline/calib/homography_estimation.h"
#include "touchline/io/calibration_labels.h"
#include "touchline/util/file.h"
#include "touchline/util/log.h"

namespace touchline {

namespace fs = std::filesystem;

Status LineCalibrationEvalOptions::Validate() const {
  if (split.empty()) return InvalidArgument("eval option 'split' must not be empty");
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

void KeypointErrors(const Homography& h, const std::vector<Correspondence>& points, double* mean_px,
                    double* mean_m) {
  double px = 0, m = 0;
  for (const auto& c : points) {
    const auto img = ProjectToImage(h, c.pitch_m);
    const auto pitch = ProjectToPitch(h, c.image_px);
    px += img ? cv::norm(*img - c.image_px) : 1e4;
    m += pitch ? cv::norm(*pitch - c.pitch_m) : 1e4;
  }
  const double n = points.empty() ? 1.0 : static_cast<double>(points.size());
  *mean_px = px / n;
  *mean_m = m / n;
}

Result<LineCalibrationEvalReport> EvaluateLineCalibration(const fs::path& dataset_dir,
                                                          const LineCalibrationEvalOptions& o) {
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

  LineCalibrationEvalReport r;
  r.dataset = dataset_dir.string();
  r.split = o.split;
  r.correct_px = o.correct_px;
  const double sx = static_cast<double>(o.original_size_px.width) / o.working_size_px.width;
  const double sy = static_cast<double>(o.original_size_px.height) / o.working_size_px.height;
  // working px -> original px.
  const cv::Matx33d to_original(sx, 0, 0, 0, sy, 0, 0, 0, 1);
  std::vector<double> mean_px, mean_m;
  double ms_total = 0;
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
    LineCalibrationImage ir;
    ir.image = label.image_name;
    ir.points = static_cast<int>(label.points.size());
    if (label.points.size() >= 4) {
      if (auto fit = EstimateHomography(label.points, HomographyOptions{})) {
        double m_unused = 0;
        KeypointErrors(fit->homography, label.points, &ir.label_fit_px, &m_unused);
      }
    }
    const auto t0 = std::chrono::steady_clock::now();
    auto calib = CalibrateFromLines(image, DefaultPitchModel(), {}, o.calibration);
    ir.ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ms_total += ir.ms;
    ++r.images;
    if (!calib) {
      ir.error = calib.error().message;
    } else {
      auto h = Homography::FromImageFromPitch(to_original * calib->homography.image_from_pitch);
      if (!h) {
        ir.error = h.error().message;
      } else {
        ir.calibrated = true;
        ir.precision = calib->precision;
        ir.recall = calib->recall;
        KeypointErrors(*h, label.points, &ir.mean_px, &ir.mean_m);
        ++r.calibrated;
        if (ir.mean_px <= o.correct_px) ++r.correct;
        mean_px.push_back(ir.mean_px);
        mean_m.push_back(ir.mean_m);
      }
    }
    r.per_image.push_back(std::move(ir));
  }
  r.image_mean_px = Summarise(mean_px);
  r.image_mean_m = Summarise(mean_m);
  r.ms_mean = r.images ? ms_total / r.images : 0;
  return r;
}

OrderedJson LineCalibrationEvalReport::ToJson(bool with_images) const {
  auto dist = [](const Distribution& d) {
    OrderedJson j;
    j["count"] = d.count;
    j["median"] = d.count ? OrderedJson(d.median) : OrderedJson();
    j["p90"] = d.count ? OrderedJson(d.p90) : OrderedJson();
    j["mean"] = d.count ? OrderedJson(d.mean) : OrderedJson();
    return j;
  };
  OrderedJson j;
  j["dataset"] = dataset;
  j["split"] = split;
  j["images"] = images;
  j["calibrated"] = calibrated;
  j["correct"] = correct;
  j["correct_px"] = correct_px;
  j["image_mean_px"] = dist(image_mean_px);
  j["image_mean_m"] = dist(image_mean_m);
  j["ms_per_image"] = ms_mean;
  if (with_images) {
    OrderedJson list = OrderedJson::array();
    for (const auto& i : per_image) {
      OrderedJson e;
      e["image"] = i.image;
      e["points"] = i.points;
      e["calibrated"] = i.calibrated;
      if (i.calibrated) {
        e["mean_px"] = i.mean_px;
        e["mean_m"] = i.mean_m;
        e["precision"] = i.precision;
        e["recall"] = i.recall;
      } else {
        e["error"] = i.error;
      }
      e["label_fit_px"] = i.label_fit_px;
      e["ms"] = i.ms;
      list.push_back(std::move(e));
    }
    j["per_image"] = std::move(list);
  }
  return j;
}

}  // namespace touchline
