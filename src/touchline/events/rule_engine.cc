#include "touchline/events/rule_engine.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>

namespace touchline::events {
namespace {

// IFAB Law 1: the goal is 7.32 m wide.
constexpr double kGoalHalfWidthM = 3.66;
constexpr double kPenaltyAreaDepthM = 16.5;
constexpr double kPenaltyAreaHalfWidthM = 20.16;
// A fast ball that vanishes is judged where it was heading this much later (s).
constexpr double kLookAheadS = 0.1;

struct Vec {
  double x = 0, y = 0;
};
double Norm(Vec v) { return std::hypot(v.x, v.y); }

enum class DeadReason { kPeriodStart, kOutTouchline, kOutGoalLine, kGoal, kStoppage };

// One dead-ball interval: from the first dead frame to the frame of the
// touch that restarts play (or the end of the data).
struct DeadBall {
  size_t first = 0;    // First frame index that is dead.
  size_t restart = 0;  // Frame index of the restart touch (frames.size() if none).
  DeadReason reason = DeadReason::kStoppage;
  Vec where;          // Where the ball left the pitch (or was last seen).
  double time_s = 0;  // When it left.
  long long frame = 0;
  double goal_x = 0;  // kOutGoalLine / kGoal: which goal line.
};

struct Segment {
  int player = -1;
  size_t first = 0, last = 0;  // Frame indices, inclusive.
  double confidence = 1;
};

class Engine {
 public:
  Engine(const TrackingData& data, const RuleEngineOptions& options, const KickClassifier* shots)
      : d_(data), o_(options), shots_(shots), n_(data.frames.size()) {}

  RuleEngineSummary Run() {
    summary_.frames = static_cast<int>(n_);
    SmoothBall();
    FindControllers();
    FindDeadBalls();
    BuildSegments();
    Emit();
    Finish();
    return std::move(summary_);
  }

 private:
  const TrackingFrame& F(size_t i) const { return d_.frames[i]; }
  double T(size_t i) const { return d_.frames[i].time_s; }
  const PlayerInfo& Info(int player) const { return d_.players[static_cast<size_t>(player)]; }
  double L() const { return d_.pitch_length_m; }
  double W() const { return d_.pitch_width_m; }

  std::optional<Vec> Ball(size_t i) const {
    if (!F(i).ball) return std::nullopt;
    return Vec{F(i).ball->x_m, F(i).ball->y_m};
  }

  // Ball velocity from the first to the last ball sighting within [t0, t1].
  std::optional<Vec> Velocity(size_t i, double t0, double t1) const {
    size_t a = i, b = i;
    while (a > 0 && T(a - 1) >= t0) --a;
    while (b + 1 < n_ && T(b + 1) <= t1) ++b;
    while (a < b && !F(a).ball) ++a;
    while (b > a && !F(b).ball) --b;
    if (a >= b || !F(a).ball || !F(b).ball) return std::nullopt;
    const double dt = T(b) - T(a);
    if (dt <= 0) return std::nullopt;
    return Vec{(F(b).ball->x_m - F(a).ball->x_m) / dt, (F(b).ball->y_m - F(a).ball->y_m) / dt};
  }

  void SmoothBall() {
    velocity_.assign(n_, std::nullopt);
    const double h = o_.ball_smoothing_s;
    for (size_t i = 0; i < n_; ++i) {
      if (!F(i).ball) continue;
      ++summary_.frames_with_ball;
      velocity_[i] = Velocity(i, T(i) - h, T(i) + h);
    }
  }

  const PlayerState* State(size_t i, int player) const {
    for (const auto& s : F(i).players)
      if (s.player == player) return &s;
    return nullptr;
  }

  // The ball's offset from the player's feet in the image, in metres at the
  // player's distance (RuleEngineOptions::image_control), when both were seen.
  std::optional<Vec> ImageOffset(size_t i, const PlayerState& s) const {
    const auto& ball = F(i).ball;
    if (!o_.image_control || !ball || !ball->image || !s.image || !(s.image->height_px > 0))
      return std::nullopt;
    const double k = o_.person_height_m / s.image->height_px;
    return Vec{(ball->image->x_px - s.image->x_px) * k, (ball->image->y_px - s.image->y_px) * k};
  }

  // Player to ball distance for the control and challenge rules: in the image
  // when both have image positions, else on the pitch.
  double ControlDistance(size_t i, const PlayerState& s, Vec b) const {
    if (auto off = ImageOffset(i, s)) return Norm(*off);
    return std::hypot(s.x_m - b.x, s.y_m - b.y);
  }

