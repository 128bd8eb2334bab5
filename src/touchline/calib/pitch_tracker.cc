#include "touchline/calib/pitch_tracker.h"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace touchline {

Status PitchLineOptions::Validate() const {
  if (tophat_size_px < 3) return InvalidArgument("pitch_tracker.lines.tophat_size_px must be >= 3");
  if (min_contrast < 1) return InvalidArgument("pitch_tracker.lines.min_contrast must be >= 1");
  if (max_saturation < 0 || max_saturation > 255) {
    return InvalidArgument("pitch_tracker.lines.max_saturation must be in [0, 255]");
  }
  if (grass_dilation_px < 0)
    return InvalidArgument("pitch_tracker.lines.grass_dilation_px must be >= 0");
  if (min_component_px < 0)
    return InvalidArgument("pitch_tracker.lines.min_component_px must be >= 0");
  if (!(min_grass_share >= 0 && min_grass_share <= 1)) {
    return InvalidArgument("pitch_tracker.lines.min_grass_share must be in [0, 1]");
  }
  if (min_saturation_drop < 0 || min_saturation_drop > 255) {
    return InvalidArgument("pitch_tracker.lines.min_saturation_drop must be in [0, 255]");
  }
  if (grass_window_px < 3)
    return InvalidArgument("pitch_tracker.lines.grass_window_px must be >= 3");
  return OkStatus();
}

Status PitchTrackerOptions::Validate() const {
  TL_RETURN_IF_ERROR(lines.Validate());
  if (working_width_px < 64) return InvalidArgument("pitch_tracker.working_width_px must be >= 64");
  if (max_features < 8) return InvalidArgument("pitch_tracker.max_features must be >= 8");
  if (!(feature_quality > 0 && feature_quality < 1)) {
    return InvalidArgument("pitch_tracker.feature_quality must be in (0, 1)");
  }
  if (feature_spacing_px < 1)
    return InvalidArgument("pitch_tracker.feature_spacing_px must be >= 1");
  if (!(refill_fraction >= 0 && refill_fraction <= 1))
    return InvalidArgument("pitch_tracker.refill_fraction must be in [0, 1]");
  if (!(ransac_threshold_px > 0))
    return InvalidArgument("pitch_tracker.ransac_threshold_px must be > 0");
  if (min_inliers < 4) return InvalidArgument("pitch_tracker.min_inliers must be >= 4");
  for (double g : refine_gates_px) {
    if (!(g > 0)) return InvalidArgument("pitch_tracker.refine_gates_px must all be > 0");
  }
  if (min_refine_samples < 8)
    return InvalidArgument("pitch_tracker.min_refine_samples must be >= 8");
  if (!(sample_spacing_m > 0)) return InvalidArgument("pitch_tracker.sample_spacing_m must be > 0");
  if (!(alignment_band_px > 0))
    return InvalidArgument("pitch_tracker.alignment_band_px must be > 0");
  if (!(min_valid_alignment >= 0 && min_valid_alignment <= 1)) {
    return InvalidArgument("pitch_tracker.min_valid_alignment must be in [0, 1]");
  }
  return OkStatus();
}

