#include "touchline/events/learned_engine.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>
#include <optional>

#include "touchline/util/file.h"

namespace touchline::events {
namespace {

// Control as the rules define it (doc/events.md): the nearest player within
// reach with the ball moving with him.
constexpr double kControlRadiusM = 1.5;
constexpr double kControlRelativeSpeedMps = 5.0;
constexpr double kVelocityWindowS = 0.12;
constexpr double kFar = 99;          // Sentinel for "none" distances.
constexpr double kGapBeforeS = 0.2;  // A ball out of view longer than this is a gap.
constexpr double kGapAfterS = 0.4;
constexpr double kLookAheadS = 0.1;  // A fast ball lost from view: where it was heading.

struct Vec {
  double x = 0, y = 0;
};
double Norm(Vec v) { return std::hypot(v.x, v.y); }

class FeatureContext {
 public:
  explicit FeatureContext(const TrackingData& d) : d_(d), n_(d.frames.size()) {
    t_.resize(n_);
    for (size_t i = 0; i < n_; ++i) t_[i] = d.frames[i].time_s;
    nearest_.assign(n_, -1);
    nearest_d_.assign(n_, INFINITY);
    before_.assign(n_, std::nullopt);
    after_.assign(n_, std::nullopt);
    for (size_t i = 0; i < n_; ++i) {
      auto b = Ball(i);
      if (!b) continue;
      before_[i] = Velocity(i, t_[i] - kVelocityWindowS, t_[i]);
      after_[i] = Velocity(i, t_[i], t_[i] + kVelocityWindowS);
      for (const auto& s : d.frames[i].players) {
        const double dist = std::hypot(s.x_m - b->x, s.y_m - b->y);
        if (dist < nearest_d_[i]) {
          nearest_d_[i] = dist;
          nearest_[i] = s.player;
        }
      }
    }
    ctrl_.assign(n_, -1);
    for (size_t i = 0; i < n_; ++i) {
      if (nearest_[i] < 0 || nearest_d_[i] > kControlRadiusM) continue;
      const Vec vp = PlayerVelocity(i, nearest_[i]);
      const Vec vb = before_[i].value_or(after_[i].value_or(Vec{}));
      const Vec va = after_[i].value_or(vb);
      const double rel =
          std::max(Norm(Vec{vb.x - vp.x, vb.y - vp.y}), Norm(Vec{va.x - vp.x, va.y - vp.y}));
      if (rel <= kControlRelativeSpeedMps) ctrl_[i] = nearest_[i];
    }
    period_start_.assign(n_, 0);
    for (size_t i = 0; i < n_; ++i)
      period_start_[i] =
          i > 0 && d.frames[i].period == d.frames[i - 1].period ? period_start_[i - 1] : t_[i];
    // Gaps in the ball's sightings: the last one before each frame and the
    // next one after it.
    gap_len_.assign(n_, 0);
    since_gap_.assign(n_, 10);
    std::optional<size_t> last;
    double gap_len = 0, gap_end = -INFINITY;
    for (size_t i = 0; i < n_; ++i) {
      if (i > 0 && d.frames[i].period != d.frames[i - 1].period) {
        last.reset();
        gap_end = -INFINITY;
      }
      if (!d.frames[i].ball) continue;
      // Out of view since the last sighting, or since the period started.
      const double since = last ? t_[i] - t_[*last] : t_[i] - period_start_[i];
      if ((!last || *last + 1 < i) && since > kGapBeforeS) {
        gap_len = since;
        gap_end = t_[i];
      }
      if (std::isfinite(gap_end) && t_[i] - gap_end <= 10) {
        gap_len_[i] = std::min(gap_len, 10.0);
        since_gap_[i] = t_[i] - gap_end;
      }
      last = i;
    }
    // Backwards: the last sighting before the next gap (or before the end
    // of the data, when the ball is out of view at the end).
    next_gap_last_.assign(n_, std::nullopt);
    std::optional<size_t> after;  // The next sighting after k.
    for (size_t k = n_; k-- > 0;) {
      if (!d.frames[k].ball) continue;
      if (!after) {
        if (t_.back() - t_[k] > kGapAfterS) next_gap_last_[k] = k;
      } else if (t_[*after] - t_[k] > kGapAfterS) {
        next_gap_last_[k] = k;
      } else {
        next_gap_last_[k] = next_gap_last_[*after];
      }
      after = k;
    }
  }

  std::optional<Vec> Ball(size_t i) const {
    const auto& b = d_.frames[i].ball;
    if (!b) return std::nullopt;
    return Vec{b->x_m, b->y_m};
  }

  std::optional<Vec> Velocity(size_t i, double t0, double t1) const {
    size_t a = i, b = i;
    while (a > 0 && t_[a - 1] >= t0) --a;
    while (b + 1 < n_ && t_[b + 1] <= t1) ++b;
    while (a < b && !d_.frames[a].ball) ++a;
    while (b > a && !d_.frames[b].ball) --b;
    if (a >= b || !d_.frames[a].ball || !d_.frames[b].ball) return std::nullopt;
    const double dt = t_[b] - t_[a];
    if (dt <= 0) return std::nullopt;
    const auto& pa = *d_.frames[a].ball;
    const auto& pb = *d_.frames[b].ball;
    return Vec{(pb.x_m - pa.x_m) / dt, (pb.y_m - pa.y_m) / dt};
  }

