#include "touchline/track/ball_tracker.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace touchline {
namespace {

Status CheckPositive(std::string_view field, double value) {
  if (!std::isfinite(value) || value <= 0) {
    return InvalidArgument(
        fmt::format("greedy ball tracker option {} = {}: must be a positive number", field, value));
  }
  return OkStatus();
}

// One online ball track: the detection nearest to where the ball was, within
// a physically plausible reach; a new track when the ball reappears far away
// or after max_lost_ms without a ball.
class GreedyBallTracker final : public BallTracker {
 public:
  explicit GreedyBallTracker(const GreedyBallOptions& o) : o_(o) {}
  void Reset() override { active_ = false; }

  Result<std::optional<TrackingRow>> Update(const BallFrame& f) override {
    const time_ms_t time_ms = f.time_ms;
    const auto& h = f.homography;
    if (active_ && time_ms - last_ms_ > o_.max_lost_ms) active_ = false;
    const Detection* best = nullptr;
    double best_cost = 1e18;
    for (const auto& d : f.balls) {
      double cost = -d.score;
      if (active_) {
        const Point2 c = d.box.Center();
        const double dist_px = std::hypot(c.x - last_px_.x, c.y - last_px_.y);
        bool plausible = dist_px <= o_.max_jump_px;
        if (h && last_m_) {
          if (auto p = ProjectToPitch(*h, {c.x, c.y})) {
            const double dist_m = std::hypot(p->x - last_m_->x, p->y - last_m_->y);
            plausible =
                plausible && dist_m <= o_.max_speed_mps * (time_ms - last_ms_) / 1000.0 + 1.0;
          }
        }
        if (!plausible) continue;
        cost = dist_px / o_.max_jump_px - d.score;
      }
      if (cost < best_cost) {
        best_cost = cost;
        best = &d;
      }
    }
    if (!best && !active_ && !f.balls.empty()) {
      best = &*std::max_element(
          f.balls.begin(), f.balls.end(),
          [](const Detection& a, const Detection& b) { return a.score < b.score; });
    }
    if (!best) return std::nullopt;
    if (!active_) {
      id_ = next_id_++;
      active_ = true;
      last_m_.reset();
    }
    TrackingRow row;
    row.frame = f.frame;
    row.time_ms = time_ms;
    row.track_id = id_;
    row.role = Role::kBall;
    row.box = best->box;
    const Point2 c = best->box.Center();
    // The ball's "foot point" is its centre: it is usually on or near the
    // ground, and its box is a few pixels tall.
    row.foot_px = c;
    row.confidence = best->score;
    if (h) {
      if (auto p = ProjectToPitch(*h, {c.x, c.y})) {
        row.x_m = p->x;
        row.y_m = p->y;
        if (last_m_ && time_ms > last_ms_) {
          row.speed_mps =
              std::hypot(p->x - last_m_->x, p->y - last_m_->y) / ((time_ms - last_ms_) / 1000.0);
        }
        last_m_ = *p;
      }
    }
    last_px_ = {c.x, c.y};
    last_ms_ = time_ms;
    return row;
  }

  void SaveState(StateWriter& out) const override {
    out.Section("greedy_ball_tracker");
    out.Pod(active_);
    out.Pod(id_);
    out.Pod(next_id_);
    out.Pod(last_px_);
    out.Pod(last_m_);
    out.Pod(last_ms_);
  }
  Status LoadState(StateReader& in) override {
    in.Section("greedy_ball_tracker");
    in.Pod(&active_);
    in.Pod(&id_);
    in.Pod(&next_id_);
    in.Pod(&last_px_);
    in.Pod(&last_m_);
    in.Pod(&last_ms_);
    return in.status();
  }

 private:
  GreedyBallOptions o_;
  bool active_ = false;
  track_id_t id_ = kInvalidTrackId;
  track_id_t next_id_ = kFirstBallTrackId;
  cv::Point2d last_px_;
  std::optional<cv::Point2d> last_m_;
  time_ms_t last_ms_ = 0;
};

}  // namespace

std::string_view ToString(BallTrackerKind kind) {
  switch (kind) {
    case BallTrackerKind::kGreedy:
      return "greedy";
    case BallTrackerKind::kKalman:
      return "kalman";
  }
  return "greedy";
}

std::optional<BallTrackerKind> BallTrackerKindFromString(std::string_view name) {
  for (BallTrackerKind k : {BallTrackerKind::kGreedy, BallTrackerKind::kKalman}) {
    if (ToString(k) == name) return k;
  }
  return std::nullopt;
}

Status GreedyBallOptions::Validate() const {
  TL_RETURN_IF_ERROR(CheckPositive("max_speed_mps", max_speed_mps));
  TL_RETURN_IF_ERROR(CheckPositive("max_jump_px", max_jump_px));
  TL_RETURN_IF_ERROR(CheckPositive("max_lost_ms", max_lost_ms));
  return OkStatus();
}

std::unique_ptr<BallTracker> MakeGreedyBallTracker(const GreedyBallOptions& options) {
  return std::make_unique<GreedyBallTracker>(options);
}

Status BallTrackerOptions::Validate() const {
  return kind == BallTrackerKind::kGreedy ? greedy.Validate() : kalman.Validate();
}

Result<std::unique_ptr<BallTracker>> CreateBallTracker(const BallTrackerOptions& options,
                                                       Detector* window_detector) {
  TL_RETURN_IF_ERROR(options.Validate());
  if (options.kind == BallTrackerKind::kGreedy) return MakeGreedyBallTracker(options.greedy);
  return MakeKalmanBallTracker(options.kalman, window_detector);
}

}  // namespace touchline
