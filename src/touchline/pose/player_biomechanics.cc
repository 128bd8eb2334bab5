#include "touchline/pose/player_biomechanics.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace touchline {

Status BiomechanicsRunOptions::Validate() const {
  auto window = [](const std::optional<std::pair<double, double>>& w, const char* name) -> Status {
    if (w && !(w->first >= 0 && w->second > w->first)) {
      return InvalidArgument(fmt::format("fatigue {} window {}:{} s must satisfy 0 <= start < end",
                                         name, w->first, w->second));
    }
    return OkStatus();
  };
  TL_RETURN_IF_ERROR(window(fatigue.early_s, "early"));
  TL_RETURN_IF_ERROR(window(fatigue.late_s, "late"));
  if (fatigue.min_seconds < 1) return InvalidArgument("fatigue min_seconds must be >= 1");
  if (!(arm_swing_window_ms >= 200)) return InvalidArgument("arm_swing_window_ms must be >= 200");
  if (!(stride_min_run_ms >= 500)) return InvalidArgument("stride_min_run_ms must be >= 500");
  if (!(max_gap_ms > 0)) return InvalidArgument("max_gap_ms must be > 0");
  if (!(pitch_length_m > 0 && pitch_width_m > 0))
    return InvalidArgument("pitch size must be positive");
  if (!(kicks.min_speed_gain_mps > 0 && kicks.min_speed_after_mps > 0 &&
        kicks.max_ankle_distance > 0)) {
    return InvalidArgument("kick thresholds must be positive");
  }
  return OkStatus();
}

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

std::optional<double> Median(std::vector<double> v) {
  if (v.empty()) return std::nullopt;
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(mid), v.end());
  double m = v[mid];
  if (v.size() % 2 == 0)
    m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + static_cast<long>(mid)));
  return m;
}

std::optional<double> KneeMean(const PoseAngles& a) {
  double sum = 0;
  int n = 0;
  for (const auto& m : {a.knee_flexion_left_deg, a.knee_flexion_right_deg}) {
    if (m) {
      sum += m->value;
      ++n;
    }
  }
  if (n == 0) return std::nullopt;
  return sum / n;
}

// d(value)/dt at i by central (or one-sided) differences within max_gap.
template <typename Get>
std::optional<double> Derivative(const std::vector<BiomechanicsSample>& s, size_t begin, size_t end,
                                 size_t i, double max_gap_ms, Get get) {
  const auto here = get(s[i]);
  if (!here) return std::nullopt;
  std::optional<std::pair<double, double>> prev, next;
  if (i > begin && s[i].time_ms - s[i - 1].time_ms <= max_gap_ms) {
    if (auto v = get(s[i - 1])) prev = {s[i - 1].time_ms, *v};
  }
  if (i + 1 < end && s[i + 1].time_ms - s[i].time_ms <= max_gap_ms) {
    if (auto v = get(s[i + 1])) next = {s[i + 1].time_ms, *v};
  }
  if (prev && next) return 1000.0 * (next->second - prev->second) / (next->first - prev->first);
  if (next) return 1000.0 * (next->second - *here) / (next->first - s[i].time_ms);
  if (prev) return 1000.0 * (*here - prev->second) / (s[i].time_ms - prev->first);
  return std::nullopt;
}

std::optional<FatigueIndex> Fatigue(const std::vector<BiomechanicsSample>& s, size_t begin,
                                    size_t end, std::pair<double, double> early,
                                    std::pair<double, double> late, int min_seconds,
                                    std::string* note) {
  // Per-second means: neighbouring frames are not independent samples.
  auto seconds = [&](std::pair<double, double> w) {
    std::map<long long, std::pair<double, int>> by_second;
    for (size_t i = begin; i < end; ++i) {
      const double t = s[i].time_ms / 1000.0;
      if (!s[i].reliable || !s[i].angles.trunk_lean_deg || t < w.first || t >= w.second) continue;
      auto& acc = by_second[static_cast<long long>(std::floor(t))];
      acc.first += s[i].angles.trunk_lean_deg->value;
      ++acc.second;
    }
    std::vector<double> means;
    for (const auto& [sec, acc] : by_second) means.push_back(acc.first / acc.second);
    return means;
  };
  const auto e = seconds(early), l = seconds(late);
  if (static_cast<int>(e.size()) < min_seconds || static_cast<int>(l.size()) < min_seconds) {
    *note = fmt::format("too few seconds with a reliable trunk lean (early {}, late {}, need {})",
                        e.size(), l.size(), min_seconds);
    return std::nullopt;
  }
  auto mean_se = [](const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m += x;
    m /= v.size();
    double var = 0;
    for (double x : v) var += (x - m) * (x - m);
    var /= std::max<size_t>(1, v.size() - 1);
    return std::pair{m, std::sqrt(var / v.size())};
  };
  const auto [me, se_e] = mean_se(e);
  const auto [ml, se_l] = mean_se(l);
  if (!(me > 0.5)) {
    *note = fmt::format("early trunk lean {:.2f} deg is too close to 0 for a ratio", me);
    return std::nullopt;
  }
  FatigueIndex f;
  f.value = ml / me;
  f.standard_error =
      f.value * std::sqrt(std::pow(se_l / std::max(ml, 1e-9), 2) + std::pow(se_e / me, 2));
  f.early_trunk_lean_deg = me;
  f.late_trunk_lean_deg = ml;
  f.early_seconds = static_cast<int>(e.size());
  f.late_seconds = static_cast<int>(l.size());
  return f;
}

