#include "touchline/metrics/calibration_eval.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <opencv2/imgproc.hpp>
#include <pugixml.hpp>
#include <random>

#include "touchline/geometry/pitch_model.h"
#include "touchline/util/csv.h"
#include "touchline/util/file.h"
#include "touchline/util/log.h"
#include "touchline/util/random.h"
#include "touchline/util/strings.h"

namespace touchline {
namespace fs = std::filesystem;
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kYardM = 0.9144;

OrderedJson DistJson(const Distribution& d) {
  OrderedJson j;
  j["median"] = JsonOrNull(d.median);
  j["p90"] = JsonOrNull(d.p90);
  j["mean"] = JsonOrNull(d.mean);
  j["count"] = d.count;
  return j;
}

// Indices of at most `max` items spread evenly over n (all when max <= 0).
std::vector<size_t> Subsample(size_t n, int max) {
  std::vector<size_t> out;
  if (max <= 0 || static_cast<size_t>(max) >= n) {
    for (size_t i = 0; i < n; ++i) out.push_back(i);
    return out;
  }
  for (int i = 0; i < max; ++i)
    out.push_back(static_cast<size_t>(i) * n / static_cast<size_t>(max));
  return out;
}

bool InImage(const cv::Point2d& p, cv::Size size) {
  return p.x >= 0 && p.y >= 0 && p.x < size.width && p.y < size.height;
}

double PolygonArea(const std::vector<cv::Point2f>& p) { return std::abs(cv::contourArea(p)); }

std::optional<double> ConvexIou(const std::vector<cv::Point2f>& a,
                                const std::vector<cv::Point2f>& b) {
  const double area_a = PolygonArea(a);
  const double area_b = PolygonArea(b);
  if (!(area_a > 0) && !(area_b > 0)) return std::nullopt;
  double inter = 0;
  if (a.size() >= 3 && b.size() >= 3) {
    std::vector<cv::Point2f> out;
    inter = std::max(0.0f, cv::intersectConvexConvex(a, b, out, true));
  }
  const double uni = area_a + area_b - inter;
  return uni > 0 ? inter / uni : 0.0;
}

std::vector<cv::Point2f> ToFloat(const std::vector<cv::Point2d>& p) {
  std::vector<cv::Point2f> out;
  for (const auto& q : p) out.emplace_back(static_cast<float>(q.x), static_cast<float>(q.y));
  return out;
}

// ----- pitch-keypoints -------------------------------------------------------

Result<CalibrationEvalReport> EvaluatePitchKeypoints(const fs::path& dir,
                                                     const CalibrationEvalOptions& o) {
  const fs::path labels_dir = dir / o.split / "labels";
  if (!fs::is_directory(labels_dir)) {
    return NotFound(fmt::format("pitch-keypoints dataset: no folder {} (split '{}')",
                                labels_dir.string(), o.split));
  }
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(labels_dir)) {
    if (e.is_regular_file() && e.path().extension() == ".txt") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty())
    return NotFound(fmt::format("{}: no label files (*.txt)", labels_dir.string()));

  CalibrationEvalReport r;
  r.layout = CalibrationDatasetLayout::kPitchKeypoints;
  r.images_total = static_cast<int>(files.size());
  struct ImageResult {
    std::string name;
    double in_sample_px = 0;
    std::vector<double> loo_px;
    std::vector<double> loo_m;
  };
  std::vector<ImageResult> results;
  int loo_failed = 0;
  Progress progress("images", static_cast<long long>(files.size()));
  const auto picked = Subsample(files.size(), o.max_images);
  long long done = 0;
  for (size_t idx : picked) {
    progress.Update(++done);
    TL_ASSIGN_OR_RETURN(std::string text, ReadFileToString(files[idx]));
    TL_ASSIGN_OR_RETURN(KeypointLabel label,
                        ParseKeypointLabel(text, files[idx].string(), o.original_size_px));
    if (static_cast<int>(label.points.size()) < o.min_points) {
      ++r.images_skipped;
      continue;
    }
    auto full = EstimateHomography(label.points, o.homography);
    if (!full) {
      LogDebug("{}: in-sample fit failed: {}", label.image_name, full.error().message);
      ++r.fits_failed;
      continue;
    }
    ImageResult ir;
    ir.name = label.image_name;
    double sum = 0;
    for (double v : full->summary.residuals_px) sum += v;
    ir.in_sample_px = sum / static_cast<double>(full->summary.residuals_px.size());
    for (size_t i = 0; i < label.points.size(); ++i) {
      std::vector<Correspondence> rest;
      for (size_t j = 0; j < label.points.size(); ++j) {
        if (j != i) rest.push_back(label.points[j]);
      }
      auto est = EstimateHomography(rest, o.homography);
      if (!est) {
        ++loo_failed;
        continue;
      }
      auto img = ProjectToImage(est->homography, label.points[i].pitch_m);
      auto pitch = ProjectToPitch(est->homography, label.points[i].image_px);
      if (!img || !pitch) {
        ++loo_failed;
        continue;
      }
      ir.loo_px.push_back(cv::norm(*img - label.points[i].image_px));
      ir.loo_m.push_back(cv::norm(*pitch - label.points[i].pitch_m));
    }
    results.push_back(std::move(ir));
  }
  progress.Finish();

