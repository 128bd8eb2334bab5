#include "touchline/events/synthetic_match.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "touchline/util/random.h"

namespace touchline::events {
namespace {

constexpr double kL = 105, kW = 68, kDt = 0.04;
// Players off the ball jog back towards their place in the shape at up to
// kShapeMps, slowing as they get there (speed = distance x kShapeGain per
// second); a player with a target (a run, a carry) moves at his own cap,
// kRunMps unless the run sets it.
constexpr double kShapeMps = 3.0, kShapeGain = 1.0, kRunMps = 7.0;

struct P {
  double x = 0, y = 0;
};

class Generator {
 public:
  explicit Generator(const SyntheticMatchOptions& o) : o_(o), rng_(o.seed) {
    // 4-4-2 shapes for home (defends x = 0); away mirrors.
    const double xs[11] = {3, 20, 20, 20, 20, 40, 40, 40, 40, 58, 58};
    const double ys[11] = {34, 8, 26, 42, 60, 10, 28, 40, 58, 26, 42};
    for (int t = 0; t < 2; ++t) {
      for (int k = 0; k < 11; ++k) {
        PlayerInfo info;
        info.team = t == 0 ? TeamSide::kHome : TeamSide::kAway;
        info.role = k == 0 ? PlayerRole::kGoalkeeper : PlayerRole::kOutfield;
        info.id = fmt::format("{}{}", t == 0 ? "H" : "A", k + 1);
        info.name = info.id;
        data_.players.push_back(info);
        slot_.push_back(t == 0 ? P{xs[k], ys[k]} : P{kL - xs[k], kW - ys[k]});
      }
    }
    pos_ = slot_;
    target_.assign(22, std::nullopt);
    speed_cap_.assign(22, kRunMps);
    data_.source = fmt::format("synthetic match seed {}", o.seed);
    data_.periods = {PeriodInfo{1, AttackDirection::kLeftToRight, true}};
  }

  SyntheticMatch Run() {
    const double end = o_.minutes * 60;
    // Kick-off by home at the centre spot.
    int holder = 10;
    pos_[10] = {kL / 2, kW / 2};
    pos_[9] = {kL / 2 - 1, kW / 2 + 8};
    target_[10] = P{kL / 2, kW / 2};  // The taker stays on the spot.
    Idle(1.0, std::nullopt);
    Idle(U(0.1, 2.0), pos_[10]);
    target_[10].reset();
    AddEvent(EventType::kKickOff, t_ - kDt, t_ - kDt, holder);
    restart_taken_ = true;
    while (t_ < end) {
      // A set piece's taker plays the ball at once; anyone else carries first.
      const bool restart = restart_taken_;
      restart_taken_ = false;
      holder = Play(holder, !restart);
    }
    SyntheticMatch m;
    m.tracking = std::move(data_);
    ComputeSpeeds(m.tracking);
    m.events = std::move(events_);
    std::stable_sort(m.events.begin(), m.events.end(),
                     [](const Event& a, const Event& b) { return a.start_s < b.start_s; });
    return m;
  }

 private:
  double U(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }
  bool Chance(double p) { return U(0, 1) < p; }
  TeamSide Team(int p) const { return p < 11 ? TeamSide::kHome : TeamSide::kAway; }
  double GoalX(int p) const { return Team(p) == TeamSide::kHome ? kL : 0; }
  int Goalkeeper(TeamSide t) const { return t == TeamSide::kHome ? 0 : 11; }

  // One frame: players move towards their target (or their shape shifted
  // towards the ball) at bounded speed; the ball is where `ball` says.
  void Step(std::optional<P> ball) {
    const double shift = ball ? (ball->x - kL / 2) * 0.5 : 0;
    TrackingFrame f;
    f.frame = frame_++;
    f.time_s = t_;
    for (int i = 0; i < 22; ++i) {
      P goal = target_[i].value_or(P{std::clamp(slot_[i].x + shift, 1.0, kL - 1),
                                     slot_[i].y + (ball ? (ball->y - kW / 2) * 0.2 : 0)});
      const double dx = goal.x - pos_[i].x, dy = goal.y - pos_[i].y;
      const double d = std::hypot(dx, dy);
      const double vmax = target_[i] ? speed_cap_[i] : std::min(kShapeMps, kShapeGain * d);
      const double step = std::min(d, vmax * kDt);
      if (d > 1e-9) {
        pos_[i].x += dx / d * step;
        pos_[i].y += dy / d * step;
      }
      f.players.push_back({i, pos_[i].x, pos_[i].y, 0});
    }
    if (ball) f.ball = BallState{ball->x, ball->y};
    data_.frames.push_back(std::move(f));
    t_ += kDt;
  }