struct BallSample {
  frame_index_t frame;
  time_ms_t time_ms;
  Point2 px;
  std::optional<Point2> m;
};

// Median ball speed over samples whose time lies in [t_i + from_ms, t_i +
// to_ms]; `b` is sorted by time, so only the neighbourhood of i is visited
// (a match has ~10^5 ball samples).
double MedianSpeed(const std::vector<BallSample>& b, const std::vector<double>& speed, size_t i,
                   double from_ms, double to_ms) {
  std::vector<double> v;
  auto take = [&](size_t j) {
    const double dt = b[j].time_ms - b[i].time_ms;
    if (dt >= from_ms && dt <= to_ms && std::isfinite(speed[j])) v.push_back(speed[j]);
  };
  for (size_t j = i + 1; j-- > 0 && b[j].time_ms - b[i].time_ms >= from_ms;) take(j);
  for (size_t j = i + 1; j < b.size() && b[j].time_ms - b[i].time_ms <= to_ms; ++j) take(j);
  return Median(v).value_or(NAN);
}

}  // namespace

std::optional<double> StrideFrequencyHz(const std::vector<double>& t,
                                        const std::vector<double>& sep, double hysteresis) {
  if (t.size() < 3 || t.size() != sep.size()) return std::nullopt;
  double mean = 0;
  for (double v : sep) mean += v;
  mean /= sep.size();
  int state = 0, crossings = 0;
  double first_ms = NAN, last_ms = NAN;
  for (size_t i = 0; i < sep.size(); ++i) {
    const double v = sep[i] - mean;
    const int now = v > hysteresis ? 1 : (v < -hysteresis ? -1 : 0);
    if (now == 0) continue;
    if (state != 0 && now != state) {
      ++crossings;
      if (std::isnan(first_ms)) first_ms = t[i];
      last_ms = t[i];
    }
    state = now;
  }
  if (crossings < 2 || !(last_ms > first_ms)) return std::nullopt;
  // Crossings - 1 steps lie between the first and the last crossing.
  const double steps_per_s = (crossings - 1) / ((last_ms - first_ms) / 1000.0);
  return steps_per_s / 2.0;
}