  std::vector<double> in_sample;
  for (const auto& ir : results) in_sample.push_back(ir.in_sample_px);
  const Distribution in_dist = Summarise(in_sample);
  std::vector<double> abs_dev;
  for (double v : in_sample) abs_dev.push_back(std::abs(v - in_dist.median));
  const double mad = abs_dev.empty() ? 0 : Percentile(abs_dev, 50);
  const double threshold =
      std::max(o.flag_min_px, in_dist.median + o.flag_mad_factor * 1.4826 * mad);

  std::vector<double> px_all, m_all, px_clean, m_clean;
  int clean_images = 0;
  for (const auto& ir : results) {
    const bool flagged = ir.in_sample_px > threshold;
    if (flagged) r.flagged.push_back(ir.name);
    px_all.insert(px_all.end(), ir.loo_px.begin(), ir.loo_px.end());
    m_all.insert(m_all.end(), ir.loo_m.begin(), ir.loo_m.end());
    if (!flagged) {
      ++clean_images;
      px_clean.insert(px_clean.end(), ir.loo_px.begin(), ir.loo_px.end());
      m_clean.insert(m_clean.end(), ir.loo_m.begin(), ir.loo_m.end());
    }
  }
  r.images = static_cast<int>(results.size());
  r.points = static_cast<int>(px_all.size());
  r.reprojection_px = Summarise(px_all);
  r.pitch_error_m = Summarise(m_all);
  r.extra["original_size"] = {{"width", o.original_size_px.width},
                              {"height", o.original_size_px.height}};
  r.extra["min_points"] = o.min_points;
  r.extra["loo_failed"] = loo_failed;
  r.extra["in_sample_px"] = DistJson(in_dist);
  r.extra["flag_threshold_px"] = threshold;
  OrderedJson clean;
  clean["images"] = clean_images;
  clean["points"] = static_cast<int>(px_clean.size());
  clean["reprojection_px"] = DistJson(Summarise(px_clean));
  clean["pitch_error_m"] = DistJson(Summarise(m_clean));
  r.extra["without_flagged"] = clean;
  return r;
}

// ----- worldcup2014 ----------------------------------------------------------

Result<fs::path> WorldCupCsv(const fs::path& dir, const std::string& split) {
  const fs::path base = dir / "UoT_soccer";
  fs::path p = base / (split + "_homographies.csv");
  if (fs::exists(p)) return p;
  if (split == "train" || split == "valid") {
    p = base / "train_val_homographies.csv";
    if (fs::exists(p)) return p;
  }
  return NotFound(fmt::format("worldcup2014 dataset: no {} (splits: test, train_val)",
                              (base / (split + "_homographies.csv")).string()));
}

