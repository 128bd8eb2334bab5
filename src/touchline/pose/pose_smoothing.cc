#include "touchline/pose/pose_smoothing.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>
#include <optional>

namespace touchline {

Status PoseSmoothingOptions::Validate() const {
  if (!(min_cutoff_hz > 0))
    return InvalidArgument(
        fmt::format("pose smoothing min_cutoff_hz {} must be > 0", min_cutoff_hz));
  if (!(beta >= 0))
    return InvalidArgument(fmt::format("pose smoothing beta {} must be >= 0", beta));
  if (!(d_cutoff_hz > 0))
    return InvalidArgument(fmt::format("pose smoothing d_cutoff_hz {} must be > 0", d_cutoff_hz));
  if (!(min_score >= 0 && min_score <= 1)) {
    return InvalidArgument(
        fmt::format("pose smoothing min_score {} must lie in [0, 1]", min_score));
  }
  if (!(max_gap_ms > 0))
    return InvalidArgument(fmt::format("pose smoothing max_gap_ms {} must be > 0", max_gap_ms));
  return OkStatus();
}

namespace {

double Alpha(double cutoff_hz, double dt_s) {
  const double tau = 1.0 / (2 * std::numbers::pi * cutoff_hz);
  return 1.0 / (1.0 + tau / dt_s);
}

// One Euro filter of one scalar signal, values in body heights.
class OneEuro {
 public:
  explicit OneEuro(const PoseSmoothingOptions& o) : o_(o) {}
  double Filter(double t_ms, double x) {
    if (!last_t_ || t_ms - *last_t_ > o_.max_gap_ms) {
      x_ = x;
      dx_ = 0;
      last_t_ = t_ms;
      return x;
    }
    const double dt = (t_ms - *last_t_) / 1000.0;
    last_t_ = t_ms;
    const double raw_dx = (x - x_) / dt;
    dx_ += Alpha(o_.d_cutoff_hz, dt) * (raw_dx - dx_);
    const double cutoff = o_.min_cutoff_hz + o_.beta * std::abs(dx_);
    x_ += Alpha(cutoff, dt) * (x - x_);
    return x_;
  }

 private:
  const PoseSmoothingOptions& o_;
  std::optional<double> last_t_;
  double x_ = 0, dx_ = 0;
};

// One pass over the track in the given order; writes filtered coordinates.
template <typename Indices>
std::vector<std::array<Point2, kNumCocoKeypoints>> Pass(const std::vector<PoseKeypoints>& poses,
                                                        const PoseSmoothingOptions& o,
                                                        const Indices& order, bool reverse_time) {
  std::vector<std::array<Point2, kNumCocoKeypoints>> out(poses.size());
  for (int k = 0; k < kNumCocoKeypoints; ++k) {
    OneEuro fx(o), fy(o);
    for (size_t i : order) {
      const PoseKeypoints& p = poses[i];
      const Keypoint& kp = p.keypoints[static_cast<size_t>(k)];
      const double scale = std::max(1.0, p.box.h_px);
      if (!(kp.score >= o.min_score)) {
        out[i][static_cast<size_t>(k)] = {kp.x_px, kp.y_px};
        continue;
      }
      // Time runs forwards for the filter in both passes.
      const double t = reverse_time ? -p.time_ms : p.time_ms;
      // Coordinates relative to the box's foot point, in body heights, so
      // the player's own travel and size do not drive the cutoff.
      const Point2 foot = p.box.FootPoint();
      const double x = fx.Filter(t, (kp.x_px - foot.x) / scale);
      const double y = fy.Filter(t, (kp.y_px - foot.y) / scale);
      out[i][static_cast<size_t>(k)] = {foot.x + x * scale, foot.y + y * scale};
    }
  }
  return out;
}

}  // namespace

Status SmoothPoseTrack(std::vector<PoseKeypoints>& poses, const PoseSmoothingOptions& o) {
  TL_RETURN_IF_ERROR(o.Validate());
  for (size_t i = 1; i < poses.size(); ++i) {
    if (!(poses[i].time_ms > poses[i - 1].time_ms)) {
      return InvalidArgument(fmt::format("pose smoothing: track {} times not increasing at {} ms",
                                         poses[i].track_id, poses[i].time_ms));
    }
  }
  std::vector<size_t> forward(poses.size()), backward(poses.size());
  for (size_t i = 0; i < poses.size(); ++i) {
    forward[i] = i;
    backward[i] = poses.size() - 1 - i;
  }
  const auto a = Pass(poses, o, forward, false);
  std::optional<std::vector<std::array<Point2, kNumCocoKeypoints>>> b;
  if (o.zero_phase) b = Pass(poses, o, backward, true);
  for (size_t i = 0; i < poses.size(); ++i) {
    for (size_t k = 0; k < static_cast<size_t>(kNumCocoKeypoints); ++k) {
      Keypoint& kp = poses[i].keypoints[k];
      if (!(kp.score >= o.min_score)) continue;
      kp.x_px = b ? 0.5 * (a[i][k].x + (*b)[i][k].x) : a[i][k].x;
      kp.y_px = b ? 0.5 * (a[i][k].y + (*b)[i][k].y) : a[i][k].y;
    }
  }
  return OkStatus();
}

}  // namespace touchline