  // Velocity of the ball relative to `player` from his image offsets at the
  // first and last frames within [t0, t1] that have one.
  std::optional<Vec> ImageRelativeVelocity(size_t i, int player, double t0, double t1) const {
    size_t a = i, b = i;
    while (a > 0 && T(a - 1) >= t0) --a;
    while (b + 1 < n_ && T(b + 1) <= t1) ++b;
    auto offset = [&](size_t j) -> std::optional<Vec> {
      const PlayerState* s = State(j, player);
      return s ? ImageOffset(j, *s) : std::nullopt;
    };
    std::optional<Vec> oa, ob;
    for (; a < b && !(oa = offset(a)); ++a) {
    }
    for (; b > a && !(ob = offset(b)); --b) {
    }
    if (a >= b || !oa || !ob || !(T(b) > T(a))) return std::nullopt;
    const double dt = T(b) - T(a);
    return Vec{(ob->x - oa->x) / dt, (ob->y - oa->y) / dt};
  }

  double PlayerDistance(size_t i, int player, Vec p) const {
    for (const auto& s : F(i).players) {
      if (s.player == player) return std::hypot(s.x_m - p.x, s.y_m - p.y);
    }
    return INFINITY;
  }

  // Velocity of `player` from the frames around i (zero when not seen).
  Vec PlayerVelocity(size_t i, int player) const {
    const size_t a = i > 0 ? i - 1 : i, b = i + 1 < n_ ? i + 1 : i;
    const PlayerState* pa = nullptr;
    const PlayerState* pb = nullptr;
    for (const auto& s : F(a).players)
      if (s.player == player) pa = &s;
    for (const auto& s : F(b).players)
      if (s.player == player) pb = &s;
    const double dt = T(b) - T(a);
    if (!pa || !pb || dt <= 0) return Vec{};
    return Vec{(pb->x_m - pa->x_m) / dt, (pb->y_m - pa->y_m) / dt};
  }

  // Touches are kinks of the ball path: local maxima of the change between
  // the velocity just before and just after a frame. Frames where the ball is
  // fast belong to a player only at such a touch; a slow ball belongs to the
  // nearest player within reach.
  void FindControllers() {
    ctrl_.assign(n_, -1);
    ctrl_conf_.assign(n_, 0);
    fast_.assign(n_, false);
    nearest_m_.assign(n_, INFINITY);
    const double h = o_.touch_window_s;
    std::vector<double> kink(n_, 0);
    std::vector<Vec> before_v(n_), after_v(n_);  // One-sided ball velocities.
    for (size_t i = 0; i < n_; ++i) {
      if (!F(i).ball) continue;
      auto before = Velocity(i, T(i) - h, T(i));
      auto after = Velocity(i, T(i), T(i) + h);
      if (before && after) kink[i] = Norm(Vec{after->x - before->x, after->y - before->y});
      before_v[i] = before.value_or(after.value_or(Vec{}));
      after_v[i] = after.value_or(before_v[i]);
    }
    for (size_t i = 0; i < n_; ++i) {
      auto b = Ball(i);
      if (!b) continue;
      int best = -1;
      double best_d = INFINITY, second_d = INFINITY;
      for (const auto& s : F(i).players) {
        const double dist = ControlDistance(i, s, *b);
        if (dist < best_d) {
          second_d = best_d;
          best_d = dist;
          best = s.player;
        } else if (dist < second_d) {
          second_d = dist;
        }
      }
      nearest_m_[i] = best_d;
      if (best < 0 || best_d > o_.control_radius_m) continue;
      // Speed of the ball relative to the player (a ball at the feet of a
      // sprinting player is not a fly-by), the larger of the two one-sided
      // ones: smoothing across a touch that reverses the ball would make a
      // fast ball look slow.
      const Vec vp = PlayerVelocity(i, best);
      double relative = std::max(Norm(Vec{before_v[i].x - vp.x, before_v[i].y - vp.y}),
                                 Norm(Vec{after_v[i].x - vp.x, after_v[i].y - vp.y}));
      // From video: the ball's motion relative to the player in the image
      // (camera motion cancels; depth noise of the pitch positions does not
      // enter), and the touch as a kink of that motion.
      std::optional<double> image_kink;
      if (const PlayerState* s = State(i, best); s && ImageOffset(i, *s)) {
        auto before_r = ImageRelativeVelocity(i, best, T(i) - h, T(i));
        auto after_r = ImageRelativeVelocity(i, best, T(i), T(i) + h);
        if (before_r || after_r) {
          const Vec vb = before_r.value_or(*after_r), va = after_r.value_or(*before_r);
          relative = std::max(Norm(vb), Norm(va));
          if (before_r && after_r) image_kink = Norm(Vec{va.x - vb.x, va.y - vb.y});
        }
      }
      const bool fast = relative > o_.flyby_speed_mps;
      fast_[i] = fast;
      if (fast) {
        const bool touch = image_kink ? *image_kink >= o_.touch_velocity_change_mps
                                      : kink[i] >= o_.touch_velocity_change_mps &&
                                            (i == 0 || kink[i] >= kink[i - 1]) &&
                                            (i + 1 == n_ || kink[i] > kink[i + 1]);
        if (!touch) {
          ++summary_.flybys_rejected;
          continue;
        }
      }
      ctrl_[i] = best;
      double c = 1.0 - 0.5 * best_d / o_.control_radius_m;
      if (second_d <= o_.control_radius_m) c *= 0.8;  // Contested.
      ctrl_conf_[i] = c;
    }
  }