Result<CalibrationEvalReport> EvaluateWorldCup(const fs::path& dir,
                                               const CalibrationEvalOptions& o) {
  TL_ASSIGN_OR_RETURN(fs::path csv, WorldCupCsv(dir, o.split));
  TL_ASSIGN_OR_RETURN(auto gts, ReadWorldCupHomographies(csv));
  const PitchModel& model = DefaultPitchModel();
  const double L = model.length_m();
  const double W = model.width_m();
  const cv::Matx33d template_from_pitch = PitchFromWorldCupTemplate().inv();
  const cv::Size size = o.wc14_image_size_px;

  CalibrationEvalReport r;
  r.layout = CalibrationDatasetLayout::kWorldCup2014;
  r.images_total = static_cast<int>(gts.size());
  std::vector<double> px_img, m_img, px_pool, m_pool, iou_w, iou_w_clipped, iou_p, keypoints_used;
  int gt_invalid = 0;
  for (size_t idx : Subsample(gts.size(), o.max_images)) {
    const auto& g = gts[idx];
    auto gt = Homography::FromImageFromPitch(g.image_from_template * template_from_pitch);
    if (!gt) {
      ++gt_invalid;
      continue;
    }
    Rng rng(static_cast<std::uint64_t>(o.seed) * 1000003ULL + idx);
    std::normal_distribution<double> noise(0.0, 1.0);
    std::vector<Correspondence> points;
    for (const auto& k : model.keypoints) {
      auto p = ProjectToImage(*gt, k.position_m);
      if (!p || !InImage(*p, size)) continue;
      cv::Point2d px = *p;
      if (o.noise_px > 0) px += o.noise_px * cv::Point2d(noise(rng), noise(rng));
      points.push_back({px, k.position_m, k.name});
    }
    if (points.size() < 4) {
      ++r.images_skipped;
      continue;
    }
    auto est = EstimateHomography(points, o.homography);
    if (!est) {
      LogDebug("{}: fit failed: {}", g.image_name, est.error().message);
      ++r.fits_failed;
      continue;
    }
    r.points += static_cast<int>(points.size());
    keypoints_used.push_back(static_cast<double>(points.size()));
    double sum_px = 0, sum_m = 0;
    int n = 0;
    for (double x = 0; x <= L + 1e-9; x += o.grid_spacing_m) {
      for (double y = 0; y <= W + 1e-9; y += o.grid_spacing_m) {
        auto img = ProjectToImage(*gt, {x, y});
        if (!img || !InImage(*img, size)) continue;
        auto img_est = ProjectToImage(est->homography, {x, y});
        auto pitch_est = ProjectToPitch(est->homography, *img);
        const double e_px =
            img_est ? cv::norm(*img_est - *img) : std::numeric_limits<double>::infinity();
        const double e_m = pitch_est ? cv::norm(*pitch_est - cv::Point2d(x, y))
                                     : std::numeric_limits<double>::infinity();
        sum_px += e_px;
        sum_m += e_m;
        px_pool.push_back(e_px);
        m_pool.push_back(e_m);
        ++n;
      }
    }
    ++r.images;
    if (n > 0) {
      px_img.push_back(sum_px / n);
      m_img.push_back(sum_m / n);
    }
    iou_w.push_back(IouWhole(*gt, est->homography, L, W));
    iou_w_clipped.push_back(IouWhole(*gt, est->homography, L, W, {.clip_to_pitch = true}));
    if (auto ip = IouPart(*gt, est->homography, size, L, W)) iou_p.push_back(*ip);
  }
  r.reprojection_px = Summarise(px_img);
  r.pitch_error_m = Summarise(m_img);
  r.iou_whole = Summarise(iou_w);
  r.iou_part = Summarise(iou_p);
  r.extra["noise_px"] = o.noise_px;
  r.extra["seed"] = o.seed;
  r.extra["homographies_file"] = csv.filename().string();
  r.extra["image_size"] = {{"width", size.width}, {"height", size.height}};
  r.extra["grid_spacing_m"] = o.grid_spacing_m;
  r.extra["keypoints_per_image"] = DistJson(Summarise(keypoints_used));
  r.extra["pooled_reprojection_px"] = DistJson(Summarise(px_pool));
  r.extra["pooled_pitch_error_m"] = DistJson(Summarise(m_pool));
  r.extra["gt_invalid"] = gt_invalid;
  r.extra["iou_whole_clipped"] = DistJson(Summarise(iou_w_clipped));
  return r;
}

// ----- cvat-points -----------------------------------------------------------

struct LooResult {
  std::vector<double> px, m;
  int failed = 0;
};