namespace {

bool InsideAny(const cv::Point2d& p, const std::vector<Box>& boxes) {
  for (const Box& b : boxes) {
    if (p.x >= b.x_px && p.x <= b.Right() && p.y >= b.y_px && p.y <= b.Bottom()) return true;
  }
  return false;
}

// Marking samples, cached per pitch model and spacing (the model is fixed
// for a run, and sampling every frame would be wasted work).
const std::vector<cv::Point2d>& MarkingSamples(const PitchModel& pitch, double spacing_m) {
  thread_local std::vector<cv::Point2d> cache;
  thread_local double cached_spacing = -1, cached_length = -1, cached_width = -1;
  if (cached_spacing != spacing_m || cached_length != pitch.length_m() ||
      cached_width != pitch.width_m()) {
    cache.clear();
    if (auto markings = SampleMarkings(pitch, spacing_m)) {
      for (const auto& m : *markings) {
        for (const auto& p : m.points_m) cache.push_back(p);
      }
    }
    cached_spacing = spacing_m;
    cached_length = pitch.length_m();
    cached_width = pitch.width_m();
  }
  return cache;
}

float Bilinear(const cv::Mat& m, double x, double y) {
  const int x0 = std::clamp(static_cast<int>(std::floor(x)), 0, m.cols - 2);
  const int y0 = std::clamp(static_cast<int>(std::floor(y)), 0, m.rows - 2);
  const double fx = std::clamp(x - x0, 0.0, 1.0), fy = std::clamp(y - y0, 0.0, 1.0);
  const float a = m.at<float>(y0, x0), b = m.at<float>(y0, x0 + 1);
  const float c = m.at<float>(y0 + 1, x0), d = m.at<float>(y0 + 1, x0 + 1);
  return static_cast<float>((1 - fy) * ((1 - fx) * a + fx * b) + fy * ((1 - fx) * c + fx * d));
}

}  // namespace

cv::Mat DetectPitchLinePixels(const cv::Mat& bgr, const std::vector<Box>& exclude,
                              const PitchLineOptions& o) {
  if (bgr.empty() || bgr.type() != CV_8UC3) return {};
  cv::Mat hsv, gray, tophat, grass;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  const cv::Mat kernel =
      cv::getStructuringElement(cv::MORPH_RECT, cv::Size(o.tophat_size_px, o.tophat_size_px));
  cv::morphologyEx(gray, tophat, cv::MORPH_TOPHAT, kernel);
  cv::inRange(hsv, cv::Scalar(30, 40, 40), cv::Scalar(90, 255, 255), grass);
  cv::Mat grass_share;  // Share of grass pixels around each pixel, 0..255.
  if (o.min_grass_share > 0) {
    cv::boxFilter(grass, grass_share, CV_8U, cv::Size(o.grass_window_px, o.grass_window_px));
  }
  const int min_share = static_cast<int>(std::lround(o.min_grass_share * 255));
  cv::Mat local_saturation;
  if (o.min_saturation_drop > 0) {
    cv::Mat channels[3];
    cv::split(hsv, channels);
    cv::boxFilter(channels[1], local_saturation, CV_8U,
                  cv::Size(o.grass_window_px, o.grass_window_px));
  }
  // The pitch is the largest grass region with its holes (lines, players)
  // filled: green seats, banners and the grass strip under the boards stay out.
  const int close = 2 * o.grass_dilation_px + 1;
  cv::morphologyEx(grass, grass, cv::MORPH_CLOSE,
                   cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(close, close)));
  {
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(grass, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    int best = -1;
    double best_area = 0;
    for (size_t i = 0; i < contours.size(); ++i) {
      const double a = cv::contourArea(contours[i]);
      if (a > best_area) {
        best_area = a;
        best = static_cast<int>(i);
      }
    }
    grass.setTo(0);
    if (best >= 0) cv::drawContours(grass, contours, best, cv::Scalar(255), cv::FILLED);
  }
  cv::Mat mask(bgr.size(), CV_8U, cv::Scalar(0));
  for (int r = 0; r < bgr.rows; ++r) {
    const auto* t = tophat.ptr<uchar>(r);
    const auto* h = hsv.ptr<cv::Vec3b>(r);
    const auto* g = grass.ptr<uchar>(r);
    const uchar* share = grass_share.empty() ? nullptr : grass_share.ptr<uchar>(r);
    const uchar* local_s = local_saturation.empty() ? nullptr : local_saturation.ptr<uchar>(r);
    auto* m = mask.ptr<uchar>(r);
    for (int c = 0; c < bgr.cols; ++c) {
      const bool pale =
          h[c][1] <= o.max_saturation || (local_s && h[c][1] + o.min_saturation_drop <= local_s[c]);
      if (t[c] >= o.min_contrast && pale && g[c] && (!share || share[c] >= min_share)) {
        m[c] = 255;
      }
    }
  }
  if (o.min_component_px > 1) {
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
    std::vector<uchar> keep(n, 0);
    for (int i = 1; i < n; ++i) keep[i] = stats.at<int>(i, cv::CC_STAT_AREA) >= o.min_component_px;
    for (int r = 0; r < mask.rows; ++r) {
      const int* l = labels.ptr<int>(r);
      uchar* m = mask.ptr<uchar>(r);
      for (int c = 0; c < mask.cols; ++c) m[c] = keep[l[c]] ? 255 : 0;
    }
  }
  for (const Box& b : exclude) {
    const cv::Rect r =
        cv::Rect(static_cast<int>(std::floor(b.x_px)), static_cast<int>(std::floor(b.y_px)),
                 static_cast<int>(std::ceil(b.w_px)) + 1, static_cast<int>(std::ceil(b.h_px)) + 1) &
        cv::Rect(0, 0, mask.cols, mask.rows);
    if (r.area() > 0) mask(r).setTo(0);
  }
  return mask;
}