  bool Outside(Vec b, double margin) const {
    return b.x < -margin || b.x > L() + margin || b.y < -margin || b.y > W() + margin;
  }

  // Classifies a ball that left the pitch at `b` (last point inside or first
  // outside) moving with velocity `v` (when known): over the goal line, the
  // goal test uses where its path crossed the line, not where it was seen
  // beyond it (a ball angled past a post ends up behind the goal).
  void ClassifyExit(Vec b, std::optional<Vec> v, DeadBall& dead) const {
    const double to_goal_line = std::min(std::abs(b.x), std::abs(b.x - L()));
    const double to_touchline = std::min(std::abs(b.y), std::abs(b.y - W()));
    const bool over_goal_line =
        b.x < 0 || b.x > L() || (to_goal_line < to_touchline && b.y >= 0 && b.y <= W());
    if (over_goal_line) {
      dead.goal_x = std::abs(b.x) < std::abs(b.x - L()) ? 0.0 : L();
      double y_cross = b.y;
      if (v && std::abs(v->x) > 1e-6) y_cross = b.y - v->y * (b.x - dead.goal_x) / v->x;
      dead.reason = std::abs(y_cross - W() / 2) <= kGoalHalfWidthM + o_.goal_post_margin_m &&
                            (b.x < -o_.out_margin_m || b.x > L() + o_.out_margin_m)
                        ? DeadReason::kGoal
                        : DeadReason::kOutGoalLine;
    } else {
      dead.reason = DeadReason::kOutTouchline;
    }
  }

  double DistanceToLine(Vec b) const {
    return std::min({std::abs(b.x), std::abs(b.x - L()), std::abs(b.y), std::abs(b.y - W())});
  }

  void FindDeadBalls() {
    alive_.assign(n_, false);
    bool alive = false;
    std::optional<DeadBall> open;  // The dead interval in progress.
    open = DeadBall{0, n_, DeadReason::kPeriodStart, {}, n_ ? T(0) : 0, n_ ? F(0).frame : 0, 0};
    std::optional<size_t> last_seen;
    for (size_t i = 0; i < n_; ++i) {
      // A new period starts dead (kick-off) unless the ball already is: a
      // period boundary inside a dead ball keeps its reason.
      if (i > 0 && F(i).period != F(i - 1).period && !open) {
        open = DeadBall{i, n_, DeadReason::kPeriodStart, {}, T(i), F(i).frame, 0};
        alive = false;
        last_seen.reset();
      }
      auto b = Ball(i);
      if (alive) {
        if (!b) {
          if (last_seen && T(i) - T(*last_seen) > o_.missing_dead_s) {
            Vec p = *Ball(*last_seen);
            DeadBall dead{*last_seen + 1,      n_, DeadReason::kStoppage, p, T(*last_seen),
                          F(*last_seen).frame, 0};
            // A fast ball lost from view (into the net, over a line) is
            // judged where it was heading kLookAheadS later.
            auto v = Velocity(*last_seen, T(*last_seen) - o_.touch_window_s, T(*last_seen));
            if (v && Norm(*v) > o_.flyby_speed_mps) {
              p = Vec{p.x + v->x * kLookAheadS, p.y + v->y * kLookAheadS};
            }
            if (DistanceToLine(p) <= o_.line_proximity_m || Outside(p, 0)) ClassifyExit(p, v, dead);
            // Frames since the last sighting were alive only provisionally.
            for (size_t k = *last_seen + 1; k <= i; ++k) alive_[k] = false;
            open = dead;
            alive = false;
            continue;
          }
          alive_[i] = true;
          continue;
        }
        // A ball held outside (a throw-in about to be taken) is not out again.
        if (Outside(*b, o_.out_margin_m) && nearest_m_[i] > o_.control_radius_m) {
          DeadBall dead{i, n_, DeadReason::kOutTouchline, *b, T(i), F(i).frame, 0};
          // The crossing point: where the straight path from the last
          // inside sighting meets the line.
          Vec cross = *b;
          if (last_seen) {
            const Vec p = *Ball(*last_seen);
            double t_best = 1;
            auto clip = [&](double from, double to, double line) {
              if ((from - line) * (to - line) <= 0 && from != to) {
                t_best = std::min(t_best, (line - from) / (to - from));
              }
            };
            clip(p.x, b->x, 0);
            clip(p.x, b->x, L());
            clip(p.y, b->y, 0);
            clip(p.y, b->y, W());
            cross = Vec{p.x + t_best * (b->x - p.x), p.y + t_best * (b->y - p.y)};
          }
          ClassifyExit(*b, Velocity(i, T(i) - o_.touch_window_s, T(i)), dead);
          dead.where = cross;
          open = dead;
          alive = false;
          last_seen = i;
          continue;
        }
        alive_[i] = true;
        last_seen = i;
        continue;
      }
      // Dead: the first touch restarts play.
      if (b && ctrl_[i] >= 0) {
        if (open) {
          open->restart = i;
          dead_.push_back(*open);
          open.reset();
        }
        alive = true;
        alive_[i] = true;
        last_seen = i;
      }
    }
    if (open) dead_.push_back(*open);
  }