  const PlayerState* Player(size_t i, int player) const {
    for (const auto& s : d_.frames[i].players)
      if (s.player == player) return &s;
    return nullptr;
  }

  Vec PlayerVelocity(size_t i, int player) const {
    const size_t a = i > 0 ? i - 1 : i, b = i + 1 < n_ ? i + 1 : i;
    const PlayerState* pa = Player(a, player);
    const PlayerState* pb = Player(b, player);
    const double dt = t_[b] - t_[a];
    if (!pa || !pb || dt <= 0) return Vec{};
    return Vec{(pb->x_m - pa->x_m) / dt, (pb->y_m - pa->y_m) / dt};
  }

  // The frame nearest to time `time`.
  size_t At(double time) const {
    auto it = std::lower_bound(t_.begin(), t_.end(), time);
    if (it == t_.end()) return n_ - 1;
    size_t j = static_cast<size_t>(it - t_.begin());
    if (j > 0 && time - t_[j - 1] < t_[j] - time) --j;
    return j;
  }

  // Distance from the ball to `player` about `dt` seconds from frame i.
  double BallToPlayer(size_t i, double dt, int player) const {
    const size_t j = At(t_[i] + dt);
    if (std::abs(t_[j] - t_[i] - dt) > 0.08) return kFar;
    auto b = Ball(j);
    const PlayerState* p = Player(j, player);
    if (!b || !p) return kFar;
    return std::hypot(p->x_m - b->x, p->y_m - b->y);
  }

  double Speed(const std::optional<Vec>& v) const { return v ? Norm(*v) : 0; }