cv::Mat LineDistanceMap(const cv::Mat& line_mask) {
  cv::Mat inverted, dist;
  cv::bitwise_not(line_mask, inverted);  // Zero at line pixels.
  cv::distanceTransform(inverted, dist, cv::DIST_L2, cv::DIST_MASK_5);
  return dist;
}

std::optional<double> AlignmentScore(const cv::Mat& dist, const PitchModel& pitch,
                                     const Homography& h, const std::vector<Box>& exclude,
                                     double band_px, double spacing_m) {
  if (dist.empty()) return std::nullopt;
  int inside = 0, on_line = 0;
  for (const auto& p : MarkingSamples(pitch, spacing_m)) {
    const auto q = ProjectToImage(h, p);
    if (!q || q->x < 0 || q->y < 0 || q->x > dist.cols - 1 || q->y > dist.rows - 1) continue;
    if (InsideAny(*q, exclude)) continue;
    ++inside;
    if (Bilinear(dist, q->x, q->y) <= band_px) ++on_line;
  }
  if (inside < 10) return std::nullopt;
  return static_cast<double>(on_line) / inside;
}

std::optional<Homography> RefineHomographyToLines(const cv::Mat& dist, const PitchModel& pitch,
                                                  const Homography& initial,
                                                  const std::vector<Box>& exclude,
                                                  const PitchTrackerOptions& o) {
  if (dist.empty()) return std::nullopt;
  cv::Mat gx, gy;
  cv::Sobel(dist, gx, CV_32F, 1, 0, 3, 1.0 / 8);
  cv::Sobel(dist, gy, CV_32F, 0, 1, 3, 1.0 / 8);
  // The correction is a homography in normalised image coordinates (centred,
  // scaled by the width) applied after the current one, so the 8 unknowns
  // are well conditioned: H' = T^-1 (I + A) T H.
  const double scale = 2.0 / dist.cols;
  const cv::Matx33d t(scale, 0, -1, 0, scale, -static_cast<double>(dist.rows) / dist.cols, 0, 0, 1);
  const cv::Matx33d t_inv = t.inv();
  const auto& samples = MarkingSamples(pitch, o.sample_spacing_m);
  // Truncated chamfer cost and the samples inside the image.
  auto cost = [&](const Homography& h, double gate, int* used) {
    double c = 0;
    int n = 0;
    for (const auto& p : samples) {
      const auto q = ProjectToImage(h, p);
      if (!q || q->x < 1 || q->y < 1 || q->x > dist.cols - 2 || q->y > dist.rows - 2) continue;
      if (InsideAny(*q, exclude)) continue;
      const double d = std::min<double>(Bilinear(dist, q->x, q->y), gate);
      c += d * d;
      if (d < gate) ++n;
    }
    if (used) *used = n;
    return c;
  };
  Homography h = initial;
  bool changed = false;
  for (double gate : o.refine_gates_px) {
    for (int iteration = 0; iteration < 8; ++iteration) {
      cv::Matx<double, 8, 8> jtj = cv::Matx<double, 8, 8>::zeros();
      cv::Matx<double, 8, 1> jtr = cv::Matx<double, 8, 1>::zeros();
      int n = 0;
      for (const auto& p : samples) {
        const auto q = ProjectToImage(h, p);
        if (!q || q->x < 1 || q->y < 1 || q->x > dist.cols - 2 || q->y > dist.rows - 2) continue;
        if (InsideAny(*q, exclude)) continue;
        const double d = Bilinear(dist, q->x, q->y);
        if (d >= gate) continue;
        const double dx = Bilinear(gx, q->x, q->y), dy = Bilinear(gy, q->x, q->y);
        const double x = t(0, 0) * q->x + t(0, 2), y = t(1, 1) * q->y + t(1, 2);
        // d(pixel)/d(A) = (1/scale) d(normalised)/d(A) at A = 0.
        const double ju[8] = {x, y, 1, 0, 0, 0, -x * x, -x * y};
        const double jv[8] = {0, 0, 0, x, y, 1, -y * x, -y * y};
        double j[8];
        for (int k = 0; k < 8; ++k) j[k] = (dx * ju[k] + dy * jv[k]) / scale;
        for (int r = 0; r < 8; ++r) {
          jtr(r) += j[r] * d;
          for (int c = 0; c < 8; ++c) jtj(r, c) += j[r] * j[c];
        }
        ++n;
      }
      if (n < o.min_refine_samples) return changed ? std::optional(h) : std::nullopt;
      int used = 0;
      const double before = cost(h, gate, &used);
      bool improved = false;
      // Levenberg-Marquardt damping: retry with more damping until the
      // truncated cost goes down.
      for (double lambda = 1e-3; lambda < 1e3 && !improved; lambda *= 10) {
        cv::Matx<double, 8, 8> a = jtj;
        for (int k = 0; k < 8; ++k) a(k, k) *= 1 + lambda;
        cv::Matx<double, 8, 1> delta;
        if (!cv::solve(a, -jtr, delta, cv::DECOMP_CHOLESKY)) break;
        const cv::Matx33d step(1 + delta(0), delta(1), delta(2), delta(3), 1 + delta(4), delta(5),
                               delta(6), delta(7), 1);
        auto next = Homography::FromImageFromPitch(t_inv * step * t * h.image_from_pitch);
        if (!next) continue;
        if (cost(*next, gate, nullptr) < before) {
          h = *next;
          changed = true;
          improved = true;
        }
      }
      if (!improved) break;
    }
  }
  return changed ? std::optional(h) : std::nullopt;
}

