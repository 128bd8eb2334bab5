#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "touchline/detect/detector.h"
#include "touchline/track/ball_tracker.h"

namespace touchline {
namespace {

Status CheckRange(std::string_view field, double value, double lo, double hi) {
  if (!std::isfinite(value) || value < lo || value > hi) {
    return InvalidArgument(fmt::format("kalman ball tracker option {} = {}: must be in [{}, {}]",
                                       field, value, lo, hi));
  }
  return OkStatus();
}

// Constant-velocity filter on a 2-D point with white-noise acceleration of
// spectral density q (Bar-Shalom et al. 2001, 6.2.2); the two axes are
// independent (isotropic noise), each with state (position, velocity).
class PointFilter {
 public:
  PointFilter(Point2 z, double measurement_std, double velocity_std) {
    for (int k = 0; k < 2; ++k) {
      a_[k] = {k == 0 ? z.x : z.y, 0.0, measurement_std * measurement_std, 0.0,
               velocity_std * velocity_std};
    }
  }
  void Predict(double dt_s, double accel_std) {
    if (dt_s <= 0) return;
    const double q = accel_std * accel_std;
    for (auto& a : a_) {
      a.p += a.v * dt_s;
      const double pp = a.pp + 2 * dt_s * a.pv + dt_s * dt_s * a.vv + q * dt_s * dt_s * dt_s / 3;
      const double pv = a.pv + dt_s * a.vv + q * dt_s * dt_s / 2;
      const double vv = a.vv + q * dt_s;
      a.pp = pp;
      a.pv = pv;
      a.vv = vv;
    }
  }
  double Mahalanobis2(Point2 z, double measurement_std) const {
    const double r = measurement_std * measurement_std;
    const double dx = z.x - a_[0].p, dy = z.y - a_[1].p;
    return dx * dx / (a_[0].pp + r) + dy * dy / (a_[1].pp + r);
  }
  void Update(Point2 z, double measurement_std) {
    const double r = measurement_std * measurement_std;
    for (int k = 0; k < 2; ++k) {
      auto& a = a_[k];
      const double s = a.pp + r;
      const double kp = a.pp / s, kv = a.pv / s;
      const double y = (k == 0 ? z.x : z.y) - a.p;
      a.p += kp * y;
      a.v += kv * y;
      // (I - K H) P for H = [1 0].
      const double pp = (1 - kp) * a.pp;
      const double pv = (1 - kp) * a.pv;
      const double vv = a.vv - kv * a.pv;
      a.pp = pp;
      a.pv = pv;
      a.vv = vv;
    }
  }
  void Affine(const cv::Matx23d& m) {
    const double x = a_[0].p, y = a_[1].p, vx = a_[0].v, vy = a_[1].v;
    a_[0].p = m(0, 0) * x + m(0, 1) * y + m(0, 2);
    a_[1].p = m(1, 0) * x + m(1, 1) * y + m(1, 2);
    a_[0].v = m(0, 0) * vx + m(0, 1) * vy;
    a_[1].v = m(1, 0) * vx + m(1, 1) * vy;
    const double s2 = std::abs(m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0));
    for (auto& a : a_) {
      a.pp *= s2;
      a.pv *= s2;
      a.vv *= s2;
    }
  }
  void SetPosition(Point2 p, Point2 v) {
    a_[0].p = p.x;
    a_[1].p = p.y;
    a_[0].v = v.x;
    a_[1].v = v.y;
  }
  // Scales the velocity (friction, speed cap).
  void ScaleVelocity(double f) {
    for (auto& a : a_) a.v *= f;
  }
  Point2 Position() const { return {a_[0].p, a_[1].p}; }
  Point2 Velocity() const { return {a_[0].v, a_[1].v}; }
  double Speed() const { return std::hypot(a_[0].v, a_[1].v); }