  void Idle(double seconds, std::optional<P> ball) {
    for (double s = 0; s < seconds; s += kDt) Step(ball);
  }

  Event& AddEvent(EventType type, double start, double end, int player) {
    Event e;
    e.type = type;
    e.start_s = start;
    e.end_s = end;
    e.start_frame = static_cast<long long>(std::lround(start / kDt));
    e.end_frame = static_cast<long long>(std::lround(end / kDt));
    if (player >= 0) {
      e.team = Team(player);
      e.player = data_.players[static_cast<size_t>(player)].id;
    }
    e.source = EventSource::kGroundTruth;
    events_.push_back(e);
    return events_.back();
  }

  // Ball at the holder's feet for `seconds`, mostly towards the goal (some
  // carries go sideways or back), at a dribbling speed of 1.5-6 m/s.
  void Carry(int holder, double seconds) {
    const double start = t_;
    const P dest{
        std::clamp(pos_[holder].x + (GoalX(holder) > 50 ? 1 : -1) * U(-3, 10), 2.0, kL - 2),
        std::clamp(pos_[holder].y + U(-6, 6), 3.0, kW - 3)};
    target_[holder] = dest;
    speed_cap_[holder] = U(1.5, 6.0);
    for (double s = 0; s < seconds; s += kDt) Step(pos_[holder]);
    target_[holder].reset();
    speed_cap_[holder] = kRunMps;
    AddEvent(EventType::kCarry, start, t_ - kDt, holder);
  }

  // The ball flies from the holder to `to` at `speed`; returns the arrival time.
  void Fly(P from, P to, double speed, std::optional<int> runner) {
    const double d = std::hypot(to.x - from.x, to.y - from.y);
    const double dur = std::max(d / speed, kDt);
    if (runner) {
      // The runner times his run to meet the ball (1.5-7 m/s).
      target_[*runner] = to;
      const double run = std::hypot(to.x - pos_[*runner].x, to.y - pos_[*runner].y);
      speed_cap_[*runner] = std::clamp(run / dur, 1.5, kRunMps);
    }
    const int steps = std::max(1, static_cast<int>(std::ceil(dur / kDt - 1e-9)));
    for (int k = 1; k <= steps; ++k) {
      const double u = std::min(1.0, k * kDt / dur);
      Step(P{from.x + u * (to.x - from.x), from.y + u * (to.y - from.y)});
    }
    if (runner) {
      target_[*runner].reset();
      speed_cap_[*runner] = kRunMps;
    }
  }

  // Play goes on (ball at `ball`) until `player` has run to `at`.
  void WaitFor(int player, P at, std::optional<P> ball) {
    target_[player] = at;
    for (int k = 0; k < 500 && std::hypot(pos_[player].x - at.x, pos_[player].y - at.y) > 0.2; ++k)
      Step(ball);
    target_[player].reset();
  }

  int Nearest(TeamSide team, P at, int except) const {
    int best = -1;
    double bd = INFINITY;
    for (int i = 0; i < 22; ++i) {
      if (Team(i) != team || i == except) continue;
      const double d = std::hypot(pos_[i].x - at.x, pos_[i].y - at.y);
      if (d < bd) {
        bd = d;
        best = i;
      }
    }
    return best;
  }

  // Restart after a dead ball: the taker walks to the spot while the ball
  // is out of view, then holds it there.
  int Restart(EventType type, int taker, P spot) {
    target_[taker] = spot;
    Idle(3.0, std::nullopt);
    WaitFor(taker, spot, std::nullopt);
    target_[taker] = spot;  // He stays on the ball until he plays it.
    // The taker holds the ball on the spot for a moment before he plays it.
    Idle(U(0.1, 2.0), spot);
    target_[taker].reset();
    AddEvent(type, t_ - kDt, t_ - kDt, taker);
    restart_taken_ = true;
    return taker;
  }