  std::vector<float> Row(size_t i) const {
    const Vec b = *Ball(i);
    const int actor = nearest_[i];
    const PlayerInfo& info = d_.players[static_cast<size_t>(actor)];
    const TeamSide team = info.team;
    const int period = d_.frames[i].period;
    const double L = d_.pitch_length_m, W = d_.pitch_width_m;
    const bool ltr = d_.Direction(team, period) == AttackDirection::kLeftToRight;
    // Signed distance to the attacked goal line (negative beyond it).
    auto to_line = [&](double x) { return ltr ? L - x : x; };
    const double gx = ltr ? L : 0;
    const Vec vb = before_[i].value_or(Vec{});
    const Vec va = after_[i].value_or(Vec{});
    const auto vbf = Velocity(i, t_[i] - 0.5, t_[i] - kVelocityWindowS);
    const auto vaf = Velocity(i, t_[i] + kVelocityWindowS, t_[i] + 0.5);
    const double sb = Norm(vb), sa = Norm(va);
    double turn = 0;
    if (sb > 0.5 && sa > 0.5) turn = (vb.x * va.x + vb.y * va.y) / (sb * sa);
    const PlayerState* ap = Player(i, actor);
    double mate = kFar, opp = kFar;
    int within5 = 0;
    std::vector<double> opp_lines;  // Opponent outfield players' distance to the attacked line.
    for (const auto& s : d_.frames[i].players) {
      const double dist = std::hypot(s.x_m - b.x, s.y_m - b.y);
      if (dist <= 5) ++within5;
      const PlayerInfo& pi = d_.players[static_cast<size_t>(s.player)];
      if (pi.team == team) {
        if (s.player != actor) mate = std::min(mate, dist);
      } else {
        opp = std::min(opp, dist);
        if (pi.role != PlayerRole::kGoalkeeper) opp_lines.push_back(to_line(s.x_m));
      }
    }
    std::sort(opp_lines.begin(), opp_lines.end());
    const double back_line = opp_lines.empty() ? L / 2 : opp_lines.front();
    const double goal_d = std::hypot(gx - b.x, W / 2 - b.y);
    double cos_goal = 0, line_offset = kFar;
    if (sa > 0.5 && goal_d > 0)
      cos_goal = (va.x * (gx - b.x) + va.y * (W / 2 - b.y)) / (sa * goal_d);
    if (sa > 0.5 && (gx - b.x) * va.x > 0)
      line_offset = std::min(kFar, std::abs(b.y + va.y * (gx - b.x) / va.x - W / 2));
    const double corner = std::min({std::hypot(b.x, b.y), std::hypot(b.x - L, b.y),
                                    std::hypot(b.x, b.y - W), std::hypot(b.x - L, b.y - W)});
    const bool outside = b.x < -0.3 || b.x > L + 0.3 || b.y < -0.3 || b.y > W + 0.3;
    // Where the ball was last seen before it next goes out of view.
    double until_missing = 5, ls_line = kFar, ls_own = kFar, ls_y = kFar, ls_touch = kFar;
    if (next_gap_last_[i]) {
      const size_t k = *next_gap_last_[i];
      until_missing = std::min(5.0, t_[k] - t_[i]);
      Vec p = *Ball(k);
      if (auto v = Velocity(k, t_[k] - 0.1, t_[k]); v && Norm(*v) > kControlRelativeSpeedMps)
        p = Vec{p.x + v->x * kLookAheadS, p.y + v->y * kLookAheadS};
      ls_line = to_line(p.x);
      ls_own = L - ls_line;
      ls_y = std::abs(p.y - W / 2);
      ls_touch = std::min(p.y, W - p.y);
    }
    // Who controlled the ball before (within 2 s) and who controls it next
    // (within 3 s): +1 the actor's team, -1 the opponents, 0 nobody.
    double poss_before = 0, before_same = 0, next_ctrl = 0, next_same = 0, next_dt = 3,
           next_travel = 0;
    for (size_t k = i; k-- > 0 && t_[i] - t_[k] <= 2.0;) {
      if (t_[i] - t_[k] < kVelocityWindowS || ctrl_[k] < 0) continue;
      poss_before = d_.players[static_cast<size_t>(ctrl_[k])].team == team ? 1 : -1;
      before_same = ctrl_[k] == actor;
      break;
    }
    for (size_t k = i + 1; k < n_ && t_[k] - t_[i] <= 3.0; ++k) {
      if (t_[k] - t_[i] < kVelocityWindowS || ctrl_[k] < 0) continue;
      next_ctrl = d_.players[static_cast<size_t>(ctrl_[k])].team == team ? 1 : -1;
      next_same = ctrl_[k] == actor;
      next_dt = t_[k] - t_[i];
      if (auto p = Ball(k)) next_travel = std::hypot(p->x - b.x, p->y - b.y);
      break;
    }
    std::vector<float> r = {
        static_cast<float>(sb),
        static_cast<float>(sa),
        static_cast<float>(Speed(vbf)),
        static_cast<float>(Speed(vaf)),
        static_cast<float>(Norm(Vec{va.x - vb.x, va.y - vb.y})),
        static_cast<float>(turn),
        static_cast<float>(nearest_d_[i]),
        static_cast<float>(BallToPlayer(i, -0.24, actor)),
        static_cast<float>(BallToPlayer(i, 0.24, actor)),
        static_cast<float>(BallToPlayer(i, -0.6, actor)),
        static_cast<float>(BallToPlayer(i, 0.6, actor)),
        static_cast<float>(ap ? ap->speed_mps : 0),
        static_cast<float>(info.role == PlayerRole::kGoalkeeper),
        static_cast<float>(mate),
        static_cast<float>(opp),
        static_cast<float>(within5),
        static_cast<float>(ctrl_[i] >= 0),
        static_cast<float>(to_line(b.x)),
        static_cast<float>(std::abs(b.y - W / 2)),
        static_cast<float>(std::min(b.y, W - b.y)),
        static_cast<float>(goal_d),
        static_cast<float>(std::hypot(b.x - L / 2, b.y - W / 2)),
        static_cast<float>(corner),
        static_cast<float>(outside),
        static_cast<float>(cos_goal),
        static_cast<float>(line_offset),
        static_cast<float>(gap_len_[i]),
        static_cast<float>(since_gap_[i]),
        static_cast<float>(std::min(10.0, t_[i] - period_start_[i])),
        static_cast<float>(until_missing),
        static_cast<float>(ls_line),
        static_cast<float>(ls_own),
        static_cast<float>(ls_y),
        static_cast<float>(ls_touch),
        static_cast<float>(poss_before),
        static_cast<float>(before_same),
        static_cast<float>(next_ctrl),
        static_cast<float>(next_same),
        static_cast<float>(next_dt),
        static_cast<float>(next_travel),
        static_cast<float>(to_line(b.x) - back_line),
        static_cast<float>(back_line),
    };
    return r;
  }

  bool Usable(size_t i) const { return d_.frames[i].ball && nearest_[i] >= 0; }
  int Nearest(size_t i) const { return nearest_[i]; }
  size_t size() const { return n_; }