Result<BiomechanicsReport> AnalyzeBiomechanics(
    const std::vector<PoseKeypoints>& poses_in, const std::vector<TrackingRow>& rows,
    const std::map<frame_index_t, Homography>& homographies, const BiomechanicsRunOptions& o) {
  TL_RETURN_IF_ERROR(o.Validate());
  BiomechanicsReport report;
  std::map<std::pair<frame_index_t, track_id_t>, const TrackingRow*> row_of;
  double t_min = INFINITY, t_max = -INFINITY;
  for (const auto& r : rows) {
    row_of[{r.frame, r.track_id}] = &r;
    t_min = std::min(t_min, r.time_ms);
    t_max = std::max(t_max, r.time_ms);
  }
  std::vector<const PoseKeypoints*> poses;
  for (const auto& p : poses_in) {
    poses.push_back(&p);
    t_min = std::min(t_min, p.time_ms);
    t_max = std::max(t_max, p.time_ms);
  }
  std::sort(poses.begin(), poses.end(), [](const PoseKeypoints* a, const PoseKeypoints* b) {
    return std::tie(a->track_id, a->time_ms) < std::tie(b->track_id, b->time_ms);
  });
  // Samples.
  for (const PoseKeypoints* p : poses) {
    BiomechanicsSample s;
    s.frame = p->frame;
    s.time_ms = p->time_ms;
    s.track_id = p->track_id;
    s.reliable = p->reliable;
    if (auto it = row_of.find({p->frame, p->track_id}); it != row_of.end()) {
      s.role = it->second->role;
      s.team = it->second->team;
    }
    s.angles = ComputePoseAngles(*p, o.angles);
    if (auto h = homographies.find(p->frame); h != homographies.end()) {
      s.body_facing = BodyFacingOnPitch(*p, s.angles, h->second);
      s.head_facing = HeadFacingOnPitch(*p, h->second, o.angles);
    }
    report.samples.push_back(std::move(s));
  }
  auto& S = report.samples;
  // Per-track ranges.
  const double duration_s = std::isfinite(t_min) ? (t_max - t_min) / 1000.0 : 0.0;
  const auto early =
      o.fatigue.early_s.value_or(std::pair{t_min / 1000.0, t_min / 1000.0 + duration_s / 6.0});
  const auto late = o.fatigue.late_s.value_or(
      std::pair{t_max / 1000.0 - duration_s / 6.0, t_max / 1000.0 + 1e-3});
  for (size_t begin = 0; begin < S.size();) {
    size_t end = begin;
    while (end < S.size() && S[end].track_id == S[begin].track_id) ++end;
    for (size_t i = begin; i < end; ++i) {
      S[i].knee_velocity_left_dps =
          Derivative(S, begin, end, i, o.max_gap_ms, [](const BiomechanicsSample& x) {
            return x.angles.knee_flexion_left_deg
                       ? std::optional(x.angles.knee_flexion_left_deg->value)
                       : std::nullopt;
          });
      S[i].knee_velocity_right_dps =
          Derivative(S, begin, end, i, o.max_gap_ms, [](const BiomechanicsSample& x) {
            return x.angles.knee_flexion_right_deg
                       ? std::optional(x.angles.knee_flexion_right_deg->value)
                       : std::nullopt;
          });
    }
    PlayerBiomechanics pb;
    pb.track_id = S[begin].track_id;
    pb.samples = static_cast<int>(end - begin);
    std::map<Role, int> roles;
    std::map<std::string, int> teams;
    std::vector<double> trunk, knee;
    for (size_t i = begin; i < end; ++i) {
      ++roles[S[i].role];
      ++teams[S[i].team];
      if (!S[i].reliable) continue;
      ++pb.reliable_samples;
      if (S[i].angles.trunk_lean_deg) trunk.push_back(S[i].angles.trunk_lean_deg->value);
      if (auto k = KneeMean(S[i].angles)) knee.push_back(*k);
    }
    pb.role = std::max_element(roles.begin(), roles.end(), [](auto& a, auto& b) {
                return a.second < b.second;
              })->first;
    pb.team = std::max_element(teams.begin(), teams.end(), [](auto& a, auto& b) {
                return a.second < b.second;
              })->first;
    pb.trunk_lean_deg = Median(trunk);
    pb.knee_flexion_deg = Median(knee);
    // Arm swing: half the range of each arm's angle per window, both arms
    // averaged, median over windows with enough samples.
    std::vector<double> swings;
    for (size_t i = begin; i < end;) {
      const double w0 = S[i].time_ms;
      std::array<std::pair<double, double>, 2> range{
          {{INFINITY, -INFINITY}, {INFINITY, -INFINITY}}};
      std::array<int, 2> n{0, 0};
      size_t j = i;
      for (; j < end && S[j].time_ms < w0 + o.arm_swing_window_ms; ++j) {
        if (!S[j].reliable) continue;
        const std::array<std::optional<Measure>, 2> arms{S[j].angles.arm_angle_left_deg,
                                                         S[j].angles.arm_angle_right_deg};
        for (int a = 0; a < 2; ++a) {
          if (!arms[a]) continue;
          range[a].first = std::min(range[a].first, arms[a]->value);
          range[a].second = std::max(range[a].second, arms[a]->value);
          ++n[a];
        }
      }
      double sum = 0;
      int k = 0;
      for (int a = 0; a < 2; ++a) {
        if (n[a] >= 5) {
          sum += 0.5 * (range[a].second - range[a].first);
          ++k;
        }
      }
      if (k > 0) swings.push_back(sum / k);
      i = j;
    }
    pb.arm_swing_amplitude_deg = Median(swings);
    // Stride frequency over runs of reliable ankles, along the direction of
    // travel on screen.
    std::vector<double> strides;
    for (size_t i = begin; i < end;) {
      size_t j = i;
      while (j < end && S[j].reliable && S[j].angles.ankle_separation &&
             (j == i || S[j].time_ms - S[j - 1].time_ms <= o.max_gap_ms)) {
        ++j;
      }
      if (j > i + 2 && S[j - 1].time_ms - S[i].time_ms >= o.stride_min_run_ms) {
        const PoseKeypoints& first = *poses[i];
        const PoseKeypoints& last = *poses[j - 1];
        const Point2 a = first.box.FootPoint(), b = last.box.FootPoint();
        Point2 travel{b.x - a.x, b.y - a.y};
        const double len = std::hypot(travel.x, travel.y);
        const double secs = (last.time_ms - first.time_ms) / 1000.0;
        // Moving at least a third of a body height per second on screen.
        if (len > 0 && len / std::max(1.0, first.box.h_px) / secs > 0.33) {
          std::vector<double> t, sep;
          for (size_t k = i; k < j; ++k) {
            t.push_back(S[k].time_ms);
            const Point2 d = *S[k].angles.ankle_separation;
            sep.push_back((d.x * travel.x + d.y * travel.y) / len);
          }
          if (auto f = StrideFrequencyHz(t, sep)) strides.push_back(*f);
        }
      }
      i = std::max(j, i + 1);
    }
    pb.stride_frequency_hz = Median(strides);
    pb.fatigue = Fatigue(S, begin, end, early, late, o.fatigue.min_seconds, &pb.fatigue_note);
    report.players.push_back(std::move(pb));
    begin = end;
  }

  // Kicks: ball-speed rises near an ankle.
  std::map<track_id_t, std::vector<BallSample>> balls;
  std::map<frame_index_t, std::vector<size_t>> poses_of_frame;
  for (size_t i = 0; i < poses.size(); ++i) poses_of_frame[poses[i]->frame].push_back(i);
  std::map<track_id_t, std::vector<const TrackingRow*>> track_rows;
  for (const auto& r : rows) {
    if (r.role == Role::kBall) {
      if (!r.visible && !r.interpolated) continue;
      std::optional<Point2> m;
      if (r.x_m && r.y_m) m = Point2{*r.x_m, *r.y_m};
      balls[r.track_id].push_back({r.frame, r.time_ms, r.foot_px, m});
    } else {
      track_rows[r.track_id].push_back(&r);
    }
  }
  for (auto& [id, v] : track_rows) {
    std::sort(v.begin(), v.end(), [](auto* a, auto* b) { return a->time_ms < b->time_ms; });
  }
  auto pitch_at = [&](track_id_t id, double t_ms) -> std::optional<Point2> {
    auto it = track_rows.find(id);
    if (it == track_rows.end()) return std::nullopt;
    const TrackingRow* best = nullptr;
    for (const TrackingRow* r : it->second) {
      if (r->x_m && r->y_m && std::abs(r->time_ms - t_ms) <= 60 &&
          (!best || std::abs(r->time_ms - t_ms) < std::abs(best->time_ms - t_ms))) {
        best = r;
      }
    }
    if (!best) return std::nullopt;
    return Point2{*best->x_m, *best->y_m};
  };
  auto sample_of = [&](size_t pose_index) -> const BiomechanicsSample& { return S[pose_index]; };
  for (auto& [ball_id, b] : balls) {
    std::sort(b.begin(), b.end(),
              [](const BallSample& x, const BallSample& y) { return x.time_ms < y.time_ms; });
    std::vector<double> speed(b.size(), NAN);
    for (size_t i = 1; i < b.size(); ++i) {
      const double dt = (b[i].time_ms - b[i - 1].time_ms) / 1000.0;
      if (b[i].m && b[i - 1].m && dt > 0 && dt <= 0.2) {
        speed[i] = std::hypot(b[i].m->x - b[i - 1].m->x, b[i].m->y - b[i - 1].m->y) / dt;
      }
    }
    std::vector<KickAnalysis> found;
    for (size_t i = 0; i < b.size(); ++i) {
      const double before = MedianSpeed(b, speed, i, -200, -1e-6);
      const double after = MedianSpeed(b, speed, i, 1e-6, 200);
      if (!(after - before >= o.kicks.min_speed_gain_mps && after >= o.kicks.min_speed_after_mps))
        continue;
      // The kicker: the pose of this frame with an ankle nearest the ball.
      auto pf = poses_of_frame.find(b[i].frame);
      if (pf == poses_of_frame.end()) continue;
      std::optional<size_t> best;
      double best_d = INFINITY;
      int best_leg = 0;
      for (size_t pi : pf->second) {
        const PoseKeypoints& p = *poses[pi];
        for (int leg = 0; leg < 2; ++leg) {
          const Keypoint& a = p[leg == 0 ? CocoKeypoint::kLeftAnkle : CocoKeypoint::kRightAnkle];
          if (a.score < o.angles.min_keypoint_score) continue;
          const double d =
              std::hypot(a.x_px - b[i].px.x, a.y_px - b[i].px.y) / std::max(1.0, p.box.h_px);
          if (d < best_d) {
            best_d = d;
            best = pi;
            best_leg = leg;
          }
        }
      }
      if (!best || best_d > o.kicks.max_ankle_distance) continue;
      const PoseKeypoints& p = *poses[*best];
      const BiomechanicsSample& s = sample_of(*best);
      KickAnalysis k;
      k.frame = b[i].frame;
      k.time_ms = b[i].time_ms;
      k.track_id = p.track_id;
      k.kicking_leg = best_leg == 0 ? "left" : "right";
      k.ball_speed_before_mps = before;
      k.ball_speed_after_mps = after;
      const Keypoint& plant =
          p[best_leg == 0 ? CocoKeypoint::kRightAnkle : CocoKeypoint::kLeftAnkle];
      k.plant_foot_distance_body_heights =
          std::hypot(plant.x_px - b[i].px.x, plant.y_px - b[i].px.y) / std::max(1.0, p.box.h_px);
      auto h = homographies.find(b[i].frame);
      if (h != homographies.end() && plant.score >= o.angles.min_keypoint_score) {
        const auto pm = ProjectToPitch(h->second, {plant.x_px, plant.y_px});
        const auto bm = ProjectToPitch(h->second, {b[i].px.x, b[i].px.y});
        if (pm && bm) k.plant_foot_distance_m = std::hypot(pm->x - bm->x, pm->y - bm->y);
      }
      const auto& knee =
          best_leg == 0 ? s.angles.knee_flexion_left_deg : s.angles.knee_flexion_right_deg;
      if (knee) k.knee_flexion_deg = knee->value;
      k.knee_velocity_dps = best_leg == 0 ? s.knee_velocity_left_dps : s.knee_velocity_right_dps;
      // Ball direction after the kick and the kicker's run-up.
      std::optional<Point2> ball_dir;
      if (b[i].m) {
        for (size_t j = i + 1; j < b.size() && b[j].time_ms - b[i].time_ms <= 400; ++j) {
          if (b[j].m) ball_dir = Point2{b[j].m->x - b[i].m->x, b[j].m->y - b[i].m->y};
        }
      }
      const auto now_m = pitch_at(p.track_id, k.time_ms),
                 then_m = pitch_at(p.track_id, k.time_ms - 500);
      if (ball_dir && now_m && then_m) {
        const Point2 run{now_m->x - then_m->x, now_m->y - then_m->y};
        const double nr = std::hypot(run.x, run.y), nb = std::hypot(ball_dir->x, ball_dir->y);
        if (nr > 0.3 && nb > 0) {
          const double c =
              std::clamp((run.x * ball_dir->x + run.y * ball_dir->y) / (nr * nb), -1.0, 1.0);
          k.approach_angle_deg = std::acos(c) * kDeg;
        }
      }
      if (ball_dir && b[i].m && std::abs(ball_dir->x) > 1e-6) {
        const double goal_x = ball_dir->x > 0 ? o.pitch_length_m : 0.0;
        const double t = (goal_x - b[i].m->x) / ball_dir->x;
        const double y = b[i].m->y + t * ball_dir->y;
        k.towards_goal =
            t > 0 && std::abs(y - 0.5 * o.pitch_width_m) <= o.kicks.goal_half_width_margin_m;
        if (k.towards_goal) {
          // The goalkeeper nearest that goal, in the 0.5 s before the kick.
          const Point2 goal{goal_x, 0.5 * o.pitch_width_m};
          std::optional<track_id_t> keeper;
          double keeper_d = INFINITY;
          for (const auto& [id, tr] : track_rows) {
            if (tr.empty() || tr.front()->role != Role::kGoalkeeper) continue;
            if (auto m = pitch_at(id, k.time_ms)) {
              const double d = std::hypot(m->x - goal.x, m->y - goal.y);
              if (d < keeper_d) {
                keeper_d = d;
                keeper = id;
              }
            }
          }
          if (keeper) {
            GoalkeeperSetPosition g;
            g.track_id = *keeper;
            std::vector<double> knees, hands;
            for (size_t pi = 0; pi < poses.size(); ++pi) {
              const PoseKeypoints& gp = *poses[pi];
              if (gp.track_id != *keeper || gp.time_ms > k.time_ms || gp.time_ms < k.time_ms - 500)
                continue;
              ++g.frames;
              if (auto kn = KneeMean(S[pi].angles)) knees.push_back(*kn);
              const Keypoint &lw = gp[CocoKeypoint::kLeftWrist],
                             &rw = gp[CocoKeypoint::kRightWrist];
              const Keypoint &la = gp[CocoKeypoint::kLeftAnkle],
                             &ra = gp[CocoKeypoint::kRightAnkle];
              const double m = o.angles.min_keypoint_score;
              if (lw.score >= m && rw.score >= m && la.score >= m && ra.score >= m &&
                  gp.box.h_px > 0) {
                hands.push_back((0.5 * (la.y_px + ra.y_px) - 0.5 * (lw.y_px + rw.y_px)) /
                                gp.box.h_px);
              }
            }
            g.knee_flexion_deg = Median(knees);
            g.hand_height = Median(hands);
            k.goalkeeper = g;
          }
        }
      }
      if (!found.empty() && k.time_ms - found.back().time_ms < o.kicks.min_separation_ms) {
        if (k.ball_speed_after_mps - k.ball_speed_before_mps >
            found.back().ball_speed_after_mps - found.back().ball_speed_before_mps) {
          found.back() = k;
        }
        continue;
      }
      found.push_back(k);
    }
    report.kicks.insert(report.kicks.end(), found.begin(), found.end());
  }
  std::sort(report.kicks.begin(), report.kicks.end(),
            [](const KickAnalysis& a, const KickAnalysis& b) { return a.time_ms < b.time_ms; });
  return report;
}