  int Play(int holder, bool carry) {
    // One reception in five is played first time (a touch, then the kick).
    if (carry) Carry(holder, Chance(0.2) ? U(0.04, 0.3) : U(0.6, 2.5));
    const P from = pos_[holder];
    const TeamSide team = Team(holder);
    const double gx = GoalX(holder);
    const double to_goal = std::hypot(gx - from.x, kW / 2 - from.y);
    // The kick: the last frame with the ball at his feet (the flight starts
    // on the next one), as Metrica times a pass.
    const double kick = t_ - kDt;
    if (to_goal < 28 && Chance(o_.shot_probability_in_range)) return Shot(holder, from, kick);
    if (Chance(o_.out_probability)) return Out(holder, from, kick);
    // Pass to a team-mate ahead where possible.
    std::vector<int> mates;
    for (int i = 0; i < 22; ++i) {
      if (Team(i) != team || i == holder || i == Goalkeeper(team)) continue;
      const double d = std::hypot(pos_[i].x - from.x, pos_[i].y - from.y);
      if (d > 6 && d < 40) mates.push_back(i);
    }
    if (mates.empty()) mates.push_back(Nearest(team, from, holder));
    const int receiver = mates[static_cast<size_t>(U(0, 1) * mates.size()) % mates.size()];
    P to{std::clamp(pos_[receiver].x + U(-2, 2), 1.0, kL - 1),
         std::clamp(pos_[receiver].y + U(-2, 2), 1.0, kW - 1)};
    // Mean flight speeds of Metrica Sample Game 1's passes: q10 7 m/s, q90 19 m/s.
    const double speed = U(7, 19);
    const size_t pass_index = events_.size();
    Event& pass = AddEvent(EventType::kPass, kick, kick, holder);
    pass.start_x_m = from.x;
    pass.start_y_m = from.y;
    if (Chance(o_.interception_probability)) {
      // The opponent nearest the path steps into it and stops the ball.
      const P mid{from.x + 0.5 * (to.x - from.x), from.y + 0.5 * (to.y - from.y)};
      const int thief = Nearest(Opponent(team), mid, -1);
      const double len2 = (to.x - from.x) * (to.x - from.x) + (to.y - from.y) * (to.y - from.y);
      const double u = std::clamp(((pos_[thief].x - from.x) * (to.x - from.x) +
                                   (pos_[thief].y - from.y) * (to.y - from.y)) /
                                      std::max(len2, 1e-9),
                                  0.25, 0.75);
      const P cut{from.x + u * (to.x - from.x), from.y + u * (to.y - from.y)};
      Fly(from, cut, speed, thief);
      WaitFor(thief, cut, cut);
      events_[pass_index].outcome = Outcome::kFailure;
      events_[pass_index].end_s = t_ - kDt;
      AddEvent(EventType::kInterception, t_ - kDt, t_ - kDt, thief);
      return thief;
    }
    Fly(from, to, speed, receiver);
    WaitFor(receiver, to, to);
    Event& done = events_[pass_index];
    done.outcome = Outcome::kSuccess;
    done.receiver = data_.players[static_cast<size_t>(receiver)].id;
    done.end_s = t_ - kDt;
    done.end_x_m = to.x;
    done.end_y_m = to.y;
    done.pass_type = PassTypeForLength(std::hypot(to.x - from.x, to.y - from.y));
    return receiver;
  }

  // The point 1 m beyond the goal line x = gx on the straight path from
  // `from` through (gx, y_cross): where the ball crosses is what counts.
  static P PastLine(P from, double gx, double y_cross) {
    const double dx = gx - from.x, dy = y_cross - from.y;
    const double d = std::hypot(dx, dy);
    return P{gx + dx / d, y_cross + dy / d};
  }

