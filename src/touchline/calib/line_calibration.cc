#include "touchline/calib/line_calibration.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numeric>
#include <optional>
#include <random>

#include <fmt/format.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

namespace touchline {

Status LineCalibrationOptions::Validate() const {
  TL_RETURN_IF_ERROR(lines.Validate());
  if (!(min_line_length_frac > 0 && min_line_length_frac <= 1)) {
    return InvalidArgument("line_calibration.min_line_length_frac must be in (0, 1]");
  }
  if (!(min_elongation >= 1)) return InvalidArgument("line_calibration.min_elongation must be >= 1");
  if (!(max_blob_fill >= 0 && max_blob_fill <= 1)) {
    return InvalidArgument("line_calibration.max_blob_fill must be in [0, 1]");
  }
  if (working_width_px < 160) return InvalidArgument("line_calibration.working_width_px must be >= 160");
  if (camera_distance_m.empty() || camera_height_m.empty()) {
    return InvalidArgument("line_calibration.camera_distance_m and camera_height_m must not be empty");
  }
  for (double d : camera_distance_m) {
    if (!(d > 0)) return InvalidArgument("line_calibration.camera_distance_m values must be > 0");
  }
  for (double h : camera_height_m) {
    if (!(h > 0)) return InvalidArgument("line_calibration.camera_height_m values must be > 0");
  }
  if (!(min_fov_deg > 0 && max_fov_deg > min_fov_deg && max_fov_deg < 170)) {
    return InvalidArgument("line_calibration: need 0 < min_fov_deg < max_fov_deg < 170");
  }
  if (fov_steps < 2) return InvalidArgument("line_calibration.fov_steps must be >= 2");
  if (!(target_step_m > 0)) return InvalidArgument("line_calibration.target_step_m must be > 0");
  if (!(target_margin_m >= 0)) return InvalidArgument("line_calibration.target_margin_m must be >= 0");
  if (refine_candidates < 1) return InvalidArgument("line_calibration.refine_candidates must be >= 1");
  if (!(grid_tau_px > 0)) return InvalidArgument("line_calibration.grid_tau_px must be > 0");
  if (grid_prefilter_keep < 0) {
    return InvalidArgument("line_calibration.grid_prefilter_keep must be >= 0 (0: off)");
  }
  if (grid_prefilter_thin < 1) return InvalidArgument("line_calibration.grid_prefilter_thin must be >= 1");
  if (search_tau_px.empty()) return InvalidArgument("line_calibration.search_tau_px must not be empty");
  for (double t : search_tau_px) {
    if (!(t > 0)) return InvalidArgument("line_calibration.search_tau_px values must be > 0");
  }
  for (double g : chamfer_gates_px) {
    if (!(g > 0)) return InvalidArgument("line_calibration.chamfer_gates_px values must be > 0");
  }
  if (!(sample_spacing_m > 0)) return InvalidArgument("line_calibration.sample_spacing_m must be > 0");
  if (max_line_pixels < 50) return InvalidArgument("line_calibration.max_line_pixels must be >= 50");
  if (min_line_pixels < 10) return InvalidArgument("line_calibration.min_line_pixels must be >= 10");
  if (min_samples_in_image < 10) return InvalidArgument("line_calibration.min_samples_in_image must be >= 10");
  if (!(band_px > 0) || !(recall_band_px > 0)) {
    return InvalidArgument("line_calibration.band_px and recall_band_px must be > 0");
  }
  if (min_supported_markings < 0 || min_marking_support < 1) {
    return InvalidArgument("line_calibration: min_supported_markings must be >= 0 and min_marking_support >= 1");
  }
  if (!(min_precision >= 0 && min_precision <= 1) || !(min_recall >= 0 && min_recall <= 1)) {
    return InvalidArgument("line_calibration.min_precision and min_recall must be in [0, 1]");
  }
  return OkStatus();
}

namespace {

// Nearest marking point for any pitch position: a raster of the markings
// (5 cm cells, 15 m around the pitch) and, per cell, the index of the
// nearest marking cell (cv::distanceTransform with pixel labels).
class MarkingRaster {
 public:
  static constexpr double kCellM = 0.05;
  static constexpr double kMarginM = 15.0;