PitchTracker::PitchTracker(PitchModel pitch, PitchTrackerOptions options)
    : pitch_(std::move(pitch)), options_(std::move(options)) {}

void PitchTracker::Reset() {
  current_.reset();
  previous_gray_.release();
  features_.clear();
}

namespace {

cv::Mat WorkingGray(const cv::Mat& bgr, double scale) {
  cv::Mat gray;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  if (scale < 1.0) cv::resize(gray, gray, cv::Size(), scale, scale, cv::INTER_AREA);
  return gray;
}

}  // namespace

PitchTrackState PitchTracker::Finish(const cv::Mat& bgr, const Homography& h,
                                     const std::vector<Box>& players, bool tracked, int inliers,
                                     bool use_lines) {
  PitchTrackState state;
  state.tracked = tracked;
  state.flow_inliers = inliers;
  if (!use_lines) {
    state.homography = h;
    state.alignment = last_alignment_;
    state.valid = tracked && state.alignment && *state.alignment >= options_.min_valid_alignment;
    current_ = h;
    last_ = h;
    return state;
  }
  // The lines are found and the homography pulled onto them at the working
  // scale (the line options and gates are in working px; a 1080p frame
  // costs a quarter); the alignment band stays in full-frame px.
  cv::Mat view = bgr;
  std::vector<Box> view_players = players;
  Homography view_h = h;
  const cv::Matx33d s(scale_, 0, 0, 0, scale_, 0, 0, 0, 1);
  if (scale_ < 1.0) {
    cv::resize(bgr, view, cv::Size(), scale_, scale_, cv::INTER_AREA);
    for (Box& b : view_players)
      b = Box{b.x_px * scale_, b.y_px * scale_, b.w_px * scale_, b.h_px * scale_};
    if (auto scaled = Homography::FromImageFromPitch(s * h.image_from_pitch)) view_h = *scaled;
  }
  const double band_px = options_.alignment_band_px * scale_;
  const cv::Mat dist = LineDistanceMap(DetectPitchLinePixels(view, view_players, options_.lines));
  Homography best = h;
  state.alignment =
      AlignmentScore(dist, pitch_, view_h, view_players, band_px, options_.sample_spacing_m);
  if (options_.refine_with_lines) {
    if (auto refined = RefineHomographyToLines(dist, pitch_, view_h, view_players, options_)) {
      const auto a =
          AlignmentScore(dist, pitch_, *refined, view_players, band_px, options_.sample_spacing_m);
      if (a && (!state.alignment || *a >= *state.alignment)) {
        const cv::Matx33d s_inv(1 / scale_, 0, 0, 0, 1 / scale_, 0, 0, 0, 1);
        if (auto full = Homography::FromImageFromPitch(s_inv * refined->image_from_pitch)) {
          best = *full;
          state.alignment = a;
          state.refined = true;
        }
      }
    }
  }
  state.homography = best;
  last_alignment_ = state.alignment;
  state.valid = tracked && state.alignment && *state.alignment >= options_.min_valid_alignment;
  current_ = best;
  last_ = best;
  return state;
}