  void BuildSegments() {
    std::vector<Segment> raw;
    for (size_t i = 0; i < n_; ++i) {
      if (!alive_[i] || ctrl_[i] < 0) continue;
      if (!raw.empty() && raw.back().player == ctrl_[i] && raw.back().last + 1 == i) {
        raw.back().last = i;
      } else {
        raw.push_back(Segment{ctrl_[i], i, i, 0});
      }
    }
    // Flicker: a short segment of B inside A's control (A before and after,
    // no dead ball between) is A's; and a short segment that runs straight
    // into a longer one of another player is the ball passing B on its way
    // to that player.
    auto duration = [&](const Segment& s) { return T(s.last) - T(s.first); };
    std::vector<Segment> cleaned;
    for (size_t k = 0; k < raw.size(); ++k) {
      const Segment& s = raw[k];
      const bool short_segment = duration(s) < o_.flicker_s;
      if (short_segment && !cleaned.empty() && k + 1 < raw.size() &&
          cleaned.back().player == raw[k + 1].player && s.player != raw[k + 1].player &&
          !DeadBetween(cleaned.back().last, raw[k + 1].first) &&
          BallStaysNear(raw[k + 1].player, cleaned.back().last, raw[k + 1].first)) {
        ++summary_.flicker_removed;
        continue;
      }
      if (short_segment && fast_[s.first] && k + 1 < raw.size() && raw[k + 1].first == s.last + 1 &&
          raw[k + 1].player != s.player && duration(raw[k + 1]) > duration(s)) {
        ++summary_.flicker_removed;
        continue;
      }
      cleaned.push_back(s);
    }
    // Merge one player's segments split by a short gap with the ball near him.
    for (const auto& s : cleaned) {
      if (!segments_.empty()) {
        Segment& prev = segments_.back();
        if (prev.player == s.player && T(s.first) - T(prev.last) <= o_.carry_gap_s &&
            !DeadBetween(prev.last, s.first) && BallStaysNear(prev.player, prev.last, s.first)) {
          prev.last = s.last;
          continue;
        }
      }
      segments_.push_back(s);
    }
    for (auto& s : segments_) {
      double sum = 0;
      for (size_t i = s.first; i <= s.last; ++i) sum += ctrl_[i] == s.player ? ctrl_conf_[i] : 0.5;
      s.confidence = sum / static_cast<double>(s.last - s.first + 1);
    }
    summary_.control_segments = static_cast<int>(segments_.size());
  }

  bool BallStaysNear(int player, size_t a, size_t b) const {
    for (size_t i = a; i <= b; ++i) {
      auto ball = Ball(i);
      if (ball && PlayerDistance(i, player, *ball) > o_.carry_radius_m) return false;
    }
    return true;
  }

  // The dead-ball interval that starts in (a, b], if any.
  const DeadBall* DeadBetween(size_t a, size_t b) const {
    for (const auto& dead : dead_) {
      if (dead.first > a && dead.first <= b) return &dead;
    }
    return nullptr;
  }
  // The dead-ball interval that ends with the restart at frame b.
  const DeadBall* RestartAt(size_t b) const {
    for (const auto& dead : dead_) {
      if (dead.restart == b) return &dead;
    }
    return nullptr;
  }

  Event Base(EventType type, size_t a, size_t b, int player) const {
    Event e;
    e.type = type;
    e.start_s = T(a);
    e.end_s = T(b);
    e.start_frame = F(a).frame;
    e.end_frame = F(b).frame;
    e.period = F(a).period;
    if (player >= 0) {
      e.team = Info(player).team;
      e.player = Info(player).id;
    }
    if (auto p = Ball(a)) {
      e.start_x_m = p->x;
      e.start_y_m = p->y;
    }
    if (auto p = Ball(b)) {
      e.end_x_m = p->x;
      e.end_y_m = p->y;
    }
    return e;
  }

  double AttackedGoalX(TeamSide team, int period) const {
    return d_.Direction(team, period) == AttackDirection::kLeftToRight ? L() : 0.0;
  }