  explicit MarkingRaster(const PitchModel& pitch) : length_(pitch.length_m()), width_(pitch.width_m()) {
    const int cols = static_cast<int>(std::ceil((length_ + 2 * kMarginM) / kCellM));
    const int rows = static_cast<int>(std::ceil((width_ + 2 * kMarginM) / kCellM));
    cv::Mat free(rows, cols, CV_8U, cv::Scalar(255));
    if (auto markings = SampleMarkings(pitch, kCellM / 2)) {
      for (const auto& m : *markings) {
        for (const auto& p : m.points_m) {
          const int c = static_cast<int>((p.x + kMarginM) / kCellM);
          const int r = static_cast<int>((p.y + kMarginM) / kCellM);
          if (c >= 0 && r >= 0 && c < cols && r < rows) free.at<uchar>(r, c) = 0;
        }
      }
    }
    cv::Mat dist;
    cv::distanceTransform(free, dist, labels_, cv::DIST_L2, cv::DIST_MASK_5, cv::DIST_LABEL_PIXEL);
    double max_label = 0;
    cv::minMaxLoc(labels_, nullptr, &max_label);
    points_.assign(static_cast<size_t>(max_label) + 1, cv::Point2f(0, 0));
    for (int r = 0; r < rows; ++r) {
      const uchar* f = free.ptr<uchar>(r);
      const int* l = labels_.ptr<int>(r);
      for (int c = 0; c < cols; ++c) {
        if (f[c] == 0) {
          points_[l[c]] = cv::Point2f(static_cast<float>((c + 0.5) * kCellM - kMarginM),
                                      static_cast<float>((r + 0.5) * kCellM - kMarginM));
        }
      }
    }
  }

  bool Matches(const PitchModel& pitch) const {
    return pitch.length_m() == length_ && pitch.width_m() == width_;
  }

  // Nearest marking point to (x, y) pitch metres; false off the raster.
  bool Nearest(double x, double y, cv::Point2f* out) const {
    const int c = static_cast<int>(std::floor((x + kMarginM) / kCellM));
    const int r = static_cast<int>(std::floor((y + kMarginM) / kCellM));
    if (c < 0 || r < 0 || c >= labels_.cols || r >= labels_.rows) return false;
    *out = points_[labels_.at<int>(r, c)];
    return true;
  }