Result<CalibrationEvalReport> EvaluateCvat(const fs::path& dir, const CalibrationEvalOptions& o) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && EndsWith(e.path().filename().string(), "_keypoints.xml"))
      files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) return NotFound(fmt::format("{}: no *_keypoints.xml files", dir.string()));
  CalibrationEvalReport r;
  r.layout = CalibrationDatasetLayout::kCvatPoints;
  r.images_total = static_cast<int>(files.size());
  std::vector<double> px_h, m_h, px_d, m_d;
  OrderedJson cameras = OrderedJson::array();
  for (const auto& f : files) {
    TL_ASSIGN_OR_RETURN(CvatPoints cam, ReadCvatPoints(f));
    CalibrateOptions plain;
    plain.homography = o.homography;
    CalibrateOptions dist = plain;
    dist.estimate_distortion = true;
    auto fit_h = Calibrate(cam.points, cam.image_size_px, {}, plain);
    auto fit_d = Calibrate(cam.points, cam.image_size_px, {}, dist);
    if (!fit_h || !fit_d) {
      ++r.fits_failed;
      LogWarning("{}: calibration failed: {}", f.string(),
                 (!fit_h ? fit_h.error() : fit_d.error()).message);
      continue;
    }
    auto loo = [&](const CalibrateOptions& co) {
      LooResult out;
      for (size_t i = 0; i < cam.points.size(); ++i) {
        std::vector<Correspondence> rest = cam.points;
        rest.erase(rest.begin() + static_cast<long>(i));
        auto c = Calibrate(rest, cam.image_size_px, {}, co);
        if (!c) {
          ++out.failed;
          continue;
        }
        auto img = ImageFromPitch(*c, cam.points[i].pitch_m);
        auto pitch = PitchFromImage(*c, cam.points[i].image_px);
        if (!img || !pitch) {
          ++out.failed;
          continue;
        }
        out.px.push_back(cv::norm(*img - cam.points[i].image_px));
        out.m.push_back(cv::norm(*pitch - cam.points[i].pitch_m));
      }
      return out;
    };
    const LooResult lh = loo(plain);
    const LooResult ld = loo(dist);
    px_h.insert(px_h.end(), lh.px.begin(), lh.px.end());
    m_h.insert(m_h.end(), lh.m.begin(), lh.m.end());
    px_d.insert(px_d.end(), ld.px.begin(), ld.px.end());
    m_d.insert(m_d.end(), ld.m.begin(), ld.m.end());
    ++r.images;
    r.points += static_cast<int>(cam.points.size());
    OrderedJson cj;
    cj["camera"] = cam.name;
    cj["points"] = static_cast<int>(cam.points.size());
    cj["duplicate_labels_dropped"] = cam.duplicates;
    auto block = [](const Calibration& c, const LooResult& l) {
      OrderedJson b;
      b["in_sample_rms_px"] = c.rms_px;
      b["in_sample_max_px"] = c.max_px;
      b["loo_reprojection_px"] = DistJson(Summarise(l.px));
      b["loo_pitch_error_m"] = DistJson(Summarise(l.m));
      b["loo_failed"] = l.failed;
      if (c.camera) {
        b["focal_length_px"] = c.camera->focal_length_px;
        b["k1"] = c.camera->k1;
        b["k2"] = c.camera->k2;
        b["camera_height_m"] = -c.camera->Position()[2];
      }
      return b;
    };
    cj["homography"] = block(*fit_h, lh);
    cj["distortion"] = block(*fit_d, ld);
    // The worst in-sample residuals under the distortion model, to spot bad labels.
    std::vector<std::pair<double, std::string>> worst;
    for (const auto& res : fit_d->residuals) worst.push_back({res.residual_px, res.name});
    std::sort(worst.rbegin(), worst.rend());
    OrderedJson wj = OrderedJson::array();
    for (size_t i = 0; i < std::min<size_t>(5, worst.size()); ++i) {
      wj.push_back({{"label", worst[i].second}, {"residual_px", worst[i].first}});
    }
    cj["distortion_worst_points"] = wj;
    cameras.push_back(cj);
  }
  r.reprojection_px = Summarise(px_h);
  r.pitch_error_m = Summarise(m_h);
  OrderedJson wd;
  wd["reprojection_px"] = DistJson(Summarise(px_d));
  wd["pitch_error_m"] = DistJson(Summarise(m_d));
  r.extra["with_distortion"] = wd;
  r.extra["cameras"] = cameras;
  return r;
}

}  // namespace