 private:
  const TrackingData& d_;
  size_t n_;
  std::vector<double> t_;
  std::vector<int> nearest_;
  std::vector<double> nearest_d_;
  std::vector<std::optional<Vec>> before_, after_;
  std::vector<int> ctrl_;
  std::vector<double> gap_len_, since_gap_, period_start_;
  std::vector<std::optional<size_t>> next_gap_last_;
};

const char* HeadName(int h) { return h == 0 ? "kick" : "control"; }

}  // namespace

const std::vector<EventType>& LearnedClasses(LearnedHead head) {
  // Rarer classes last: where two events meet on a frame, the later class wins.
  static const std::vector<EventType> kKick = {EventType::kPass, EventType::kBallOut,
                                               EventType::kShot};
  static const std::vector<EventType> kControl = {EventType::kCarry,   EventType::kThrowIn,
                                                  EventType::kCorner,  EventType::kGoalKick,
                                                  EventType::kKickOff, EventType::kGoal};
  return head == LearnedHead::kKick ? kKick : kControl;
}

const std::vector<std::string>& FrameFeatureNames() {
  static const std::vector<std::string> kNames = {"ball_speed_before_mps",
                                                  "ball_speed_after_mps",
                                                  "ball_speed_before_far_mps",
                                                  "ball_speed_after_far_mps",
                                                  "ball_velocity_change_mps",
                                                  "ball_turn_cos",
                                                  "ball_to_nearest_player_m",
                                                  "ball_to_actor_before_m",
                                                  "ball_to_actor_after_m",
                                                  "ball_to_actor_before_far_m",
                                                  "ball_to_actor_after_far_m",
                                                  "actor_speed_mps",
                                                  "actor_is_goalkeeper",
                                                  "nearest_team_mate_m",
                                                  "nearest_opponent_m",
                                                  "players_within_5m",
                                                  "actor_controls",
                                                  "to_attacked_goal_line_m",
                                                  "from_centre_line_y_m",
                                                  "to_touchline_m",
                                                  "to_attacked_goal_m",
                                                  "to_centre_spot_m",
                                                  "to_corner_m",
                                                  "outside_pitch",
                                                  "cos_to_goal",
                                                  "goal_line_offset_m",
                                                  "gap_before_s",
                                                  "since_gap_s",
                                                  "since_period_start_s",
                                                  "until_missing_s",
                                                  "last_seen_to_attacked_line_m",
                                                  "last_seen_to_own_line_m",
                                                  "last_seen_from_centre_y_m",
                                                  "last_seen_to_touchline_m",
                                                  "possession_before",
                                                  "before_same_player",
                                                  "next_control",
                                                  "next_same_player",
                                                  "next_control_s",
                                                  "next_control_travel_m",
                                                  "ball_beyond_back_line_m",
                                                  "back_line_to_goal_line_m"};
  return kNames;
}

FrameFeatures ComputeFrameFeatures(const TrackingData& data) {
  FrameFeatures f;
  if (data.frames.empty()) return f;
  FeatureContext ctx(data);
  for (size_t i = 0; i < ctx.size(); ++i) {
    if (!ctx.Usable(i)) continue;
    f.frames.push_back(i);
    f.rows.push_back(ctx.Row(i));
  }
  return f;
}

std::vector<std::vector<int>> FrameLabels(const TrackingData& data, const FrameFeatures& features,
                                          const std::vector<Event>& events, int label_radius) {
  std::vector<std::vector<int>> labels(kNumLearnedHeads,
                                       std::vector<int>(features.frames.size(), 0));
  std::vector<long> row_of(data.frames.size(), -1);
  for (size_t r = 0; r < features.frames.size(); ++r)
    row_of[features.frames[r]] = static_cast<long>(r);
  std::vector<double> times(data.frames.size());
  for (size_t i = 0; i < data.frames.size(); ++i) times[i] = data.frames[i].time_s;
  for (const auto& e : events) {
    for (int h = 0; h < kNumLearnedHeads; ++h) {
      const auto& classes = LearnedClasses(static_cast<LearnedHead>(h));
      auto it = std::find(classes.begin(), classes.end(), e.type);
      if (it == classes.end()) continue;
      const int c = static_cast<int>(it - classes.begin()) + 1;
      auto lb = std::lower_bound(times.begin(), times.end(), e.start_s);
      long j = static_cast<long>(lb - times.begin());
      if (j == static_cast<long>(times.size()) ||
          (j > 0 && e.start_s - times[j - 1] < times[j] - e.start_s))
        --j;
      for (long k = j - label_radius; k <= j + label_radius; ++k) {
        if (k < 0 || k >= static_cast<long>(times.size()) || row_of[k] < 0) continue;
        int& l = labels[h][static_cast<size_t>(row_of[k])];
        l = std::max(l, c);
      }
    }
  }
  return labels;
}

Status LearnedTrainingOptions::Validate() const {
  if (trees < 1) return InvalidArgument("learned training: trees must be >= 1");
  if (max_depth < 1) return InvalidArgument("learned training: max_depth must be >= 1");
  if (min_samples < 1) return InvalidArgument("learned training: min_samples must be >= 1");
  if (negative_stride < 1) return InvalidArgument("learned training: negative_stride must be >= 1");
  return OkStatus();
}

LearnedDecodeOptions DefaultLearnedDecode() {
  LearnedDecodeOptions d;
  for (int h = 0; h < kNumLearnedHeads; ++h)
    d.thresholds.push_back(
        std::vector<double>(LearnedClasses(static_cast<LearnedHead>(h)).size() + 1, 0.5));
  return d;
}

Status LearnedDecodeOptions::Validate() const {
  if (thresholds.size() != kNumLearnedHeads)
    return InvalidArgument("learned decoding: thresholds for both heads needed");
  for (int h = 0; h < kNumLearnedHeads; ++h) {
    if (thresholds[h].size() != LearnedClasses(static_cast<LearnedHead>(h)).size() + 1)
      return InvalidArgument(fmt::format("learned decoding: head {}: {} thresholds, expected {}",
                                         HeadName(h), thresholds[h].size(),
                                         LearnedClasses(static_cast<LearnedHead>(h)).size() + 1));
    for (size_t c = 1; c < thresholds[h].size(); ++c)
      if (!(thresholds[h][c] > 0 && thresholds[h][c] <= 1))
        return InvalidArgument(
            fmt::format("learned decoding: head {} class {}: threshold {} not in (0, 1]",
                        HeadName(h), c, thresholds[h][c]));
  }
  if (!(nms_s >= 0 && std::isfinite(nms_s)))
    return InvalidArgument("learned decoding: nms_s must be >= 0");
  return OkStatus();
}

struct LearnedEventModel::Impl {
  cv::Ptr<cv::ml::RTrees> forest[kNumLearnedHeads];
};

LearnedEventModel::LearnedEventModel(std::unique_ptr<Impl> impl)
    : impl_(std::move(impl)), decode_(DefaultLearnedDecode()) {}
LearnedEventModel::~LearnedEventModel() = default;

Result<std::unique_ptr<LearnedEventModel>> LearnedEventModel::Train(
    const std::vector<FrameFeatures>& features,
    const std::vector<std::vector<std::vector<int>>>& labels, const LearnedTrainingOptions& options,
    LearnedTrainingSummary* summary) {
  TL_RETURN_IF_ERROR(options.Validate());
  if (features.size() != labels.size())
    return InvalidArgument("learned training: one label set per match needed");
  const int nf = static_cast<int>(FrameFeatureNames().size());
  auto impl = std::make_unique<Impl>();
  LearnedTrainingSummary s;
  for (int h = 0; h < kNumLearnedHeads; ++h) {
    const int classes = static_cast<int>(LearnedClasses(static_cast<LearnedHead>(h)).size()) + 1;
    std::vector<int> keep_row;
    std::vector<std::pair<size_t, size_t>> rows;  // (match, row)
    long negatives = 0;
    for (size_t m = 0; m < features.size(); ++m) {
      if (labels[m].size() != kNumLearnedHeads || labels[m][h].size() != features[m].rows.size())
        return InvalidArgument(
            fmt::format("learned training: match {}: one label per row needed", m));
      for (size_t r = 0; r < features[m].rows.size(); ++r) {
        const int l = labels[m][h][r];
        if (l < 0 || l >= classes)
          return InvalidArgument(fmt::format("learned training: label {} out of range", l));
        if (l == 0 && (negatives++ % options.negative_stride) != 0) continue;
        rows.emplace_back(m, r);
      }
    }
    std::vector<int> counts(static_cast<size_t>(classes), 0);
    cv::Mat x(static_cast<int>(rows.size()), nf, CV_32F);
    cv::Mat y(static_cast<int>(rows.size()), 1, CV_32S);
    for (size_t k = 0; k < rows.size(); ++k) {
      const auto& row = features[rows[k].first].rows[rows[k].second];
      if (static_cast<int>(row.size()) != nf)
        return InvalidArgument("learned training: feature row of the wrong length");
      for (int j = 0; j < nf; ++j)
        x.at<float>(static_cast<int>(k), j) = row[static_cast<size_t>(j)];
      const int l = labels[rows[k].first][h][rows[k].second];
      y.at<int>(static_cast<int>(k)) = l;
      ++counts[static_cast<size_t>(l)];
    }
    if (counts[0] == 0)
      return Degenerate(
          fmt::format("learned training: head {}: no frames without an event", HeadName(h)));
    // Class priors by inverse frequency, over the classes present (OpenCV
    // orders them by label).
    std::vector<float> priors;
    std::vector<double> weights(static_cast<size_t>(classes), 0);
    int present = 0;
    for (int c = 0; c < classes; ++c) {
      if (counts[static_cast<size_t>(c)] == 0) continue;
      ++present;
      weights[static_cast<size_t>(c)] =
          static_cast<double>(counts[0]) / counts[static_cast<size_t>(c)];
      priors.push_back(static_cast<float>(weights[static_cast<size_t>(c)]));
    }
    if (present < 2)
      return Degenerate(fmt::format("learned training: head {}: no event frames", HeadName(h)));
    try {
      auto& f = impl->forest[h];
      f = cv::ml::RTrees::create();
      f->setMaxDepth(options.max_depth);
      f->setMinSampleCount(options.min_samples);
      f->setPriors(cv::Mat(priors, true).reshape(1, 1));
      f->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER, options.trees, 0));
      cv::setRNGSeed(static_cast<int>(options.seed));
      f->train(cv::ml::TrainData::create(x, cv::ml::ROW_SAMPLE, y));
    } catch (const cv::Exception& e) {
      return InternalError(std::string("learned training: OpenCV: ") + e.what());
    }
    s.rows += static_cast<int>(rows.size());
    s.class_counts.push_back(counts);
    s.priors.push_back(weights);
  }
  if (summary) *summary = s;
  return std::unique_ptr<LearnedEventModel>(new LearnedEventModel(std::move(impl)));
}