 private:
  double length_, width_;
  cv::Mat labels_;
  std::vector<cv::Point2f> points_;
};

const MarkingRaster& RasterFor(const PitchModel& pitch) {
  static std::mutex mutex;
  static std::unique_ptr<MarkingRaster> raster;
  std::lock_guard<std::mutex> lock(mutex);
  if (!raster || !raster->Matches(pitch)) raster = std::make_unique<MarkingRaster>(pitch);
  return *raster;
}

// A camera of the search: position (m; height above the pitch, positive),
// look-at point on the pitch, log of the horizontal field of view, roll.
struct Pose {
  double cx = 0, cy = 0, height = 0, tx = 0, ty = 0, log_fov = 0, roll_rad = 0;
  static constexpr int kParams = 7;
  double& operator[](int i) {
    double* p[kParams] = {&cx, &cy, &height, &tx, &ty, &log_fov, &roll_rad};
    return *p[i];
  }
};

double FocalPx(const Pose& pose, int width) { return width / 2.0 / std::tan(std::exp(pose.log_fov) / 2); }

// image_from_pitch of the pose in an image of `size`; false when degenerate.
bool PoseMatrix(const Pose& pose, cv::Size size, cv::Matx33d* out) {
  const cv::Vec3d c(pose.cx, pose.cy, -pose.height);
  cv::Vec3d forward = cv::Vec3d(pose.tx, pose.ty, 0) - c;
  const double n = cv::norm(forward);
  if (!(n > 1e-6)) return false;
  forward /= n;
  cv::Vec3d right = cv::Vec3d(0, 0, 1).cross(forward);
  const double rn = cv::norm(right);
  if (!(rn > 1e-6)) return false;
  right /= rn;
  const cv::Vec3d down = forward.cross(right);
  // Roll turns the image axes about the viewing direction.
  const double cr = std::cos(pose.roll_rad), sr = std::sin(pose.roll_rad);
  const cv::Vec3d x = cr * right + sr * down;
  const cv::Vec3d y = -sr * right + cr * down;
  const cv::Matx33d r(x[0], x[1], x[2], y[0], y[1], y[2], forward[0], forward[1], forward[2]);
  const cv::Vec3d t = -(r * c);
  const double f = FocalPx(pose, size.width);
  const cv::Matx33d k(f, 0, size.width / 2.0, 0, f, size.height / 2.0, 0, 0, 1);
  const cv::Matx33d rt(r(0, 0), r(0, 1), t[0], r(1, 0), r(1, 1), t[1], r(2, 0), r(2, 1), t[2]);
  *out = k * rt;
  return true;
}

struct Score {
  double precision = 0, recall = 0, f = 0;
  int in_image = 0;
};

// Shared data of one search: the working-scale distance map, marking
// samples and line pixels.
struct SearchData {
  cv::Mat dist;  // CV_32F distance to the nearest line pixel, working scale.
  cv::Size size;
  std::vector<cv::Point2d> samples;    // Pitch m.
  std::vector<cv::Point2f> line_pixels;  // Working-scale px.
  const MarkingRaster* raster = nullptr;
  int min_in_image = 30;
  double min_cy = 0;  // The camera stays behind the near touchline.
};

// Soft (tau > 0: 1 - d/tau, truncated at 0) or hard (tau < 0: d <= -tau)
// precision / recall of image_from_pitch `h`.
Score Evaluate(const SearchData& data, const cv::Matx33d& h, double tau) {
  const bool hard = tau < 0;
  const double t = std::abs(tau);
  auto credit = [&](double d) { return hard ? (d <= t ? 1.0 : 0.0) : std::max(0.0, 1.0 - d / t); };
  Score s;
  double p = 0;
  const int cols = data.size.width, rows = data.size.height;
  for (const auto& q : data.samples) {
    const double w = h(2, 0) * q.x + h(2, 1) * q.y + h(2, 2);
    if (!(w > 1e-9)) continue;
    const double u = (h(0, 0) * q.x + h(0, 1) * q.y + h(0, 2)) / w;
    const double v = (h(1, 0) * q.x + h(1, 1) * q.y + h(1, 2)) / w;
    if (!(u >= 0 && v >= 0 && u < cols && v < rows)) continue;
    ++s.in_image;
    p += credit(data.dist.at<float>(static_cast<int>(v), static_cast<int>(u)));
  }
  if (s.in_image < data.min_in_image) return s;
  s.precision = p / s.in_image;
  // h maps a pitch point in front of the camera to w > 0, so its plain
  // inverse maps a pixel below the horizon to w > 0 as well.
  const cv::Matx33d g = h.inv();
  double r = 0;
  for (const auto& px : data.line_pixels) {
    double w = g(2, 0) * px.x + g(2, 1) * px.y + g(2, 2);
    if (!(w > 1e-12)) continue;
    const double x = (g(0, 0) * px.x + g(0, 1) * px.y + g(0, 2)) / w;
    const double y = (g(1, 0) * px.x + g(1, 1) * px.y + g(1, 2)) / w;
    cv::Point2f m;
    if (!data.raster->Nearest(x, y, &m)) continue;
    w = h(2, 0) * m.x + h(2, 1) * m.y + h(2, 2);
    if (!(w > 1e-9)) continue;
    const double du = (h(0, 0) * m.x + h(0, 1) * m.y + h(0, 2)) / w - px.x;
    const double dv = (h(1, 0) * m.x + h(1, 1) * m.y + h(1, 2)) / w - px.y;
    r += credit(std::sqrt(du * du + dv * dv));
  }
  s.recall = data.line_pixels.empty() ? 0 : r / data.line_pixels.size();
  s.f = s.precision + s.recall > 0 ? 2 * s.precision * s.recall / (s.precision + s.recall) : 0;
  return s;
}

std::vector<cv::Point2f> SubsampleNonZero(const cv::Mat& mask, int max_points, double scale) {
  std::vector<cv::Point> all;
  cv::findNonZero(mask, all);
  std::vector<cv::Point2f> out;
  if (all.empty()) return out;
  std::mt19937 rng(12345);
  if (static_cast<int>(all.size()) > max_points) {
    std::shuffle(all.begin(), all.end(), rng);
    all.resize(max_points);
  }
  out.reserve(all.size());
  for (const auto& p : all) {
    out.emplace_back(static_cast<float>(p.x * scale), static_cast<float>(p.y * scale));
  }
  return out;
}

}  // namespace

cv::Mat KeepLineShapedComponents(const cv::Mat& mask, const LineCalibrationOptions& o) {
  if (mask.empty()) return mask;
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  const double long_px = o.min_line_length_frac * mask.cols;
  std::vector<uchar> keep(n, 0);
  for (int i = 1; i < n; ++i) {
    const int w = stats.at<int>(i, cv::CC_STAT_WIDTH), h = stats.at<int>(i, cv::CC_STAT_HEIGHT);
    const int longer = std::max(w, h), shorter = std::max(1, std::min(w, h));
    const double fill = static_cast<double>(stats.at<int>(i, cv::CC_STAT_AREA)) / (static_cast<double>(w) * h);
    // Long pieces stay (lines, arcs); shorter ones only when thin (a dashed
    // far touchline) or sparse (a bit of arc); compact filled blobs (shirts,
    // socks, the ball, lettering) go.
    keep[i] = longer >= long_px || (longer >= o.min_elongation * shorter) || fill <= o.max_blob_fill;
  }
  cv::Mat out(mask.size(), CV_8U, cv::Scalar(0));
  for (int r = 0; r < mask.rows; ++r) {
    const int* l = labels.ptr<int>(r);
    uchar* m = out.ptr<uchar>(r);
    for (int c = 0; c < mask.cols; ++c) m[c] = keep[l[c]] ? 255 : 0;
  }
  return out;
}

namespace {

struct Candidate {
  Pose pose;
  Score score;
};

// Hooke-Jeeves pattern search maximising the soft F score at `tau`.
Candidate PatternSearch(const SearchData& data, Candidate start, double tau, const double* initial_steps,
                        int halvings, int* evaluations) {
  auto eval = [&](const Pose& p) {
    ++*evaluations;
    // Keep the camera plausible: above the pitch, behind the near touchline.
    if (p.height < 3 || p.height > 120 || p.cy < data.min_cy) return Score{};
    cv::Matx33d h;
    if (!PoseMatrix(p, data.size, &h)) return Score{};
    return Evaluate(data, h, tau);
  };
  Candidate best = start;
  best.score = eval(best.pose);
  double steps[Pose::kParams];
  std::copy(initial_steps, initial_steps + Pose::kParams, steps);
  for (int round = 0; round <= halvings; ++round) {
    bool improved = true;
    for (int guard = 0; improved && guard < 50; ++guard) {
      improved = false;
      for (int k = 0; k < Pose::kParams; ++k) {
        for (double dir : {1.0, -1.0}) {
          Pose trial = best.pose;
          trial[k] += dir * steps[k];
          const Score s = eval(trial);
          if (s.f > best.score.f + 1e-9) {
            best.pose = trial;
            best.score = s;
            improved = true;
            break;
          }
        }
      }
    }
    for (double& s : steps) s /= 2;
  }
  return best;
}

}  // namespace

double LineRecall(const std::vector<cv::Point2f>& line_pixels, const PitchModel& pitch,
                  const Homography& homography, double band_px) {
  if (line_pixels.empty()) return 0;
  SearchData data;
  data.raster = &RasterFor(pitch);
  data.line_pixels = line_pixels;
  data.size = cv::Size(1, 1);
  data.min_in_image = 0;
  data.dist = cv::Mat(1, 1, CV_32F, cv::Scalar(0));
  return Evaluate(data, homography.image_from_pitch, -band_px).recall;
}

Result<LineCalibration> CalibrateFromLines(const cv::Mat& bgr, const PitchModel& pitch,
                                           const std::vector<Box>& exclude,
                                           const LineCalibrationOptions& o) {
  TL_RETURN_IF_ERROR(o.Validate());
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    return InvalidArgument("calibration from lines: the frame must be a non-empty BGR image");
  }
  const cv::Mat full_mask = KeepLineShapedComponents(DetectPitchLinePixels(bgr, exclude, o.lines), o);
  LineCalibration result;
  result.line_pixels = cv::countNonZero(full_mask);
  if (result.line_pixels < o.min_line_pixels) {
    return NotFound(fmt::format("calibration from lines: only {} pitch-line pixels found (need {})",
                                result.line_pixels, o.min_line_pixels));
  }