  // Is the kick at the end of `s` a shot? Smoothed velocity just after it,
  // distance to the goal, and the path through the (widened) goal mouth.
  bool IsShot(const Segment& s) const {
    auto b = Ball(s.last);
    if (!b) return false;
    auto v = Velocity(s.last, T(s.last), T(s.last) + 2 * o_.ball_smoothing_s + 0.05);
    if (!v || Norm(*v) < o_.shot_min_speed_mps) return false;
    const double gx = AttackedGoalX(Info(s.player).team, F(s.last).period);
    if (std::hypot(gx - b->x, W() / 2 - b->y) > o_.shot_max_distance_m) return false;
    if ((gx - b->x) * v->x <= 0) return false;
    const double y_at_line = b->y + v->y * (gx - b->x) / v->x;
    return std::abs(y_at_line - W() / 2) <= kGoalHalfWidthM + o_.goal_mouth_margin_m;
  }

  KickFeatures Kick(const Segment& s, const DeadBall* dead, const Segment* next) const {
    KickFeatures f;
    f.time_s = T(s.last);
    f.frame = F(s.last).frame;
    auto b = Ball(s.last);
    if (!b) return f;
    const TeamSide team = Info(s.player).team;
    const double gx = AttackedGoalX(team, F(s.last).period);
    auto v = Velocity(s.last, T(s.last), T(s.last) + 2 * o_.ball_smoothing_s + 0.05);
    const Vec vel = v.value_or(Vec{});
    f.speed_after_mps = Norm(vel);
    f.distance_to_goal_m = std::hypot(gx - b->x, W() / 2 - b->y);
    f.distance_from_goal_line_m = std::abs(gx - b->x);
    if ((gx - b->x) * vel.x > 0) {
      f.goal_line_offset_m = std::min(99.0, std::abs(b->y + vel.y * (gx - b->x) / vel.x - W() / 2));
    }
    if (f.speed_after_mps > 0 && f.distance_to_goal_m > 0) {
      f.cos_to_goal = (vel.x * (gx - b->x) + vel.y * (W() / 2 - b->y)) /
                      (f.speed_after_mps * f.distance_to_goal_m);
    }
    Vec end = *b;
    double end_t = T(s.last);
    if (dead) {
      end = dead->where;
      end_t = dead->time_s;
      f.ends_dead = 1;
      f.ends_over_goal_line =
          (dead->reason == DeadReason::kGoal || dead->reason == DeadReason::kOutGoalLine) &&
                  std::abs(dead->goal_x - gx) < 1e-6
              ? 1
              : 0;
      f.next_same_team = -1;
    } else if (next) {
      end = Ball(next->first).value_or(end);
      end_t = T(next->first);
      f.next_same_team = Info(next->player).team == team ? 1 : 0;
    } else {
      f.next_same_team = -1;
    }
    f.travel_m = std::hypot(end.x - b->x, end.y - b->y);
    f.flight_s = end_t - T(s.last);
    f.nearest_opponent_m = 99;
    for (const auto& p : F(s.last).players) {
      if (Info(p.player).team == team) continue;
      f.nearest_opponent_m = std::min(f.nearest_opponent_m, std::hypot(p.x_m - b->x, p.y_m - b->y));
    }
    return f;
  }

  PassType ClassifyPass(const Segment& from, const Segment& to, Vec start, Vec end) const {
    const TeamSide team = Info(from.player).team;
    const int period = F(from.last).period;
    const double gx = AttackedGoalX(team, period);
    const bool wide_start = std::abs(start.y - W() / 2) > kPenaltyAreaHalfWidthM;
    const bool end_in_box = std::abs(end.x - gx) <= kPenaltyAreaDepthM &&
                            std::abs(end.y - W() / 2) <= kPenaltyAreaHalfWidthM;
    const bool start_final_third = std::abs(start.x - gx) <= L() / 3;
    if (wide_start && end_in_box && start_final_third) return PassType::kCross;
    // Through ball: forward, long enough, past a back line: at least two
    // outfield opponents goal-side of the ball at the kick, and the ball
    // received goal-side of every outfield opponent.
    const double forward = gx > L() / 2 ? end.x - start.x : start.x - end.x;
    if (forward >= o_.through_ball_min_m) {
      auto goal_side = [&](double x, double of) { return gx > L() / 2 ? x > of : x < of; };
      int line = 0;
      for (const auto& p : F(from.last).players) {
        const PlayerInfo& info = Info(p.player);
        if (info.team != team && info.role != PlayerRole::kGoalkeeper && goal_side(p.x_m, start.x))
          ++line;
      }
      bool beyond_all = true;
      for (const auto& p : F(to.first).players) {
        const PlayerInfo& info = Info(p.player);
        if (info.team == team || info.role == PlayerRole::kGoalkeeper) continue;
        if (goal_side(p.x_m, end.x)) beyond_all = false;
      }
      if (line >= 2 && beyond_all) return PassType::kThroughBall;
    }
    return PassTypeForLength(std::hypot(end.x - start.x, end.y - start.y));
  }

