#include "touchline/metrics/position_eval.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "touchline/calib/pitch_tracker.h"
#include "touchline/math/linear_assignment.h"
#include "touchline/util/file.h"
#include "touchline/util/log.h"
#include "touchline/util/paths.h"

namespace touchline {

namespace fs = std::filesystem;

Status PositionEvalOptions::Validate() const {
  if (!(gate_m > 0)) return InvalidArgument("eval positions: --gate-m must be > 0");
  if (!(wrong_median_m > 0)) return InvalidArgument("eval positions: wrong_median_m must be > 0");
  if (!(label_band_px > 0)) return InvalidArgument("eval positions: label_band_px must be > 0");
  if (!(min_label_line_precision >= 0 && min_label_line_precision <= 1)) {
    return InvalidArgument("eval positions: min_label_line_precision must be in [0, 1]");
  }
  if (max_frames < 0) return InvalidArgument("eval positions: --max-frames must be >= 0");
  return calibration.Validate();
}

namespace {

double Ms(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

struct LabelledPerson {
  cv::Point2d foot_px;
  cv::Point2d pitch_m;
};

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Accumulator {
  PositionEvalSummary s;
  std::vector<double> err, calib_err;
  void Finish() {
    s.error_m = Summarise(err);
    s.calibration_error_m = Summarise(calib_err);
  }
};

// The labels' own homography (image_from_pitch, 3x3 rows) of a frame.
Result<Homography> LabelHomography(const Json& f, const std::string& where) {
  if (!f.contains("image_from_pitch") || !f["image_from_pitch"].is_array() ||
      f["image_from_pitch"].size() != 3) {
    return ParseError(fmt::format("{}: needs 'image_from_pitch' (3 rows of 3 numbers)", where));
  }
  cv::Matx33d h;
  for (int r = 0; r < 3; ++r) {
    const Json& row = f["image_from_pitch"][r];
    if (!row.is_array() || row.size() != 3) {
      return ParseError(fmt::format("{}: 'image_from_pitch' row {} is not 3 numbers", where, r));
    }
    for (int c = 0; c < 3; ++c) {
      if (!row[c].is_number()) {
        return ParseError(fmt::format("{}: 'image_from_pitch' row {} is not 3 numbers", where, r));
      }
      h(r, c) = row[c].get<double>();
    }
  }
  auto hom = Homography::FromImageFromPitch(h);
  if (!hom) return ParseError(fmt::format("{}: 'image_from_pitch' is singular", where));
  return *hom;
}

Result<double> NumberField(const Json& j, const char* key, const std::string& where) {
  if (!j.contains(key) || !j[key].is_number()) {
    return ParseError(fmt::format("{}: missing or non-numeric '{}'", where, key));
  }
  return j[key].get<double>();
}

}  // namespace

Result<PositionEvalReport> EvaluatePositions(const fs::path& dataset_dir,
                                             const PositionEvalOptions& o) {
  TL_RETURN_IF_ERROR(o.Validate());
  const fs::path json_path = dataset_dir / "players_on_pitch.json";
  if (!fs::is_regular_file(json_path)) {
    return NotFound(
        fmt::format("{}: no players_on_pitch.json (expected the players-on-pitch folder)",
                    dataset_dir.string()));
  }
  TL_ASSIGN_OR_RETURN(std::string text, ReadFileToString(json_path));
  Json doc;
  try {
    doc = Json::parse(text);
  } catch (const std::exception& e) {
    return ParseError(fmt::format("{}: not JSON: {}", json_path.string(), e.what()));
  }
  if (!doc.contains("frames") || !doc["frames"].is_array()) {
    return ParseError(fmt::format("{}: no 'frames' array", json_path.string()));
  }
  cv::Size image_size(1920, 1080);
  if (doc.contains("image_size") && doc["image_size"].is_array() && doc["image_size"].size() == 2) {
    image_size = cv::Size(doc["image_size"][0].get<int>(), doc["image_size"][1].get<int>());
  }

  DetectorOptions det = o.detector;
  if (det.model_path.empty()) det.model_path = DefaultDetectorModel();
  if (det.card_path.empty()) det.card_path = CardBesideModel(det.model_path);
  if (det.input_width_px == 0) {
    det.input_width_px = 960;
    det.input_height_px = 544;
  }
  TL_ASSIGN_OR_RETURN(auto detector, Detector::Create(det));
  TL_ASSIGN_OR_RETURN(auto calibrator, ImageCalibrator::Create(o.calibration));
  const PitchModel& pitch = DefaultPitchModel();

  PositionEvalReport r;
  r.dataset = dataset_dir.string();
  r.gate_m = o.gate_m;
  r.method = o.calibration.method;
  r.label_band_px = o.label_band_px;
  r.min_label_line_precision = o.min_label_line_precision;
  Accumulator all, held, audited, audited_held;
  const auto& frames = doc["frames"];
  const int n = o.max_frames ? std::min<int>(o.max_frames, static_cast<int>(frames.size()))
                             : static_cast<int>(frames.size());
  Progress progress("frames", n);
  double ms_cal = 0, ms_det = 0;
  for (int fi = 0; fi < n; ++fi) {
    progress.Update(fi + 1);
    const Json& f = frames[fi];
    const std::string where = fmt::format("{} frame {}", json_path.string(), fi);
    if (!f.contains("image") || !f["image"].is_string() || !f.contains("boxes") ||
        !f["boxes"].is_array()) {
      return ParseError(fmt::format("{}: needs 'image' and 'boxes'", where));
    }
    PositionEvalFrame fr;
    fr.frame = f.value("frame", std::string());
    const std::string from =
        f.value("boxes_from", std::string()) + " " + f.value("keypoints_from", std::string());
    fr.held_out = from.find("/train") == std::string::npos;
    std::vector<LabelledPerson> people;
    for (const auto& b : f["boxes"]) {
      const std::string cls = b.value("class", std::string());
      if (cls == "ball") continue;
      TL_ASSIGN_OR_RETURN(double x, NumberField(b, "x", where));
      TL_ASSIGN_OR_RETURN(double y, NumberField(b, "y", where));
      TL_ASSIGN_OR_RETURN(double w, NumberField(b, "w", where));
      TL_ASSIGN_OR_RETURN(double h, NumberField(b, "h", where));
      TL_ASSIGN_OR_RETURN(double mx, NumberField(b, "foot_x_m", where));
      TL_ASSIGN_OR_RETURN(double my, NumberField(b, "foot_y_m", where));
      // Boxes are top-left x, y and size in image_size px; the foot point is
      // the bottom centre (as the labels' foot_x_m/foot_y_m were made).
      people.push_back({cv::Point2d(x + w / 2, y + h), cv::Point2d(mx, my)});
    }
    fr.gt_players = static_cast<int>(people.size());
    const fs::path image_path = dataset_dir / f["image"].get<std::string>();
    cv::Mat image = cv::imread(image_path.string(), cv::IMREAD_COLOR);
    if (image.empty())
      return IoError(fmt::format("{}: cannot read image {}", where, image_path.string()));
    cv::resize(image, image, image_size, 0, 0, cv::INTER_AREA);

    auto t0 = std::chrono::steady_clock::now();
    TL_ASSIGN_OR_RETURN(auto detections, detector->Detect(image));
    fr.ms_detect = Ms(t0);
    std::vector<Box> boxes;
    for (const auto& d : detections) {
      if (d.role == Role::kBall || d.role == Role::kUnknown) continue;
      boxes.push_back(d.box);
    }
    fr.detections = static_cast<int>(boxes.size());
    t0 = std::chrono::steady_clock::now();
    auto calib = calibrator->Calibrate(image, pitch, boxes);
    fr.ms_calibrate = Ms(t0);
    ms_cal += fr.ms_calibrate;
    ms_det += fr.ms_detect;
    // The label audit: the labels' homography against the image's lines.
    {
      TL_ASSIGN_OR_RETURN(Homography label_h, LabelHomography(f, where));
      fr.label_fit_px = f.value("homography_rms_px", 0.0);
      const cv::Mat line_mask = DetectPitchLinePixels(image, boxes);
      fr.line_pixels = cv::countNonZero(line_mask);
      const cv::Mat dist = LineDistanceMap(line_mask);
      fr.label_line_precision =
          AlignmentScore(dist, pitch, label_h, boxes, o.label_band_px).value_or(0.0);
      fr.label_audit_failed = fr.label_line_precision < o.min_label_line_precision;
      if (fr.label_audit_failed) r.label_audit_failed.push_back(fr.frame);
    }
    const auto accumulators = [&] {
      std::vector<Accumulator*> out = {&all};
      if (fr.held_out) out.push_back(&held);
      if (!fr.label_audit_failed) out.push_back(&audited);
      if (!fr.label_audit_failed && fr.held_out) out.push_back(&audited_held);
      return out;
    }();
    for (Accumulator* acc : accumulators) {
      ++acc->s.frames;
      acc->s.gt_players += fr.gt_players;
    }
    if (!calib) {
      fr.error = calib.error().message;
      r.per_frame.push_back(std::move(fr));
      continue;
    }
    fr.calibrated = true;
    std::vector<double> cal_err;
    for (const auto& p : people) {
      const auto q = ProjectToPitch(calib->homography, p.foot_px);
      cal_err.push_back(q ? cv::norm(*q - p.pitch_m) : 1e4);
    }
    fr.calibration_median_m = Median(cal_err);
    fr.wrong = fr.calibration_median_m > o.wrong_median_m;
    // Detected foot points on the pitch, matched to the labelled people.
    std::vector<cv::Point2d> det_m;
    for (const auto& b : boxes) {
      const auto q =
          ProjectToPitch(calib->homography, cv::Point2d(b.x_px + b.w_px / 2, b.y_px + b.h_px));
      det_m.push_back(q ? *q : cv::Point2d(1e6, 1e6));
    }
    CostMatrix cost(static_cast<int>(people.size()), static_cast<int>(det_m.size()),
                    std::numeric_limits<double>::infinity());
    for (size_t i = 0; i < people.size(); ++i) {
      for (size_t j = 0; j < det_m.size(); ++j) {
        const double d = cv::norm(det_m[j] - people[i].pitch_m);
        if (d <= o.gate_m) cost.at(static_cast<int>(i), static_cast<int>(j)) = d;
      }
    }
    std::vector<double> matched;
    if (!cost.empty()) {
      for (const auto& [i, j] : SolveLinearAssignment(cost).Pairs())
        matched.push_back(cost.at(i, j));
    }
    fr.positioned = static_cast<int>(matched.size());
    for (Accumulator* acc : accumulators) {
      ++acc->s.calibrated;
      acc->s.wrong_calibrations += fr.wrong;
      acc->s.positioned += fr.positioned;
      acc->err.insert(acc->err.end(), matched.begin(), matched.end());
      acc->calib_err.insert(acc->calib_err.end(), cal_err.begin(), cal_err.end());
    }
    r.per_frame.push_back(std::move(fr));
  }
  for (Accumulator* acc : {&all, &held, &audited, &audited_held}) acc->Finish();
  r.all = all.s;
  r.held_out = held.s;
  r.audited = audited.s;
  r.audited_held_out = audited_held.s;
  r.ms_calibrate = n ? ms_cal / n : 0;
  r.ms_detect = n ? ms_det / n : 0;
  return r;
}

OrderedJson PositionEvalSummary::ToJson() const {
  auto dist = [](const Distribution& d) {
    OrderedJson j;
    j["count"] = d.count;
    j["median"] = d.count ? OrderedJson(d.median) : OrderedJson();
    j["p90"] = d.count ? OrderedJson(d.p90) : OrderedJson();
    return j;
  };
  OrderedJson j;
  j["frames"] = frames;
  j["calibrated"] = calibrated;
  j["wrong_calibrations"] = wrong_calibrations;
  j["gt_players"] = gt_players;
  j["positioned"] = positioned;
  j["recall"] =
      gt_players ? OrderedJson(static_cast<double>(positioned) / gt_players) : OrderedJson();
  j["error_m"] = dist(error_m);
  j["calibration_error_m"] = dist(calibration_error_m);
  return j;
}

OrderedJson PositionEvalReport::ToJson(bool with_frames) const {
  OrderedJson j = all.ToJson();
  j["dataset"] = dataset;
  j["gate_m"] = gate_m;
  j["method"] = std::string(ToString(method));
  j["ms_calibrate_per_frame"] = ms_calibrate;
  j["ms_detect_per_frame"] = ms_detect;
  j["held_out"] = held_out.ToJson();
  OrderedJson audit;
  audit["band_px"] = label_band_px;
  audit["min_line_precision"] = min_label_line_precision;
  audit["failed_frames"] = label_audit_failed;
  j["label_audit"] = std::move(audit);
  j["audited"] = audited.ToJson();
  j["audited"]["held_out"] = audited_held_out.ToJson();
  if (with_frames) {
    OrderedJson list = OrderedJson::array();
    for (const auto& f : per_frame) {
      OrderedJson e;
      e["frame"] = f.frame;
      e["held_out"] = f.held_out;
      e["calibrated"] = f.calibrated;
      if (f.calibrated) {
        e["wrong"] = f.wrong;
        e["calibration_median_m"] = f.calibration_median_m;
      } else {
        e["error"] = f.error;
      }
      e["label_fit_px"] = f.label_fit_px;
      e["label_line_precision"] = f.label_line_precision;
      e["label_audit_failed"] = f.label_audit_failed;
      e["line_pixels"] = f.line_pixels;
      e["gt_players"] = f.gt_players;
      e["detections"] = f.detections;
      e["positioned"] = f.positioned;
      list.push_back(std::move(e));
    }
    j["per_frame"] = std::move(list);
  }
  return j;
}

}  // namespace touchline