  int Shot(int holder, P from, double kick) {
    const double gx = GoalX(holder);
    const double r = U(0, 1);
    const TeamSide defending = Opponent(Team(holder));
    const int keeper = Goalkeeper(defending);
    Event& shot = AddEvent(EventType::kShot, kick, kick, holder);
    shot.start_x_m = from.x;
    shot.start_y_m = from.y;
    const double speed = U(18, 28);
    if (r < 0.35) {
      // Goal: into the net between the posts, out of view, kick-off.
      const P net = PastLine(from, gx, kW / 2 + U(-3, 3));
      Fly(from, net, speed, std::nullopt);
      events_[events_.size() - 1].outcome = Outcome::kSuccess;
      AddEvent(EventType::kGoal, t_ - kDt, t_ - kDt, holder);
      const int taker = defending == TeamSide::kHome ? 10 : 21;
      return Restart(EventType::kKickOff, taker, P{kL / 2, kW / 2});
    }
    events_[events_.size() - 1].outcome = Outcome::kFailure;
    if (r < 0.65) {
      // Saved: the goalkeeper catches it on his line.
      const P save{gx > 50 ? kL - 1.0 : 1.0,
                   std::clamp(pos_[keeper].y + U(-1.5, 1.5), kW / 2 - 3, kW / 2 + 3)};
      Fly(from, save, speed, keeper);
      WaitFor(keeper, save, save);
      AddEvent(EventType::kRecovery, t_ - kDt, t_ - kDt, keeper);
      Idle(1.0, save);
      return keeper;
    }
    // Wide: over the goal line 0.3-2.3 m outside a post, goal kick.
    const double side = Chance(0.5) ? 1 : -1;
    const P wide = PastLine(from, gx, kW / 2 + side * U(4.0, 6.0));
    Fly(from, wide, speed, std::nullopt);
    return Restart(EventType::kGoalKick, keeper, P{gx > 50 ? kL - 5.5 : 5.5, kW / 2 + side * 6});
  }

  int Out(int holder, P from, double kick) {
    Event& out = AddEvent(EventType::kBallOut, kick, kick, holder);
    const TeamSide team = Team(holder);
    const double own_goal_x = GoalX(holder) > 50 ? 0 : kL;
    // Deep in his own half a defender clears over his goal line: corner;
    // otherwise the ball goes over the nearer touchline: throw-in.
    if (std::abs(from.x - own_goal_x) < 30 && Chance(0.5)) {
      const double side = from.y < kW / 2 ? -1 : 1;
      const P over{own_goal_x > 50 ? kL + 1.0 : -1.0, kW / 2 + side * U(10, 25)};
      Fly(from, over, U(14, 22), std::nullopt);
      out.end_s = t_ - kDt;
      const P flag{own_goal_x > 50 ? kL - 0.3 : 0.3, side < 0 ? 0.3 : kW - 0.3};
      return Restart(EventType::kCorner, Nearest(Opponent(team), flag, -1), flag);
    }
    const double y_line = from.y < kW / 2 ? 0 : kW;
    const P over{std::clamp(from.x + U(-15, 15), 5.0, kL - 5), y_line < 1 ? -1.5 : kW + 1.5};
    Fly(from, over, U(10, 18), std::nullopt);
    out.end_s = t_ - kDt;
    const P spot{over.x, y_line < 1 ? -0.3 : kW + 0.3};
    return Restart(EventType::kThrowIn, Nearest(Opponent(team), spot, -1), spot);
  }

  SyntheticMatchOptions o_;
  Rng rng_;
  TrackingData data_;
  std::vector<P> slot_, pos_;
  std::vector<std::optional<P>> target_;
  std::vector<double> speed_cap_;
  std::vector<Event> events_;
  double t_ = 0;
  long long frame_ = 0;
  bool restart_taken_ = false;
};

}  // namespace

Status SyntheticMatchOptions::Validate() const {
  if (!(minutes > 0 && minutes <= 120))
    return InvalidArgument(
        fmt::format("synthetic match: minutes = {}: must be in (0, 120]", minutes));
  for (auto [v, name] : {std::pair{shot_probability_in_range, "shot_probability_in_range"},
                         std::pair{interception_probability, "interception_probability"},
                         std::pair{out_probability, "out_probability"}}) {
    if (!(v >= 0 && v <= 1))
      return InvalidArgument(fmt::format("synthetic match: {} = {}: must be in 0..1", name, v));
  }
  return OkStatus();
}

Result<SyntheticMatch> GenerateSyntheticMatch(const SyntheticMatchOptions& options) {
  TL_RETURN_IF_ERROR(options.Validate());
  Generator g(options);
  return g.Run();
}

}  // namespace touchline::events