  void Add(Event e, double confidence) {
    e.confidence = std::clamp(confidence, 0.0, 1.0);
    summary_.events.push_back(std::move(e));
  }

  // A set-piece taker who moves the ball 5 m or more dribbles on.
  bool RestartDribbled(const Segment& s) const {
    auto a = Ball(s.first), b = Ball(s.last);
    return a && b && std::hypot(b->x - a->x, b->y - a->y) >= 5.0;
  }

  void EmitRestart(const DeadBall& dead, const Segment& s, TeamSide last_touch,
                   bool has_last_touch) {
    const TeamSide team = Info(s.player).team;
    const int period = F(s.first).period;
    auto b = Ball(s.first);
    const bool at_centre =
        b && std::hypot(b->x - L() / 2, b->y - W() / 2) <= 2.0;  // Centre spot, 2 m.
    EventType type = EventType::kFreeKick;
    double confidence = 0.7;
    switch (dead.reason) {
      case DeadReason::kPeriodStart:
        // Data that starts with the ball away from the centre spot starts in
        // open play (a broadcast clip from mid-match): no restart to report.
        if (!at_centre) return;
        [[fallthrough]];
      case DeadReason::kGoal:
        type = EventType::kKickOff;
        confidence = at_centre ? 0.95 : 0.6;
        break;
      case DeadReason::kOutTouchline:
        type = EventType::kThrowIn;
        confidence = 0.9;
        // Consistency: the throw goes to the team that did not touch last.
        if (has_last_touch && last_touch == team) confidence = 0.5;
        break;
      case DeadReason::kOutGoalLine: {
        // The attacking team of that goal restarts with a corner (a defender
        // touched last), the defending team with a goal kick.
        const bool attacking = std::abs(AttackedGoalX(team, period) - dead.goal_x) < 1e-6;
        type = attacking ? EventType::kCorner : EventType::kGoalKick;
        confidence = 0.9;
        if (has_last_touch && (last_touch == team)) confidence = 0.5;
        break;
      }
      case DeadReason::kStoppage:
        type = at_centre ? EventType::kKickOff : EventType::kFreeKick;
        confidence = at_centre ? 0.8 : 0.6;
        break;
    }
    // The set piece is taken when the ball leaves the taker: the end of his
    // first segment, unless he dribbles on (then his first touch).
    const size_t taken = RestartDribbled(s) ? s.first : s.last;
    Event e = Base(type, taken, taken, s.player);
    Add(e, confidence);
  }