std::vector<std::vector<std::vector<float>>> LearnedEventModel::Probabilities(
    const FrameFeatures& f) const {
  std::vector<std::vector<std::vector<float>>> out(kNumLearnedHeads);
  const int nf = static_cast<int>(FrameFeatureNames().size());
  if (f.rows.empty()) return out;
  cv::Mat x(static_cast<int>(f.rows.size()), nf, CV_32F);
  for (size_t r = 0; r < f.rows.size(); ++r)
    for (int j = 0; j < nf; ++j)
      x.at<float>(static_cast<int>(r), j) = f.rows[r][static_cast<size_t>(j)];
  for (int h = 0; h < kNumLearnedHeads; ++h) {
    const size_t classes = LearnedClasses(static_cast<LearnedHead>(h)).size() + 1;
    cv::Mat votes;
    impl_->forest[h]->getVotes(x, votes, 0);
    out[h].assign(f.rows.size(), std::vector<float>(classes, 0));
    for (size_t r = 0; r < f.rows.size(); ++r) {
      double total = 0;
      for (int c = 0; c < votes.cols; ++c) total += votes.at<int>(static_cast<int>(r) + 1, c);
      if (total <= 0) continue;
      for (int c = 0; c < votes.cols; ++c) {
        const int label = votes.at<int>(0, c);
        if (label < 0 || static_cast<size_t>(label) >= classes) continue;
        out[h][r][static_cast<size_t>(label)] =
            static_cast<float>(votes.at<int>(static_cast<int>(r) + 1, c) / total);
      }
    }
  }
  return out;
}