  // Working scale.
  const double scale = std::min(1.0, static_cast<double>(o.working_width_px) / bgr.cols);
  SearchData data;
  data.raster = &RasterFor(pitch);
  data.min_in_image = o.min_samples_in_image;
  data.min_cy = pitch.width_m() + 2.0;
  cv::Mat mask = full_mask;
  if (scale < 1.0) {
    cv::resize(full_mask, mask, cv::Size(), scale, scale, cv::INTER_AREA);
    cv::threshold(mask, mask, 0, 255, cv::THRESH_BINARY);
  }
  data.size = mask.size();
  data.dist = LineDistanceMap(mask);
  data.line_pixels = SubsampleNonZero(mask, o.max_line_pixels, 1.0);
  {
    auto markings = SampleMarkings(pitch, o.sample_spacing_m);
    if (!markings) return std::unexpected(markings.error());
    for (const auto& m : *markings) {
      data.samples.insert(data.samples.end(), m.points_m.begin(), m.points_m.end());
    }
  }

  // Coarse grid: every cell is scored independently (in parallel, into its
  // own slot, so the result does not depend on the thread count).
  std::vector<Pose> cells;
  const double log_min = std::log(o.min_fov_deg * CV_PI / 180), log_max = std::log(o.max_fov_deg * CV_PI / 180);
  for (double distance : o.camera_distance_m) {
    for (double height : o.camera_height_m) {
      for (double tx = -o.target_margin_m; tx <= pitch.length_m() + o.target_margin_m + 1e-9;
           tx += o.target_step_m) {
        for (double ty = -o.target_margin_m; ty <= pitch.width_m() + 1e-9; ty += o.target_step_m) {
          for (int k = 0; k < o.fov_steps; ++k) {
            Pose p;
            p.cx = pitch.length_m() / 2;
            p.cy = pitch.width_m() + distance;
            p.height = height;
            p.tx = tx;
            p.ty = ty;
            p.log_fov = log_min + (log_max - log_min) * k / (o.fov_steps - 1);
            cells.push_back(p);
          }
        }
      }
    }
  }
  // Each cell's homography once (in parallel, each into its own slot), then
  // the thinned pass (grid_prefilter_keep: the same distance map, fewer
  // samples and pixels), which decides which cells the full pass scores.
  std::vector<cv::Matx33d> cell_h(cells.size());
  std::vector<uchar> cell_valid(cells.size(), 0);
  cv::parallel_for_(cv::Range(0, static_cast<int>(cells.size())), [&](const cv::Range& range) {
    for (int i = range.start; i < range.end; ++i) cell_valid[i] = PoseMatrix(cells[i], data.size, &cell_h[i]);
  });
  std::vector<uchar> rescore = cell_valid;
  if (o.grid_prefilter_keep > 0 && o.grid_prefilter_thin > 1 &&
      static_cast<size_t>(o.grid_prefilter_keep) < cells.size()) {
    SearchData thin = data;
    thin.samples.clear();
    for (size_t i = 0; i < data.samples.size(); i += o.grid_prefilter_thin) thin.samples.push_back(data.samples[i]);
    // Every thin-th pixel (the subset is in raster order when it was not
    // shuffled, so a prefix would be the top of the frame only).
    thin.line_pixels.clear();
    for (size_t i = 0; i < data.line_pixels.size(); i += o.grid_prefilter_thin) {
      thin.line_pixels.push_back(data.line_pixels[i]);
    }
    thin.min_in_image = std::max(1, data.min_in_image / o.grid_prefilter_thin);
    std::vector<double> thin_f(cells.size(), -1.0);
    cv::parallel_for_(cv::Range(0, static_cast<int>(cells.size())), [&](const cv::Range& range) {
      for (int i = range.start; i < range.end; ++i) {
        if (cell_valid[i]) thin_f[i] = Evaluate(thin, cell_h[i], o.grid_tau_px).f;
      }
    });
    std::vector<int> order(cells.size());
    std::iota(order.begin(), order.end(), 0);
    // Best first, ties by index: the kept set does not depend on threads.
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return thin_f[a] > thin_f[b]; });
    std::fill(rescore.begin(), rescore.end(), 0);
    for (int k = 0; k < o.grid_prefilter_keep; ++k) {
      if (thin_f[order[k]] > 0) rescore[order[k]] = 1;
    }
  }
  std::vector<Score> cell_scores(cells.size());
  cv::parallel_for_(cv::Range(0, static_cast<int>(cells.size())), [&](const cv::Range& range) {
    for (int i = range.start; i < range.end; ++i) {
      if (rescore[i]) cell_scores[i] = Evaluate(data, cell_h[i], o.grid_tau_px);
    }
  });
  std::vector<Candidate> grid;
  for (size_t i = 0; i < cells.size(); ++i) {
    if (!cell_valid[i]) continue;
    ++result.poses_scored;
    if (cell_scores[i].f > 0) grid.push_back({cells[i], cell_scores[i]});
  }
  if (grid.empty()) {
    return NotFound("calibration from lines: no camera pose puts the pitch markings into the image");
  }
  std::stable_sort(grid.begin(), grid.end(),
                   [](const Candidate& a, const Candidate& b) { return a.score.f > b.score.f; });
  std::vector<Candidate> seeds;
  for (const Candidate& c : grid) {
    if (static_cast<int>(seeds.size()) >= o.refine_candidates) break;
    bool distinct = true;
    for (const Candidate& s : seeds) {
      const double d = std::hypot(c.pose.tx - s.pose.tx, c.pose.ty - s.pose.ty);
      if (d < 2.5 * o.target_step_m && std::abs(c.pose.log_fov - s.pose.log_fov) < 0.35) distinct = false;
    }
    if (distinct) seeds.push_back(c);
  }

  // From each seed: pattern search over the camera, then the 8-parameter
  // chamfer fit with shrinking gates (a homography need not be a pinhole
  // camera with the principal point at the centre: crops, zooms with a
  // moving centre), scored by the soft F at the finest tau.
  const double fov_step = (log_max - log_min) / (o.fov_steps - 1);
  const double steps[Pose::kParams] = {4.0, 6.0, 3.0, o.target_step_m / 2, o.target_step_m / 2, fov_step / 2,
                                       0.01};
  PitchTrackerOptions chamfer;
  chamfer.lines = o.lines;
  chamfer.sample_spacing_m = o.sample_spacing_m;
  chamfer.refine_gates_px = o.chamfer_gates_px;
  chamfer.min_refine_samples = 20;
  const double final_tau = o.search_tau_px.back();
  std::optional<cv::Matx33d> best_h;
  Score best_score;
  Pose best_pose;
  // Each seed is searched on its own (in parallel); the best is picked in
  // seed order, so ties and the thread count do not change the result.
  struct SeedResult {
    bool ok = false;
    cv::Matx33d h;
    Score score;
    Pose pose;
    int evaluations = 0;
  };
  std::vector<SeedResult> seed_results(seeds.size());
  cv::parallel_for_(cv::Range(0, static_cast<int>(seeds.size())), [&](const cv::Range& range) {
    for (int i = range.start; i < range.end; ++i) {
      SeedResult& out = seed_results[i];
      Candidate c = seeds[i];
      for (size_t round = 0; round < o.search_tau_px.size(); ++round) {
        double round_steps[Pose::kParams];
        for (int k = 0; k < Pose::kParams; ++k) round_steps[k] = steps[k] / (1 << round);
        c = PatternSearch(data, c, o.search_tau_px[round], round_steps, 3, &out.evaluations);
      }
      cv::Matx33d h;
      if (!PoseMatrix(c.pose, data.size, &h)) continue;
      auto start_h = Homography::FromImageFromPitch(h);
      if (!start_h) continue;
      Homography fitted = *start_h;
      if (auto refined = RefineHomographyToLines(data.dist, pitch, fitted, {}, chamfer)) fitted = *refined;
      const Score before = Evaluate(data, start_h->image_from_pitch, final_tau);
      Score after = Evaluate(data, fitted.image_from_pitch, final_tau);
      if (after.f < before.f) {
        fitted = *start_h;
        after = before;
      }
      out.ok = true;
      out.h = fitted.image_from_pitch;
      out.score = after;
      out.pose = c.pose;
    }
  });
  for (const SeedResult& r : seed_results) {
    result.poses_scored += r.evaluations;
    if (r.ok && (!best_h || r.score.f > best_score.f)) {
      best_h = r.h;
      best_score = r.score;
      best_pose = r.pose;
    }
  }
  if (!best_h) return NotFound("calibration from lines: every candidate pose is degenerate");

  // Full-frame homography and its polish against the full-resolution lines.
  const cv::Matx33d to_full(1 / scale, 0, 0, 0, 1 / scale, 0, 0, 0, 1);
  auto homography = Homography::FromImageFromPitch(to_full * *best_h);
  if (!homography) return NotFound("calibration from lines: the best pose gives a singular homography");
  const Pose best_pose_full = best_pose;
  // The polish fits to the cores of the lines: a painted line is 3-6 px
  // across, and the distance map of the full width is zero anywhere across
  // it, which leaves the fit free to slide by half a line width. One 3x3
  // erosion keeps the core of thick lines; lines it would erase entirely
  // (thin, far ones) are kept as they are.
  cv::Mat core;
  cv::erode(full_mask, core, cv::Mat());
  {
    cv::Mat near_core, thin;
    cv::dilate(core, near_core, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(5, 5)));
    cv::bitwise_and(full_mask, ~near_core, thin);
    cv::bitwise_or(core, thin, core);
  }
  const cv::Mat full_dist = LineDistanceMap(core);
  PitchTrackerOptions polish;
  polish.lines = o.lines;
  polish.sample_spacing_m = o.sample_spacing_m;
  polish.refine_gates_px = {o.band_px * 2, o.band_px};
  Homography final_h = *homography;
  const auto before = AlignmentScore(full_dist, pitch, final_h, exclude, o.band_px, o.sample_spacing_m);
  if (auto refined = RefineHomographyToLines(full_dist, pitch, final_h, exclude, polish)) {
    const auto after = AlignmentScore(full_dist, pitch, *refined, exclude, o.band_px, o.sample_spacing_m);
    if (after && (!before || *after >= *before)) final_h = *refined;
  }
  const std::vector<cv::Point2f> full_pixels = SubsampleNonZero(full_mask, 4 * o.max_line_pixels, 1.0);
  result.homography = final_h;
  result.precision =
      AlignmentScore(full_dist, pitch, final_h, exclude, o.band_px, o.sample_spacing_m).value_or(0);
  result.recall = LineRecall(full_pixels, pitch, final_h, o.recall_band_px);
  result.score = result.precision + result.recall > 0
                     ? 2 * result.precision * result.recall / (result.precision + result.recall)
                     : 0;
  result.focal_length_px = FocalPx(best_pose_full, bgr.cols);
  result.camera_position_m = cv::Point3d(best_pose_full.cx, best_pose_full.cy, -best_pose_full.height);
  {
    auto markings = SampleMarkings(pitch, o.sample_spacing_m);
    if (!markings) return std::unexpected(markings.error());
    for (const auto& m : *markings) {
      int support = 0;
      for (const auto& p : m.points_m) {
        const auto q = ProjectToImage(final_h, p);
        if (!q || q->x < 0 || q->y < 0 || q->x > full_dist.cols - 1 || q->y > full_dist.rows - 1) continue;
        if (full_dist.at<float>(static_cast<int>(q->y), static_cast<int>(q->x)) <= o.band_px) ++support;
      }
      if (support >= o.min_marking_support) ++result.supported_markings;
    }
  }
  if (result.supported_markings < o.min_supported_markings) {
    return NotFound(fmt::format(
        "calibration from lines: the best pose is supported by only {} marking(s) (need {}; precision {:.2f}, "
        "recall {:.2f}): too few lines to fix the view",
        result.supported_markings, o.min_supported_markings, result.precision, result.recall));
  }
  if (result.precision < o.min_precision || result.recall < o.min_recall) {
    return NotFound(fmt::format(
        "calibration from lines: no pose explains the {} line pixels well enough (best precision {:.2f}, "
        "recall {:.2f}; need {:.2f} and {:.2f})",
        result.line_pixels, result.precision, result.recall, o.min_precision, o.min_recall));
  }
  return result;
}

}  // namespace touchline