  void Emit() {
    for (size_t k = 0; k < segments_.size(); ++k) {
      const Segment& s = segments_[k];
      const TeamSide team = Info(s.player).team;
      const DeadBall* restart = RestartAt(s.first);
      if (restart) {
        const bool has_prev = k > 0;
        EmitRestart(*restart, s, has_prev ? Info(segments_[k - 1].player).team : team, has_prev);
      }
      // The taker's touch is the set piece, not a carry (Metrica logs none),
      // unless he dribbles on.
      const bool carry_long = T(s.last) - T(s.first) >= o_.min_carry_s;
      if (restart ? RestartDribbled(s) : (o_.carry_on_every_control || carry_long)) {
        Add(Base(EventType::kCarry, s.first, s.last, s.player), s.confidence);
      }
      const bool last = k + 1 == segments_.size();
      const DeadBall* dead = DeadBetween(s.last, last ? n_ - 1 : segments_[k + 1].first);
      const KickFeatures kick = Kick(s, dead, last ? nullptr : &segments_[k + 1]);
      summary_.kicks.push_back(kick);
      double shot_confidence = s.confidence;
      bool shot = false;
      if (shots_) {
        shot_confidence = shots_->ShotProbability(kick);
        shot = shot_confidence >= o_.learned_shot_threshold;
      } else {
        shot = IsShot(s);
      }
      if (dead) {
        const bool goal = dead->reason == DeadReason::kGoal;
        if (shot || goal) {
          Event e = Base(EventType::kShot, s.last, s.last, s.player);
          e.end_s = dead->time_s;
          e.end_frame = dead->frame;
          e.end_x_m = dead->where.x;
          e.end_y_m = dead->where.y;
          e.outcome = goal ? Outcome::kSuccess : Outcome::kFailure;
          // Consistency: a goal is preceded by a shot; one the speed rule
          // missed is kept with less confidence.
          if (shots_) e.source = EventSource::kHybrid;
          Add(e, shot ? shot_confidence : 0.6 * s.confidence);
        }
        if (goal) {
          Event g = Base(EventType::kGoal, dead->first, dead->first, s.player);
          g.start_s = g.end_s = dead->time_s;
          g.start_x_m = g.end_x_m = dead->where.x;
          g.start_y_m = g.end_y_m = dead->where.y;
          // An own goal counts for the other team.
          const bool own = std::abs(AttackedGoalX(team, s.last < n_ ? F(s.last).period : 1) -
                                    dead->goal_x) > 1e-6;
          g.team = own ? Opponent(team) : team;
          Add(g, 0.95);
        } else if (!shot && (dead->reason == DeadReason::kOutTouchline ||
                             dead->reason == DeadReason::kOutGoalLine)) {
          // Metrica's convention: the ball-out event is the touch that sent
          // it out; it ends where and when the ball crossed the line.
          Event e = Base(EventType::kBallOut, s.last, s.last, s.player);
          e.end_s = dead->time_s;
          e.end_frame = dead->frame;
          e.end_x_m = dead->where.x;
          e.end_y_m = dead->where.y;
          Add(e, 0.9 * s.confidence);
        }
        continue;
      }
      if (last) continue;
      const Segment& next = segments_[k + 1];
      const TeamSide next_team = Info(next.player).team;
      auto b0 = Ball(s.last);
      auto b1 = Ball(next.first);
      const Vec start = b0.value_or(Vec{});
      const Vec end = b1.value_or(start);
      const double travel = std::hypot(end.x - start.x, end.y - start.y);
      const double pair_conf = std::min(s.confidence, next.confidence);
      if (shot) {
        Event e = Base(EventType::kShot, s.last, next.first, s.player);
        e.outcome = Outcome::kFailure;
        if (shots_) e.source = EventSource::kHybrid;
        Add(e, shots_ ? shot_confidence : pair_conf);
        if (next_team != team) {
          Add(Base(EventType::kRecovery, next.first, next.first, next.player), pair_conf);
        }
        continue;
      }
      if (next_team == team) {
        if (next.player == s.player) continue;
        Event e = Base(EventType::kPass, s.last, next.first, s.player);
        e.receiver = Info(next.player).id;
        e.outcome = Outcome::kSuccess;
        e.pass_type = ClassifyPass(s, next, start, end);
        Add(e, pair_conf);
      } else if (travel >= o_.failed_pass_min_m) {
        Event e = Base(EventType::kPass, s.last, next.first, s.player);
        e.outcome = Outcome::kFailure;
        e.pass_type = ClassifyPass(s, next, start, end);
        Add(e, pair_conf);
        Add(Base(EventType::kInterception, next.first, next.first, next.player), pair_conf);
      } else {
        Add(Base(EventType::kBallLost, s.last, next.first, s.player), pair_conf);
        Add(Base(EventType::kRecovery, next.first, next.first, next.player), pair_conf);
      }
      // Challenge: an opponent of the new controller within reach of the
      // ball as he takes it.
      if (b1) {
        int challenger = -1;
        double best = o_.challenge_radius_m;
        for (const auto& p : F(next.first).players) {
          if (Info(p.player).team == next_team) continue;
          const double dist = ControlDistance(next.first, p, *b1);
          if (dist <= best) {
            best = dist;
            challenger = p.player;
          }
        }
        if (challenger >= 0) {
          const size_t before = next.first > 0 ? next.first - 1 : next.first;
          Event lost = Base(EventType::kChallenge, before, before, challenger);
          lost.outcome = Outcome::kFailure;
          Add(lost, 0.6 * pair_conf);
          Event won = Base(EventType::kChallenge, next.first, next.first, next.player);
          won.outcome = Outcome::kSuccess;
          Add(won, 0.6 * pair_conf);
        }
      }
    }
  }

  void Finish() {
    // Spans: ball in play, and possession (a team's consecutive segments).
    for (size_t i = 0; i < n_;) {
      if (!alive_[i]) {
        ++i;
        continue;
      }
      size_t j = i;
      while (j + 1 < n_ && alive_[j + 1]) ++j;
      summary_.spans.push_back(PlaySpan{SpanKind::kBallInPlay, std::nullopt, T(i), T(j)});
      i = j + 1;
    }
    for (size_t k = 0; k < segments_.size();) {
      const TeamSide team = Info(segments_[k].player).team;
      size_t m = k;
      while (m + 1 < segments_.size() && Info(segments_[m + 1].player).team == team &&
             !DeadBetween(segments_[m].last, segments_[m + 1].first)) {
        ++m;
      }
      summary_.spans.push_back(
          PlaySpan{SpanKind::kPossession, team, T(segments_[k].first), T(segments_[m].last)});
      k = m + 1;
    }
    auto& ev = summary_.events;
    std::erase_if(ev, [&](const Event& e) { return e.confidence < o_.min_confidence; });
    std::stable_sort(ev.begin(), ev.end(),
                     [](const Event& a, const Event& b) { return a.start_s < b.start_s; });
  }