Result<PitchTrackState> PitchTracker::Anchor(const cv::Mat& bgr, const Homography& homography,
                                             const std::vector<Box>& players, bool use_lines) {
  TL_RETURN_IF_ERROR(options_.Validate());
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    return InvalidArgument("pitch tracker: the anchor frame must be a non-empty BGR image");
  }
  frame_size_ = bgr.size();
  scale_ = std::min(1.0, static_cast<double>(options_.working_width_px) / bgr.cols);
  previous_gray_ = WorkingGray(bgr, scale_);
  features_.clear();
  if (!use_lines) last_alignment_.reset();
  return Finish(bgr, homography, players, /*tracked=*/true, 0, use_lines);
}

Result<PitchTrackState> PitchTracker::Track(const cv::Mat& bgr, const std::vector<Box>& players,
                                            bool use_lines) {
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    return InvalidArgument("pitch tracker: empty or non-BGR frame");
  }
  if (!current_ || previous_gray_.empty()) return PitchTrackState{};
  if (bgr.size() != frame_size_) {
    return InvalidArgument("pitch tracker: frame size changed from " +
                           std::to_string(frame_size_.width) + "x" +
                           std::to_string(frame_size_.height) + " to " + std::to_string(bgr.cols) +
                           "x" + std::to_string(bgr.rows));
  }
  const cv::Mat gray = WorkingGray(bgr, scale_);
  cv::Mat mask(previous_gray_.size(), CV_8U, cv::Scalar(255));
  for (const Box& b : players) {
    const double m = options_.box_margin_px;
    cv::rectangle(
        mask,
        cv::Point(static_cast<int>((b.x_px - m) * scale_), static_cast<int>((b.y_px - m) * scale_)),
        cv::Point(static_cast<int>((b.Right() + m) * scale_),
                  static_cast<int>((b.Bottom() + m) * scale_)),
        cv::Scalar(0), cv::FILLED);
  }
  // The features followed into the previous frame, those off the players;
  // new corners when too few remain.
  std::vector<cv::Point2f> prev_pts;
  for (const cv::Point2f& p : features_) {
    const int x = static_cast<int>(p.x), y = static_cast<int>(p.y);
    if (x >= 0 && y >= 0 && x < mask.cols && y < mask.rows && mask.at<uchar>(y, x)) prev_pts.push_back(p);
  }
  features_.clear();
  if (static_cast<double>(prev_pts.size()) < options_.refill_fraction * options_.max_features) {
    prev_pts.clear();
    cv::goodFeaturesToTrack(previous_gray_, prev_pts, options_.max_features,
                            options_.feature_quality, options_.feature_spacing_px * scale_, mask);
  }
  std::vector<cv::Point2f> from, to;
  if (static_cast<int>(prev_pts.size()) >= options_.min_inliers) {
    std::vector<cv::Point2f> next_pts;
    std::vector<uchar> status;
    std::vector<float> err;
    cv::calcOpticalFlowPyrLK(previous_gray_, gray, prev_pts, next_pts, status, err);
    for (size_t i = 0; i < prev_pts.size(); ++i) {
      if (!status[i]) continue;
      from.push_back(prev_pts[i]);
      to.push_back(next_pts[i]);
    }
  }
  previous_gray_ = gray;
  int inliers = 0;
  cv::Mat motion;
  if (static_cast<int>(from.size()) >= options_.min_inliers) {
    std::vector<uchar> inlier_mask;
    try {
      motion = cv::findHomography(from, to, cv::RANSAC, options_.ransac_threshold_px, inlier_mask,
                                  2000, 0.995);
    } catch (const cv::Exception&) {
      motion.release();
    }
    for (uchar v : inlier_mask) inliers += v ? 1 : 0;
    if (!motion.empty() && options_.refill_fraction < 1.0) {
      for (size_t i = 0; i < to.size() && i < inlier_mask.size(); ++i) {
        if (inlier_mask[i]) features_.push_back(to[i]);
      }
    }
  }
  if (motion.empty() || inliers < options_.min_inliers) {
    features_.clear();
    // Motion lost (blur, a flash, the pitch covered): keep the last
    // homography, flagged untracked, so line re-anchoring can still recover.
    // Lines are always looked at then.
    PitchTrackState state = Finish(bgr, *current_, players, /*tracked=*/false, inliers);
    return state;
  }
  // Full-frame motion: S^-1 * M * S with S the working-scale matrix.
  const cv::Matx33d s(scale_, 0, 0, 0, scale_, 0, 0, 0, 1);
  const cv::Matx33d s_inv(1 / scale_, 0, 0, 0, 1 / scale_, 0, 0, 0, 1);
  const cv::Matx33d full = s_inv * cv::Matx33d(motion) * s;
  auto moved = Homography::FromImageFromPitch(full * current_->image_from_pitch);
  if (!moved) return Finish(bgr, *current_, players, /*tracked=*/false, inliers);
  PitchTrackState state = Finish(bgr, *moved, players, /*tracked=*/true, inliers, use_lines);
  state.image_from_previous = full;
  return state;
}

void PitchTracker::SaveState(StateWriter& out) const {
  out.Section("pitch_tracker");
  out.Mat(previous_gray_);
  out.PodVector(features_);
  out.Pod(scale_);
  out.Pod(frame_size_);
  out.Pod(current_);
  out.Pod(last_);
  out.Pod(last_alignment_);
}

Status PitchTracker::LoadState(StateReader& in) {
  in.Section("pitch_tracker");
  in.Mat(&previous_gray_);
  in.PodVector(&features_);
  in.Pod(&scale_);
  in.Pod(&frame_size_);
  in.Pod(&current_);
  in.Pod(&last_);
  in.Pod(&last_alignment_);
  return in.status();
}

}  // namespace touchline