std::string_view ToString(CalibrationDatasetLayout layout) {
  switch (layout) {
    case CalibrationDatasetLayout::kPitchKeypoints:
      return "pitch-keypoints";
    case CalibrationDatasetLayout::kWorldCup2014:
      return "worldcup2014";
    case CalibrationDatasetLayout::kCvatPoints:
      return "cvat-points";
  }
  return "unknown";
}

Result<CalibrationDatasetLayout> CalibrationDatasetLayoutFromString(std::string_view text) {
  for (auto l : {CalibrationDatasetLayout::kPitchKeypoints, CalibrationDatasetLayout::kWorldCup2014,
                 CalibrationDatasetLayout::kCvatPoints}) {
    if (text == ToString(l)) return l;
  }
  return InvalidArgument(
      fmt::format("unknown calibration dataset layout '{}' (expected pitch-keypoints, worldcup2014 "
                  "or cvat-points)",
                  text));
}

Status CalibrationEvalOptions::Validate() const {
  TL_RETURN_IF_ERROR(homography.Validate());
  if (split.empty()) return InvalidArgument("eval option 'split' must not be empty");
  if (original_size_px.width <= 0 || original_size_px.height <= 0) {
    return InvalidArgument("eval option 'original_size_px' must be positive");
  }
  if (min_points < 5)
    return InvalidArgument("eval option 'min_points' must be >= 5 (4 to fit + 1 held out)");
  if (!(flag_mad_factor > 0)) return InvalidArgument("eval option 'flag_mad_factor' must be > 0");
  if (!(flag_min_px >= 0)) return InvalidArgument("eval option 'flag_min_px' must be >= 0");
  if (!(noise_px >= 0) || !std::isfinite(noise_px))
    return InvalidArgument("eval option 'noise_px' must be >= 0");
  if (!(grid_spacing_m > 0)) return InvalidArgument("eval option 'grid_spacing_m' must be > 0");
  if (max_images < 0) return InvalidArgument("eval option 'max_images' must be >= 0");
  return OkStatus();
}

double Percentile(std::vector<double> values, double q) {
  if (values.empty()) return kNan;
  std::sort(values.begin(), values.end());
  const double pos = q / 100.0 * static_cast<double>(values.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(values.size() - 1, lo + 1);
  const double frac = pos - static_cast<double>(lo);
  if (frac == 0 || !std::isfinite(values[hi])) return values[lo];
  return values[lo] + frac * (values[hi] - values[lo]);
}

Distribution Summarise(std::vector<double> values) {
  Distribution d;
  d.count = static_cast<int>(values.size());
  if (values.empty()) {
    d.median = d.p90 = d.mean = kNan;
    return d;
  }
  double sum = 0;
  for (double v : values) sum += v;
  d.mean = sum / static_cast<double>(values.size());
  d.median = Percentile(values, 50);
  d.p90 = Percentile(std::move(values), 90);
  return d;
}

Result<CalibrationDatasetLayout> DetectCalibrationLayout(const fs::path& dir) {
  if (!fs::is_directory(dir))
    return NotFound(fmt::format("calibration dataset folder {} does not exist", dir.string()));
  if (fs::is_directory(dir / "UoT_soccer")) return CalibrationDatasetLayout::kWorldCup2014;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_directory() && fs::is_directory(e.path() / "labels"))
      return CalibrationDatasetLayout::kPitchKeypoints;
    if (e.is_regular_file() && EndsWith(e.path().filename().string(), "_keypoints.xml")) {
      return CalibrationDatasetLayout::kCvatPoints;
    }
  }
  return NotFound(
      fmt::format("{}: not a calibration dataset (expected <split>/labels/*.txt, "
                  "UoT_soccer/<split>_homographies.csv or "
                  "*_keypoints.xml)",
                  dir.string()));
}