  const TrackingData& d_;
  const RuleEngineOptions& o_;
  const KickClassifier* shots_;
  size_t n_;
  RuleEngineSummary summary_;
  std::vector<std::optional<Vec>> velocity_;
  std::vector<int> ctrl_;
  std::vector<double> ctrl_conf_;
  std::vector<bool> fast_;
  std::vector<double> nearest_m_;  // Distance from the ball to the nearest player.
  std::vector<bool> alive_;
  std::vector<DeadBall> dead_;
  std::vector<Segment> segments_;
};

}  // namespace

Status RuleEngineOptions::Validate() const {
  auto positive = [](double v, const char* name) -> Status {
    if (!(v > 0 && std::isfinite(v)))
      return InvalidArgument(fmt::format("rule options: {} = {}: must be > 0", name, v));
    return OkStatus();
  };
  auto non_negative = [](double v, const char* name) -> Status {
    if (!(v >= 0 && std::isfinite(v)))
      return InvalidArgument(fmt::format("rule options: {} = {}: must be >= 0", name, v));
    return OkStatus();
  };
  TL_RETURN_IF_ERROR(positive(control_radius_m, "control_radius_m"));
  TL_RETURN_IF_ERROR(positive(person_height_m, "person_height_m"));
  TL_RETURN_IF_ERROR(positive(flyby_speed_mps, "flyby_speed_mps"));
  TL_RETURN_IF_ERROR(non_negative(touch_velocity_change_mps, "touch_velocity_change_mps"));
  TL_RETURN_IF_ERROR(positive(touch_window_s, "touch_window_s"));
  TL_RETURN_IF_ERROR(positive(ball_smoothing_s, "ball_smoothing_s"));
  TL_RETURN_IF_ERROR(non_negative(flicker_s, "flicker_s"));
  TL_RETURN_IF_ERROR(non_negative(carry_gap_s, "carry_gap_s"));
  TL_RETURN_IF_ERROR(positive(carry_radius_m, "carry_radius_m"));
  TL_RETURN_IF_ERROR(positive(missing_dead_s, "missing_dead_s"));
  TL_RETURN_IF_ERROR(non_negative(out_margin_m, "out_margin_m"));
  TL_RETURN_IF_ERROR(non_negative(line_proximity_m, "line_proximity_m"));
  TL_RETURN_IF_ERROR(non_negative(failed_pass_min_m, "failed_pass_min_m"));
  TL_RETURN_IF_ERROR(positive(shot_min_speed_mps, "shot_min_speed_mps"));
  TL_RETURN_IF_ERROR(positive(shot_max_distance_m, "shot_max_distance_m"));
  TL_RETURN_IF_ERROR(non_negative(goal_mouth_margin_m, "goal_mouth_margin_m"));
  TL_RETURN_IF_ERROR(non_negative(goal_post_margin_m, "goal_post_margin_m"));
  TL_RETURN_IF_ERROR(non_negative(challenge_radius_m, "challenge_radius_m"));
  TL_RETURN_IF_ERROR(non_negative(through_ball_min_m, "through_ball_min_m"));
  TL_RETURN_IF_ERROR(non_negative(min_carry_s, "min_carry_s"));
  if (!(learned_shot_threshold > 0 && learned_shot_threshold < 1))
    return InvalidArgument(fmt::format(
        "rule options: learned_shot_threshold = {}: must be in (0, 1)", learned_shot_threshold));
  if (!(min_confidence >= 0 && min_confidence <= 1))
    return InvalidArgument(
        fmt::format("rule options: min_confidence = {}: must be in 0..1", min_confidence));
  return OkStatus();
}

Result<RuleEngineSummary> DetectEventsByRules(const TrackingData& data,
                                              const RuleEngineOptions& options,
                                              const KickClassifier* shots) {
  TL_RETURN_IF_ERROR(options.Validate());
  TL_RETURN_IF_ERROR(ValidateTrackingData(data));
  Engine engine(data, options, shots);
  return engine.Run();
}

const std::vector<std::string>& KickFeatureNames() {
  static const std::vector<std::string> kNames = {"speed_after_mps",
                                                  "distance_to_goal_m",
                                                  "goal_line_offset_m",
                                                  "cos_to_goal",
                                                  "travel_m",
                                                  "flight_s",
                                                  "ends_dead",
                                                  "ends_over_goal_line",
                                                  "next_same_team",
                                                  "nearest_opponent_m",
                                                  "distance_from_goal_line_m"};
  return kNames;
}

std::vector<float> KickFeatureVector(const KickFeatures& f) {
  return {static_cast<float>(f.speed_after_mps),
          static_cast<float>(f.distance_to_goal_m),
          static_cast<float>(f.goal_line_offset_m),
          static_cast<float>(f.cos_to_goal),
          static_cast<float>(f.travel_m),
          static_cast<float>(f.flight_s),
          static_cast<float>(f.ends_dead),
          static_cast<float>(f.ends_over_goal_line),
          static_cast<float>(f.next_same_team),
          static_cast<float>(f.nearest_opponent_m),
          static_cast<float>(f.distance_from_goal_line_m)};
}

}  // namespace touchline::events