namespace {
std::string Opt(const std::optional<double>& v, int decimals) {
  return v && std::isfinite(*v) ? fmt::format("{:.{}f}", *v, decimals) : "";
}
}  // namespace

std::string FormatBiomechanicsCsvHeader() {
  return "frame,time_ms,track_id,role,team,reliable,body_facing_deg,body_facing_confidence,head_"
         "facing_deg,"
         "head_facing_confidence,shoulder_line_deg,shoulder_line_confidence,trunk_lean_deg,trunk_"
         "lean_confidence,"
         "knee_flexion_left_deg,knee_flexion_left_confidence,knee_flexion_right_deg,knee_flexion_"
         "right_confidence,"
         "knee_velocity_left_dps,knee_velocity_right_dps,arm_angle_left_deg,arm_angle_left_"
         "confidence,"
         "arm_angle_right_deg,arm_angle_right_confidence,ankle_separation_x,ankle_separation_y,"
         "ankle_separation_confidence\n";
}

std::string FormatBiomechanicsCsvRow(const BiomechanicsSample& s) {
  const auto& a = s.angles;
  auto heading = [](const std::optional<PitchHeading>& h) {
    return h ? fmt::format("{:.1f},{:.3f}", h->heading_deg, h->confidence) : std::string(",");
  };
  auto measure = [](const std::optional<Measure>& m) {
    return m ? fmt::format("{:.1f},{:.3f}", m->value, m->confidence) : std::string(",");
  };
  const std::string ankles = a.ankle_separation
                                 ? fmt::format("{:.4f},{:.4f},{:.3f}", a.ankle_separation->x,
                                               a.ankle_separation->y, a.ankle_confidence)
                                 : std::string(",,");
  return fmt::format("{},{:.3f},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", s.frame, s.time_ms,
                     s.track_id, ToString(s.role), s.team, s.reliable ? 1 : 0,
                     heading(s.body_facing), heading(s.head_facing), measure(a.shoulder_line_deg),
                     measure(a.trunk_lean_deg), measure(a.knee_flexion_left_deg),
                     measure(a.knee_flexion_right_deg), Opt(s.knee_velocity_left_dps, 1),
                     Opt(s.knee_velocity_right_dps, 1), measure(a.arm_angle_left_deg),
                     measure(a.arm_angle_right_deg), ankles);
}

}  // namespace touchline