Result<CalibrationEvalReport> EvaluateCalibration(const fs::path& dataset_dir,
                                                  const CalibrationEvalOptions& options) {
  TL_RETURN_IF_ERROR(options.Validate());
  TL_ASSIGN_OR_RETURN(CalibrationDatasetLayout layout, DetectCalibrationLayout(dataset_dir));
  Result<CalibrationEvalReport> r = NotFound("unreachable");
  switch (layout) {
    case CalibrationDatasetLayout::kPitchKeypoints:
      r = EvaluatePitchKeypoints(dataset_dir, options);
      break;
    case CalibrationDatasetLayout::kWorldCup2014:
      r = EvaluateWorldCup(dataset_dir, options);
      break;
    case CalibrationDatasetLayout::kCvatPoints:
      r = EvaluateCvat(dataset_dir, options);
      break;
  }
  if (!r) return r;
  r->dataset = dataset_dir.string();
  r->split = layout == CalibrationDatasetLayout::kCvatPoints ? "" : options.split;
  r->extra["method"] = std::string(ToString(options.homography.method));
  return r;
}

OrderedJson CalibrationEvalReportToJson(const CalibrationEvalReport& r) {
  OrderedJson j;
  j["dataset"] = r.dataset;
  j["layout"] = std::string(ToString(r.layout));
  if (!r.split.empty()) j["split"] = r.split;
  j["images"] = r.images;
  j["points"] = r.points;
  j["reprojection_px"] = DistJson(r.reprojection_px);
  j["pitch_error_m"] = DistJson(r.pitch_error_m);
  if (r.iou_whole) j["iou_whole"] = DistJson(*r.iou_whole);
  if (r.iou_part) j["iou_part"] = DistJson(*r.iou_part);
  j["flagged"] = r.flagged;
  j["images_total"] = r.images_total;
  j["images_skipped"] = r.images_skipped;
  j["fits_failed"] = r.fits_failed;
  for (auto it = r.extra.begin(); it != r.extra.end(); ++it) j[it.key()] = it.value();
  return j;
}

double IouWhole(const Homography& gt, const Homography& est, double length_m, double width_m,
                const IouWholeOptions& options) {
  const double c = options.cell_m;
  const double x0 = options.clip_to_pitch ? 0 : -length_m;
  const double x1 = options.clip_to_pitch ? length_m : 2 * length_m;
  const double y0 = options.clip_to_pitch ? 0 : -width_m;
  const double y1 = options.clip_to_pitch ? width_m : 2 * width_m;
  auto in_t = [&](const cv::Point2d& p) {
    return p.x >= 0 && p.x <= length_m && p.y >= 0 && p.y <= width_m;
  };
  long long inter = 0, uni = 0;
  for (double x = x0 + c / 2; x < x1; x += c) {
    for (double y = y0 + c / 2; y < y1; y += c) {
      const bool t = in_t({x, y});
      bool m = false;
      // q is in G(T) when est^-1(gt(q)) lies in T.
      if (auto img = ProjectToImage(gt, {x, y})) {
        if (auto p = ProjectToPitch(est, *img)) m = in_t(*p);
      }
      inter += t && m;
      uni += t || m;
    }
  }
  return uni > 0 ? static_cast<double>(inter) / static_cast<double>(uni) : 0.0;
}

std::optional<double> IouWholeExact(const Homography& gt, const Homography& est, double length_m,
                                    double width_m) {
  const std::vector<cv::Point2d> t = {{0, 0}, {length_m, 0}, {length_m, width_m}, {0, width_m}};
  std::vector<cv::Point2d> m;
  for (const auto& c : t) {
    auto img = ProjectToImage(est, c);
    if (!img) return std::nullopt;
    auto back = ProjectToPitch(gt, *img);
    if (!back) return std::nullopt;
    m.push_back(*back);
  }
  const auto mf = ToFloat(m);
  if (!cv::isContourConvex(mf)) return std::nullopt;
  return ConvexIou(ToFloat(t), mf);
}

std::optional<double> IouPart(const Homography& gt, const Homography& est, cv::Size image_size_px,
                              double length_m, double width_m) {
  ValidityOptions vo;
  vo.margin_m = 0;
  // Coarse enough to keep every pitch pixel of a broadcast frame (< 1 m/px
  // on the pitch), fine enough that projected vertices stay far below float
  // range.
  vo.max_m_per_px = 100;
  auto a = ComputeValidityRegion(gt, image_size_px, length_m, width_m, vo);
  auto b = ComputeValidityRegion(est, image_size_px, length_m, width_m, vo);
  if (!a || !b) return std::nullopt;
  return ConvexIou(ToFloat(a->polygon_m), ToFloat(b->polygon_m));
}

}  // namespace touchline