Status LearnedEventModel::Save(const std::filesystem::path& path, const OrderedJson& card) const {
  TL_RETURN_IF_ERROR(EnsureDirectory(path.parent_path().empty() ? "." : path.parent_path()));
  try {
    cv::FileStorage fs(path.string(), cv::FileStorage::WRITE);
    if (!fs.isOpened()) return IoError(path.string() + ": cannot write the model");
    fs << "touchline_learned_events" << 1;
    fs << "features" << static_cast<int>(FrameFeatureNames().size());
    for (int h = 0; h < kNumLearnedHeads; ++h) {
      fs << HeadName(h) << "{"
         << "format" << 3;
      impl_->forest[h]->write(fs);
      fs << "}";
      fs << (std::string("thresholds_") + HeadName(h))
         << decode_.thresholds[static_cast<size_t>(h)];
    }
    fs << "nms_s" << decode_.nms_s;
  } catch (const cv::Exception& e) {
    return IoError(fmt::format("{}: cannot write the model: {}", path.string(), e.what()));
  }
  OrderedJson c = card;
  c["model"] = path.filename().string();
  c["kind"] = "learned event engine: per-frame sliding-window features, two OpenCV ml RTrees heads";
  c["features"] = FrameFeatureNames();
  for (int h = 0; h < kNumLearnedHeads; ++h) {
    std::vector<std::string> names = {"none"};
    for (auto t : LearnedClasses(static_cast<LearnedHead>(h))) names.emplace_back(ToString(t));
    c["classes"][HeadName(h)] = names;
    c["thresholds"][HeadName(h)] = decode_.thresholds[static_cast<size_t>(h)];
  }
  c["nms_s"] = decode_.nms_s;
  return WriteFileAtomic(path.string() + ".card.json", c.dump(2) + "\n");
}

Result<std::unique_ptr<LearnedEventModel>> LearnedEventModel::Load(
    const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) return NotFound(path.string() + ": no such model file");
  const std::filesystem::path card_path = path.string() + ".card.json";
  if (std::filesystem::exists(card_path)) {
    TL_ASSIGN_OR_RETURN(Json card, ReadJsonFile(card_path));
    if (!card.contains("features") || card["features"] != Json(FrameFeatureNames()))
      return InvalidArgument(card_path.string() +
                             ": field 'features': not the features this build computes");
  }
  auto impl = std::make_unique<Impl>();
  LearnedDecodeOptions decode = DefaultLearnedDecode();
  try {
    cv::FileStorage fs(path.string(), cv::FileStorage::READ);
    if (!fs.isOpened() || fs["touchline_learned_events"].empty())
      return ParseError(path.string() + ": not a Touchline learned event model");
    if (static_cast<int>(fs["features"]) != static_cast<int>(FrameFeatureNames().size()))
      return InvalidArgument(path.string() +
                             ": field 'features': not the features this build computes");
    for (int h = 0; h < kNumLearnedHeads; ++h) {
      auto node = fs[HeadName(h)];
      if (node.empty())
        return ParseError(fmt::format("{}: no '{}' forest", path.string(), HeadName(h)));
      impl->forest[h] = cv::ml::RTrees::create();
      impl->forest[h]->read(node);
      if (!impl->forest[h]->isTrained() ||
          impl->forest[h]->getVarCount() != static_cast<int>(FrameFeatureNames().size()))
        return ParseError(
            fmt::format("{}: '{}' is not a trained forest", path.string(), HeadName(h)));
      std::vector<double> th;
      fs[std::string("thresholds_") + HeadName(h)] >> th;
      decode.thresholds[static_cast<size_t>(h)] = th;
    }
    fs["nms_s"] >> decode.nms_s;
  } catch (const cv::Exception& e) {
    return ParseError(
        fmt::format("{}: not a Touchline learned event model: {}", path.string(), e.what()));
  }
  if (auto s = decode.Validate(); !s) return ParseError(path.string() + ": " + s.error().message);
  std::unique_ptr<LearnedEventModel> model(new LearnedEventModel(std::move(impl)));
  model->set_decode(std::move(decode));
  return model;
}