 private:
  struct Axis {
    double p, v, pp, pv, vv;
  };
  Axis a_[2];
};

double Distance(Point2 a, Point2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

struct Hypothesis {
  int lineage = 0;
  PointFilter image{{0, 0}, 1, 1};
  std::optional<PointFilter> pitch;
  int pitch_updates = 0;
  double score = 0;
  int hits = 0;
  time_ms_t time_ms = 0;      // Time of the filter state.
  time_ms_t last_hit_ms = 0;  // Time of the last detection.
  Point2 last_hit_px;
  std::optional<Point2> last_hit_m;
  Box last_box;
  double last_det_score = 0;
  // Where the detections have stayed (within static_radius_px) since when.
  Point2 anchor_px;
  time_ms_t anchor_ms = 0;
  int hit_candidate = -1;  // Candidate that updated it this frame, -1 = missed.
  // Possession: the foot point of the person holding the ball.
  std::optional<Point2> possessor_foot;
  Point2 possessor_offset;  // Ball minus foot point when possession began.
  double possessor_height_px = 0;
};

class KalmanBallTracker final : public BallTracker {
 public:
  KalmanBallTracker(const KalmanBallOptions& o, Detector* window) : o_(o), window_(window) {}

  void Reset() override {
    hyps_.clear();
    output_lineage_ = -1;
  }
  long long WindowPasses() const override { return window_passes_; }

  Result<std::optional<TrackingRow>> Update(const BallFrame& f) override {
    if (any_frame_ && f.time_ms < last_frame_ms_) {
      return InvalidArgument(
          fmt::format("ball tracker: frame time {} ms is before the previous frame's {} ms",
                      f.time_ms, last_frame_ms_));
    }
    any_frame_ = true;
    last_frame_ms_ = f.time_ms;
    std::vector<Detection> cands;
    for (size_t i = 0; i < f.balls.size(); ++i) {
      const Detection& d = f.balls[i];
      if (!std::isfinite(d.box.x_px) || !std::isfinite(d.box.y_px) || !std::isfinite(d.box.w_px) ||
          !std::isfinite(d.box.h_px) || !std::isfinite(d.score)) {
        return InvalidArgument(
            fmt::format("ball tracker: ball detection {} has a non-finite box or score", i));
      }
      if (d.score >= o_.min_score && d.box.w_px > 0 && d.box.h_px > 0) cands.push_back(d);
    }
    for (auto& h : hyps_) Predict(h, f);

    // Which candidates fit which hypothesis (squared Mahalanobis distance).
    auto gate = [&](const Hypothesis& h, const Detection& d) -> std::optional<double> {
      const Point2 c = d.box.Center();
      const Point2 pred = h.image.Position();
      const double d2 = h.image.Mahalanobis2(c, o_.image_measurement_std_px);
      bool fits = d2 <= o_.gate_chi2 || Distance(c, pred) <= o_.min_gate_px;
      if (h.possessor_foot) {
        fits = fits || Distance(c, *h.possessor_foot) <=
                           o_.possession_reach * h.possessor_height_px + o_.min_gate_px;
      }
      if (!fits) return std::nullopt;
      // No teleporting: reachable from the last detection at the speed limit.
      const double since_s = (f.time_ms - h.last_hit_ms) / 1000.0;
      if (Distance(c, h.last_hit_px) > o_.max_speed_pxps * since_s + o_.min_gate_px)
        return std::nullopt;
      if (f.homography && h.last_hit_m) {
        if (auto p = ProjectToPitch(*f.homography, {c.x, c.y})) {
          if (Distance({p->x, p->y}, *h.last_hit_m) > o_.max_speed_mps * since_s + 1.0)
            return std::nullopt;
        }
      }
      return std::min(d2, o_.gate_chi2);
    };
    auto fits_any = [&](const Hypothesis& h) {
      return std::any_of(cands.begin(), cands.end(),
                         [&](const Detection& d) { return gate(h, d).has_value(); });
    };

    // Detection window around the best confirmed hypothesis when no frame
    // detection fits it.
    if (window_ && f.image && !f.image->empty()) {
      const Hypothesis* best = BestConfirmed();
      if (best && !fits_any(*best)) {
        TL_RETURN_IF_ERROR(RunWindow(*f.image, best->image.Position(), &cands));
      }
    }

    std::vector<Hypothesis> next;
    std::vector<bool> fitted(cands.size(), false);
    for (const auto& h : hyps_) {
      Hypothesis miss = h;
      miss.hit_candidate = -1;
      miss.score = o_.score_forget * h.score - o_.miss_penalty;
      TakePossession(miss, f);
      next.push_back(std::move(miss));
      for (size_t i = 0; i < cands.size(); ++i) {
        const auto d2 = gate(h, cands[i]);
        if (!d2) continue;
        fitted[i] = true;
        Hypothesis hit = h;
        ApplyHit(hit, cands[i], static_cast<int>(i), f);
        // A "ball" that has not moved for static_after_ms is more likely a
        // fixed look-alike (a bench, a marking) than the ball in play.
        const double weight =
            f.time_ms - hit.anchor_ms > o_.static_after_ms ? o_.static_hit_weight : 1.0;
        hit.score =
            o_.score_forget * h.score + weight * (cands[i].score + 1.0 - *d2 / o_.gate_chi2);
        next.push_back(std::move(hit));
      }
    }
    for (size_t i = 0; i < cands.size(); ++i) {
      if (fitted[i]) continue;
      Hypothesis b;
      b.lineage = next_lineage_++;
      b.image = PointFilter(cands[i].box.Center(), o_.image_measurement_std_px,
                            o_.birth_velocity_std_pxps);
      b.time_ms = f.time_ms;
      b.score = cands[i].score;
      ApplyHit(b, cands[i], static_cast<int>(i), f);
      next.push_back(std::move(b));
    }
    // Drop stale hypotheses; one per candidate (the best); the best few.
    std::erase_if(next, [&](const Hypothesis& h) {
      const double since = f.time_ms - h.last_hit_ms;
      return h.possessor_foot ? since > o_.possession_max_ms : since > o_.max_lost_ms;
    });
    std::sort(next.begin(), next.end(),
              [](const Hypothesis& a, const Hypothesis& b) { return a.score > b.score; });
    std::vector<Hypothesis> kept;
    std::vector<bool> used(cands.size(), false);
    std::map<int, int> misses_per_lineage;
    for (auto& h : next) {
      if (static_cast<int>(kept.size()) >= o_.max_hypotheses) break;
      if (h.hit_candidate >= 0) {
        if (used[h.hit_candidate]) continue;
        used[h.hit_candidate] = true;
      } else if (misses_per_lineage[h.lineage]++ > 0) {
        continue;
      }
      kept.push_back(std::move(h));
    }
    hyps_ = std::move(kept);
    return Output(f);
  }

 private:
  const Hypothesis* BestConfirmed() const {
    const Hypothesis* best = nullptr;
    double best_score = -1e18;
    for (const auto& h : hyps_) {
      if (h.hits < o_.confirm_hits) continue;
      // Hysteresis: the lineage already output keeps the output on ties.
      const double s = h.score + (h.lineage == output_lineage_ ? 0.3 : 0.0);
      if (s > best_score) {
        best_score = s;
        best = &h;
      }
    }
    return best;
  }

  void Predict(Hypothesis& h, const BallFrame& f) {
    const double dt_s = (f.time_ms - h.time_ms) / 1000.0;
    if (f.image_from_previous) {
      // Image positions follow the camera: the filter, the last detection
      // (teleport gate) and the static anchor.
      const cv::Matx23d& m = *f.image_from_previous;
      auto move = [&](Point2 p) {
        return Point2{m(0, 0) * p.x + m(0, 1) * p.y + m(0, 2),
                      m(1, 0) * p.x + m(1, 1) * p.y + m(1, 2)};
      };
      h.image.Affine(m);
      h.last_hit_px = move(h.last_hit_px);
      h.anchor_px = move(h.anchor_px);
      if (h.possessor_foot) h.possessor_foot = move(*h.possessor_foot);
    }
    if (h.hit_candidate < 0 && dt_s > 0) {
      h.image.ScaleVelocity(std::exp(-dt_s / o_.friction_time_constant_s));
      if (h.pitch) h.pitch->ScaleVelocity(std::exp(-dt_s / o_.friction_time_constant_s));
    }
    if (h.image.Speed() > o_.max_speed_pxps)
      h.image.ScaleVelocity(o_.max_speed_pxps / h.image.Speed());
    h.image.Predict(dt_s, o_.image_accel_std_pxps2);
    if (h.pitch) {
      if (h.pitch->Speed() > o_.max_speed_mps)
        h.pitch->ScaleVelocity(o_.max_speed_mps / h.pitch->Speed());
      h.pitch->Predict(dt_s, o_.pitch_accel_std_mps2);
    }
    h.time_ms = f.time_ms;
    h.hit_candidate = -1;
    // Possession: follow the holder's feet; take possession when a slow ball
    // was just lost within reach of someone's feet.
    if (h.possessor_foot) {
      const Point2 prev = *h.possessor_foot;
      const Detection* holder = NearestPerson(f, prev, 0.5 * h.possessor_height_px + 400.0 * dt_s);
      if (holder) {
        const Point2 foot = holder->box.FootPoint();
        const Point2 v =
            dt_s > 0 ? Point2{(foot.x - prev.x) / dt_s, (foot.y - prev.y) / dt_s} : Point2{0, 0};
        h.possessor_foot = foot;
        h.possessor_height_px = holder->box.h_px;
        h.image.SetPosition({foot.x + h.possessor_offset.x, foot.y + h.possessor_offset.y}, v);
      } else {
        h.possessor_foot.reset();
      }
    }
  }

  // A slow ball that was not seen, within reach of someone's feet, is at
  // that person's feet.
  void TakePossession(Hypothesis& h, const BallFrame& f) const {
    if (h.possessor_foot || h.image.Speed() > o_.possession_max_pxps) return;
    const Point2 p = h.image.Position();
    const Detection* holder = nullptr;
    double best = 1e18;
    for (const auto& d : f.people) {
      const double dist = Distance(p, d.box.FootPoint());
      if (dist <= o_.possession_reach * d.box.h_px && dist < best) {
        best = dist;
        holder = &d;
      }
    }
    if (!holder) return;
    h.possessor_foot = holder->box.FootPoint();
    h.possessor_offset = {p.x - h.possessor_foot->x, p.y - h.possessor_foot->y};
    h.possessor_height_px = holder->box.h_px;
    h.image.SetPosition(p, {0, 0});
  }

  static const Detection* NearestPerson(const BallFrame& f, Point2 p, double reach) {
    const Detection* best = nullptr;
    double best_d = reach;
    for (const auto& d : f.people) {
      const double dist = Distance(p, d.box.FootPoint());
      if (dist <= best_d) {
        best_d = dist;
        best = &d;
      }
    }
    return best;
  }

  void ApplyHit(Hypothesis& h, const Detection& d, int index, const BallFrame& f) {
    const Point2 c = d.box.Center();
    if (h.hits == 0) {
      h.image = PointFilter(c, o_.image_measurement_std_px, o_.birth_velocity_std_pxps);
    } else {
      h.image.Update(c, o_.image_measurement_std_px);
    }
    h.possessor_foot.reset();
    h.hit_candidate = index;
    if (h.hits == 0 || Distance(c, h.anchor_px) > o_.static_radius_px) {
      h.anchor_px = c;
      h.anchor_ms = f.time_ms;
    }
    h.hits += 1;
    h.last_hit_ms = f.time_ms;
    h.last_hit_px = c;
    h.last_box = d.box;
    h.last_det_score = d.score;
    h.last_hit_m.reset();
    if (f.homography) {
      if (auto p = ProjectToPitch(*f.homography, {c.x, c.y})) {
        const Point2 m{p->x, p->y};
        h.last_hit_m = m;
        if (!h.pitch) {
          h.pitch = PointFilter(m, o_.pitch_measurement_std_m, o_.max_speed_mps / 3);
          h.pitch_updates = 1;
        } else {
          h.pitch->Update(m, o_.pitch_measurement_std_m);
          ++h.pitch_updates;
        }
      }
    } else {
      h.pitch.reset();
      h.pitch_updates = 0;
    }
  }

  Status RunWindow(const cv::Mat& image, Point2 centre, std::vector<Detection>* cands) {
    const int w = std::min(o_.window_width_px, image.cols),
              hgt = std::min(o_.window_height_px, image.rows);
    const int x0 = std::clamp(static_cast<int>(std::lround(centre.x - w / 2.0)), 0, image.cols - w);
    const int y0 =
        std::clamp(static_cast<int>(std::lround(centre.y - hgt / 2.0)), 0, image.rows - hgt);
    const cv::Mat crop = image(cv::Rect(x0, y0, w, hgt));
    auto dets = window_->Detect(crop);
    if (!dets) return std::unexpected(dets.error().WithContext("ball detection window"));
    ++window_passes_;
    for (auto d : *dets) {
      if (d.role != Role::kBall) continue;
      d.box.x_px += x0;
      d.box.y_px += y0;
      const Point2 c = d.box.Center();
      const bool dup = std::any_of(cands->begin(), cands->end(), [&](const Detection& e) {
        return Distance(e.box.Center(), c) < 4.0;
      });
      if (!dup && d.score >= o_.min_score) cands->push_back(d);
    }
    return OkStatus();
  }

  std::optional<TrackingRow> Output(const BallFrame& f) {
    const Hypothesis* best = BestConfirmed();
    if (!best) return std::nullopt;
    const double since = f.time_ms - best->last_hit_ms;
    const bool hit = best->hit_candidate >= 0;
    if (!hit && !best->possessor_foot && since > o_.max_predict_ms) return std::nullopt;
    if (best->lineage != output_lineage_) {
      output_lineage_ = best->lineage;
      if (!ids_.contains(best->lineage)) ids_[best->lineage] = next_id_++;
    }
    TrackingRow row;
    row.frame = f.frame;
    row.time_ms = f.time_ms;
    row.track_id = ids_[best->lineage];
    row.role = Role::kBall;
    const Point2 c = hit ? best->last_box.Center() : best->image.Position();
    row.box =
        hit ? best->last_box : Box::FromCenter(c.x, c.y, best->last_box.w_px, best->last_box.h_px);
    row.foot_px = c;
    row.visible = hit;
    row.confidence =
        hit ? best->last_det_score
            : best->last_det_score * std::exp(-since / std::max(o_.max_predict_ms, 1.0));
    if (f.homography) {
      if (auto p = ProjectToPitch(*f.homography, {c.x, c.y})) {
        row.x_m = p->x;
        row.y_m = p->y;
      }
    }
    if (best->pitch && best->pitch_updates >= 2) row.speed_mps = best->pitch->Speed();
    return row;
  }

  void SaveState(StateWriter& out) const override {
    out.Section("kalman_ball_tracker");
    out.PodVector(hyps_);
    out.Pod(next_lineage_);
    out.Pod(output_lineage_);
    out.PodMap(ids_);
    out.Pod(next_id_);
    out.Pod(window_passes_);
    out.Pod(any_frame_);
    out.Pod(last_frame_ms_);
  }
  Status LoadState(StateReader& in) override {
    in.Section("kalman_ball_tracker");
    in.PodVector(&hyps_);
    in.Pod(&next_lineage_);
    in.Pod(&output_lineage_);
    in.PodMap(&ids_);
    in.Pod(&next_id_);
    in.Pod(&window_passes_);
    in.Pod(&any_frame_);
    in.Pod(&last_frame_ms_);
    return in.status();
  }

  KalmanBallOptions o_;
  Detector* window_ = nullptr;
  std::vector<Hypothesis> hyps_;
  int next_lineage_ = 0;
  int output_lineage_ = -1;
  std::map<int, track_id_t> ids_;
  track_id_t next_id_ = kFirstBallTrackId;
  long long window_passes_ = 0;
  bool any_frame_ = false;
  time_ms_t last_frame_ms_ = 0;
};

}  // namespace

Status KalmanBallOptions::Validate() const {
  TL_RETURN_IF_ERROR(CheckRange("image_accel_std_pxps2", image_accel_std_pxps2, 1e-6, 1e9));
  TL_RETURN_IF_ERROR(CheckRange("image_measurement_std_px", image_measurement_std_px, 1e-6, 1e6));
  TL_RETURN_IF_ERROR(CheckRange("birth_velocity_std_pxps", birth_velocity_std_pxps, 1e-6, 1e7));
  TL_RETURN_IF_ERROR(CheckRange("pitch_accel_std_mps2", pitch_accel_std_mps2, 1e-6, 1e6));
  TL_RETURN_IF_ERROR(CheckRange("pitch_measurement_std_m", pitch_measurement_std_m, 1e-6, 1e3));
  TL_RETURN_IF_ERROR(CheckRange("gate_chi2", gate_chi2, 1e-6, 1e6));
  TL_RETURN_IF_ERROR(CheckRange("min_gate_px", min_gate_px, 0, 1e6));
  TL_RETURN_IF_ERROR(CheckRange("max_speed_mps", max_speed_mps, 1e-6, 1e4));
  TL_RETURN_IF_ERROR(CheckRange("max_speed_pxps", max_speed_pxps, 1e-6, 1e7));
  TL_RETURN_IF_ERROR(CheckRange("min_score", min_score, 0, 1));
  TL_RETURN_IF_ERROR(CheckRange("max_hypotheses", max_hypotheses, 1, 1000));
  TL_RETURN_IF_ERROR(CheckRange("confirm_hits", confirm_hits, 1, 1000));
  TL_RETURN_IF_ERROR(CheckRange("score_forget", score_forget, 0, 1));
  TL_RETURN_IF_ERROR(CheckRange("miss_penalty", miss_penalty, 0, 1e3));
  TL_RETURN_IF_ERROR(CheckRange("max_predict_ms", max_predict_ms, 0, 1e7));
  TL_RETURN_IF_ERROR(CheckRange("max_lost_ms", max_lost_ms, 0, 1e7));
  if (max_predict_ms > max_lost_ms) {
    return InvalidArgument(fmt::format(
        "kalman ball tracker option max_predict_ms = {}: must not exceed max_lost_ms = {}",
        max_predict_ms, max_lost_ms));
  }
  TL_RETURN_IF_ERROR(CheckRange("friction_time_constant_s", friction_time_constant_s, 1e-6, 1e6));
  TL_RETURN_IF_ERROR(CheckRange("static_radius_px", static_radius_px, 0, 1e6));
  TL_RETURN_IF_ERROR(CheckRange("static_after_ms", static_after_ms, 0, 1e9));
  TL_RETURN_IF_ERROR(CheckRange("static_hit_weight", static_hit_weight, 0, 1));
  TL_RETURN_IF_ERROR(CheckRange("possession_reach", possession_reach, 0, 100));
  TL_RETURN_IF_ERROR(CheckRange("possession_max_pxps", possession_max_pxps, 0, 1e7));
  TL_RETURN_IF_ERROR(CheckRange("possession_max_ms", possession_max_ms, 0, 1e7));
  TL_RETURN_IF_ERROR(CheckRange("window_width_px", window_width_px, 32, 8192));
  TL_RETURN_IF_ERROR(CheckRange("window_height_px", window_height_px, 32, 8192));
  if (window_width_px % 32 != 0 || window_height_px % 32 != 0) {
    return InvalidArgument(
        fmt::format("kalman ball tracker option window size {}x{}: must be multiples of 32",
                    window_width_px, window_height_px));
  }
  return OkStatus();
}

std::unique_ptr<BallTracker> MakeKalmanBallTracker(const KalmanBallOptions& options,
                                                   Detector* window_detector) {
  return std::make_unique<KalmanBallTracker>(options, window_detector);
}

}  // namespace touchline