namespace {

struct Moment {
  EventType type = EventType::kPass;
  size_t frame = 0;  // Index into data.frames.
  double p = 0;
  int actor = -1;
};

bool IsKick(EventType t) {
  return t == EventType::kPass || t == EventType::kShot || t == EventType::kBallOut;
}

}  // namespace

Result<std::vector<Event>> DecodeLearnedEvents(
    const TrackingData& data, const FrameFeatures& features,
    const std::vector<std::vector<std::vector<float>>>& probabilities,
    const LearnedDecodeOptions& options) {
  TL_RETURN_IF_ERROR(options.Validate());
  if (probabilities.size() != kNumLearnedHeads)
    return InvalidArgument("learned decoding: probabilities for both heads needed");
  FeatureContext ctx(data);
  auto T = [&](size_t i) { return data.frames[i].time_s; };
  std::vector<Moment> moments;
  for (int h = 0; h < kNumLearnedHeads; ++h) {
    const auto& classes = LearnedClasses(static_cast<LearnedHead>(h));
    const auto& probs = probabilities[static_cast<size_t>(h)];
    if (probs.size() != features.frames.size())
      return InvalidArgument("learned decoding: one probability row per feature row needed");
    // Candidates: the most likely event class of a frame, above its threshold.
    std::vector<Moment> cand;
    for (size_t r = 0; r < probs.size(); ++r) {
      size_t best = 0;
      for (size_t c = 1; c < probs[r].size() && c <= classes.size(); ++c)
        if (best == 0 || probs[r][c] > probs[r][best]) best = c;
      if (best == 0 || probs[r][best] < options.thresholds[static_cast<size_t>(h)][best]) continue;
      cand.push_back(Moment{classes[best - 1], features.frames[r], probs[r][best], -1});
    }
    // Non-maximum suppression in time: the strongest peak wins its window.
    std::vector<size_t> order(cand.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return cand[a].p > cand[b].p; });
    std::vector<bool> gone(cand.size(), false);
    for (size_t oi = 0; oi < order.size(); ++oi) {
      const size_t a = order[oi];
      if (gone[a]) continue;
      moments.push_back(cand[a]);
      for (size_t b = a; b-- > 0 && T(cand[a].frame) - T(cand[b].frame) <= options.nms_s;)
        gone[b] = true;
      for (size_t b = a + 1;
           b < cand.size() && T(cand[b].frame) - T(cand[a].frame) <= options.nms_s; ++b)
        gone[b] = true;
    }
  }
  std::stable_sort(moments.begin(), moments.end(),
                   [&](const Moment& a, const Moment& b) { return a.frame < b.frame; });
  for (size_t k = 0; k < moments.size(); ++k) {
    Moment& m = moments[k];
    m.actor = ctx.Nearest(m.frame);
    // The kicker is the player who had the ball: the carrier of a reception
    // just before (1 s) who is still within reach, even when another player
    // is nearer the ball at the kick.
    if (!IsKick(m.type)) continue;
    for (size_t j = k; j-- > 0 && T(m.frame) - T(moments[j].frame) <= 1.0;) {
      if (moments[j].type != EventType::kCarry) continue;
      auto b = ctx.Ball(m.frame);
      const PlayerState* p = ctx.Player(m.frame, moments[j].actor);
      if (b && p && std::hypot(p->x_m - b->x, p->y_m - b->y) <= kControlRadiusM)
        m.actor = moments[j].actor;
      break;
    }
  }

  auto base = [&](EventType type, size_t a, size_t b, int player, double confidence) {
    Event e;
    e.type = type;
    e.start_s = T(a);
    e.end_s = T(b);
    e.start_frame = data.frames[a].frame;
    e.end_frame = data.frames[b].frame;
    e.period = data.frames[a].period;
    if (player >= 0) {
      e.team = data.players[static_cast<size_t>(player)].team;
      e.player = data.players[static_cast<size_t>(player)].id;
    }
    if (auto p = ctx.Ball(a)) {
      e.start_x_m = p->x;
      e.start_y_m = p->y;
    }
    if (auto p = ctx.Ball(b)) {
      e.end_x_m = p->x;
      e.end_y_m = p->y;
    }
    e.confidence = std::clamp(confidence, 0.0, 1.0);
    e.source = EventSource::kLearned;
    return e;
  };
  auto team_of = [&](int player) { return data.players[static_cast<size_t>(player)].team; };
  auto is_dead_marker = [](EventType t) { return t == EventType::kGoal || IsRestart(t); };
  std::vector<Event> out;
  for (size_t k = 0; k < moments.size(); ++k) {
    const Moment& m = moments[k];
    if (m.actor < 0) continue;
    // The next reception (carry) before play stops, and what lies between.
    std::optional<size_t> next_carry;
    bool goal_follows = false;
    for (size_t j = k + 1; j < moments.size(); ++j) {
      if (moments[j].type == EventType::kGoal) goal_follows = true;
      // A restart at the kick itself (the set piece is the kick) does not
      // end the kick's play.
      if (IsRestart(moments[j].type) && T(moments[j].frame) - T(m.frame) <= options.nms_s) continue;
      if (is_dead_marker(moments[j].type) || moments[j].type == EventType::kBallOut) break;
      if (moments[j].type == EventType::kCarry && moments[j].actor >= 0) {
        next_carry = j;
        break;
      }
      if (IsKick(moments[j].type) && m.type != EventType::kCarry) break;
    }
    switch (m.type) {
      case EventType::kCarry: {
        // Ends just before the next moment.
        size_t end = m.frame;
        if (k + 1 < moments.size() && moments[k + 1].frame > m.frame)
          end = moments[k + 1].frame - 1;
        out.push_back(base(EventType::kCarry, m.frame, end, m.actor, m.p));
        // A possession change without a kick between: ball lost + recovery.
        if (k > 0) {
          const Moment& prev = moments[k - 1];
          if (prev.type == EventType::kCarry && prev.actor >= 0 &&
              team_of(prev.actor) != team_of(m.actor)) {
            const size_t before = m.frame > 0 ? m.frame - 1 : m.frame;
            out.push_back(
                base(EventType::kBallLost, before, m.frame, prev.actor, std::min(prev.p, m.p)));
            out.push_back(
                base(EventType::kRecovery, m.frame, m.frame, m.actor, std::min(prev.p, m.p)));
          }
        }
        break;
      }
      case EventType::kPass: {
        if (next_carry) {
          const Moment& r = moments[*next_carry];
          if (r.actor == m.actor) break;  // A touch of his own carry, not a pass.
          Event e = base(EventType::kPass, m.frame, r.frame, m.actor, std::min(m.p, r.p));
          if (e.start_x_m && e.end_x_m)
            e.pass_type =
                PassTypeForLength(std::hypot(*e.end_x_m - *e.start_x_m, *e.end_y_m - *e.start_y_m));
          if (team_of(r.actor) == team_of(m.actor)) {
            e.outcome = Outcome::kSuccess;
            e.receiver = data.players[static_cast<size_t>(r.actor)].id;
            out.push_back(e);
          } else {
            e.outcome = Outcome::kFailure;
            out.push_back(e);
            out.push_back(
                base(EventType::kInterception, r.frame, r.frame, r.actor, std::min(m.p, r.p)));
          }
        } else {
          Event e = base(EventType::kPass, m.frame, m.frame, m.actor, m.p);
          e.outcome = Outcome::kFailure;
          out.push_back(e);
        }
        break;
      }
      case EventType::kShot: {
        Event e = base(EventType::kShot, m.frame, m.frame, m.actor, m.p);
        e.outcome = goal_follows ? Outcome::kSuccess : Outcome::kFailure;
        out.push_back(e);
        if (!goal_follows && next_carry &&
            team_of(moments[*next_carry].actor) != team_of(m.actor)) {
          const Moment& r = moments[*next_carry];
          out.push_back(base(EventType::kRecovery, r.frame, r.frame, r.actor, std::min(m.p, r.p)));
        }
        break;
      }
      case EventType::kGoal: {
        // The scorer: the last kick before it (within 5 s).
        int scorer = -1;
        for (size_t j = k; j-- > 0 && T(m.frame) - T(moments[j].frame) <= 5.0;) {
          if (IsKick(moments[j].type)) {
            scorer = moments[j].actor;
            break;
          }
        }
        out.push_back(base(EventType::kGoal, m.frame, m.frame, scorer, m.p));
        break;
      }
      default:  // Ball out and the restarts: the actor at that frame.
        out.push_back(base(m.type, m.frame, m.frame, m.actor, m.p));
        break;
    }
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Event& a, const Event& b) { return a.start_s < b.start_s; });
  return out;
}

Result<std::vector<Event>> DetectEventsLearned(const TrackingData& data,
                                               const LearnedEventModel& model) {
  TL_RETURN_IF_ERROR(ValidateTrackingData(data));
  const FrameFeatures f = ComputeFrameFeatures(data);
  return DecodeLearnedEvents(data, f, model.Probabilities(f), model.decode());
}

}  // namespace touchline::events
