// Rule engine on hand-made tracking snippets whose events are known by
// construction: a pass, an interception, a fly-by that is no touch, a throw-in
// after the ball goes out over the touchline, a shot and goal followed by the
// kick-off, a corner and a goal kick; plus option validation.
#include "touchline/events/rule_engine.h"

#include <gtest/gtest.h>

#include <cmath>

namespace touchline::events {
namespace {

// A scene at 25 fps: static players and a piecewise-linear ball path.
struct Key {
  double t, x, y;
  bool missing = false;
};

class Scene {
 public:
  Scene() {
    // Goalkeepers fix the directions: home defends x = 0, attacks x = 105.
    Add("HGK", TeamSide::kHome, PlayerRole::kGoalkeeper, 1, 34);
    Add("AGK", TeamSide::kAway, PlayerRole::kGoalkeeper, 104, 34);
  }
  int Add(std::string id, TeamSide team, PlayerRole role, double x, double y) {
    data_.players.push_back({id, id, team, role});
    pos_.push_back({x, y});
    return static_cast<int>(data_.players.size()) - 1;
  }
  void Ball(std::vector<Key> keys) { keys_ = std::move(keys); }
  TrackingData Build() const {
    TrackingData d = data_;
    d.source = "scene";
    const double end = keys_.back().t;
    for (int i = 0; i * 0.04 <= end + 1e-9; ++i) {
      TrackingFrame f;
      f.frame = i;
      f.time_s = i * 0.04;
      for (size_t p = 0; p < pos_.size(); ++p)
        f.players.push_back({static_cast<int>(p), pos_[p].first, pos_[p].second, 0});
      for (size_t k = 0; k + 1 < keys_.size(); ++k) {
        const Key& a = keys_[k];
        const Key& b = keys_[k + 1];
        if (f.time_s + 1e-9 >= a.t && f.time_s <= b.t + 1e-9) {
          if (!a.missing) {
            const double u = b.t > a.t ? (f.time_s - a.t) / (b.t - a.t) : 0;
            f.ball = BallState{a.x + u * (b.x - a.x), a.y + u * (b.y - a.y)};
          }
          break;
        }
      }
      d.frames.push_back(f);
    }
    ComputeSpeeds(d);
    InferAttackDirections(d);
    return d;
  }

 private:
  TrackingData data_;
  std::vector<std::pair<double, double>> pos_;
  std::vector<Key> keys_;
};

std::vector<Event> Detect(const Scene& scene, const RuleEngineOptions& options = {}) {
  auto summary = DetectEventsByRules(scene.Build(), options);
  EXPECT_TRUE(summary) << summary.error().ToString();
  return summary ? summary->events : std::vector<Event>{};
}

std::vector<const Event*> OfType(const std::vector<Event>& events, EventType type) {
  std::vector<const Event*> out;
  for (const auto& e : events)
    if (e.type == type) out.push_back(&e);
  return out;
}
// The pointers point into `events`: a temporary would be gone before they
// are read (Clang's AddressSanitizer caught a test doing so).
std::vector<const Event*> OfType(std::vector<Event>&& events, EventType type) = delete;

TEST(RuleEngine, PassBetweenTeamMates) {
  Scene s;
  s.Add("H1", TeamSide::kHome, PlayerRole::kOutfield, 40, 34);
  s.Add("H2", TeamSide::kHome, PlayerRole::kOutfield, 60, 34);
  s.Add("A1", TeamSide::kAway, PlayerRole::kOutfield, 50, 20);
  // Held by H1 for 1 s, kicked at 20 m/s, held by H2 for 1 s.
  s.Ball({{0, 40, 34}, {1, 40, 34}, {2, 60, 34}, {3, 60, 34}});
  auto events = Detect(s);
  auto passes = OfType(events, EventType::kPass);
  ASSERT_EQ(passes.size(), 1u);
  EXPECT_EQ(passes[0]->player, "H1");
  EXPECT_EQ(passes[0]->receiver, "H2");
  EXPECT_EQ(passes[0]->outcome, Outcome::kSuccess);
  EXPECT_EQ(passes[0]->pass_type, PassType::kMedium);
  EXPECT_NEAR(passes[0]->start_s, 1.0, 0.08);
  EXPECT_NEAR(passes[0]->end_s, 2.0, 0.08);
  EXPECT_GT(passes[0]->confidence, 0.5);
  // The data starts with the ball in H1's control away from the centre
  // spot: open play (an excerpt from mid-match), no kick-off.
  EXPECT_TRUE(OfType(events, EventType::kKickOff).empty());
  auto carries = OfType(events, EventType::kCarry);
  ASSERT_GE(carries.size(), 1u);
  EXPECT_EQ(carries.back()->player, "H2");
  EXPECT_TRUE(OfType(events, EventType::kRecovery).empty());
}

// Tracking from video: a camera that sees the pitch 20 px per metre across
// and 6 px per metre in depth, players' boxes 36 px high (1.8 m: 20 px per
// metre at their distance), and the ball's pitch position 4 m off in depth
// (a broadcast calibration's depth error) while its image position is right.
TrackingData SeenFromVideo(TrackingData d, double ball_depth_error_m) {
  auto image = [](double x, double y, double h) {
    return ImagePosition{400 + 20 * (x - 50), 200 + 6 * (y - 34), h};
  };
  for (auto& f : d.frames) {
    for (auto& p : f.players) p.image = image(p.x_m, p.y_m, 36);
    if (f.ball) {
      f.ball->image = image(f.ball->x_m, f.ball->y_m, 0);
      f.ball->y_m += ball_depth_error_m;
    }
  }
  return d;
}

TEST(RuleEngine, KickOffAtThePeriodStartOnlyFromTheCentreSpot) {
  Scene s;
  s.Add("H1", TeamSide::kHome, PlayerRole::kOutfield, 52.5, 34);
  s.Add("H2", TeamSide::kHome, PlayerRole::kOutfield, 45, 30);
  s.Ball({{0, 52.5, 34}, {1, 52.5, 34}, {1.5, 45, 30}, {2.5, 45, 30}});
  const auto events = Detect(s);
  auto kickoffs = OfType(events, EventType::kKickOff);
  ASSERT_EQ(kickoffs.size(), 1u);
  EXPECT_EQ(kickoffs[0]->player, "H1");
  EXPECT_GT(kickoffs[0]->confidence, 0.9);
}

TEST(RuleEngine, ControlFromVideoIsJudgedInTheImage) {
  Scene s;
  s.Add("H1", TeamSide::kHome, PlayerRole::kOutfield, 40, 34);
  s.Add("H2", TeamSide::kHome, PlayerRole::kOutfield, 60, 34);
  s.Add("A1", TeamSide::kAway, PlayerRole::kOutfield, 50, 20);
  s.Ball({{0, 40, 34}, {1, 40, 34}, {2, 60, 34}, {3, 60, 34}});
  const TrackingData video = SeenFromVideo(s.Build(), 4.0);
  auto found = DetectEventsByRules(video, {});
  ASSERT_TRUE(found) << found.error().ToString();
  auto passes = OfType(found->events, EventType::kPass);
  ASSERT_EQ(passes.size(), 1u);
  EXPECT_EQ(passes[0]->player, "H1");
  EXPECT_EQ(passes[0]->receiver, "H2");
  EXPECT_NEAR(passes[0]->start_s, 1.0, 0.08);
  EXPECT_NEAR(passes[0]->end_s, 2.0, 0.08);
  // The same data judged on the pitch alone: the ball is 4 m from everyone.
  RuleEngineOptions pitch_only;
  pitch_only.image_control = false;
  auto blind = DetectEventsByRules(video, pitch_only);
  ASSERT_TRUE(blind) << blind.error().ToString();
  EXPECT_EQ(blind->control_segments, 0);
  EXPECT_TRUE(OfType(blind->events, EventType::kPass).empty());
}

TEST(RuleEngine, FlyByFromVideoIsNoTouch) {
  // A pass from H1 to H2 flies 0.5 m past A1 at 30 m/s: in the image it is
  // within reach of A1 but moving fast relative to him, with no kink.
  Scene s;
  s.Add("H1", TeamSide::kHome, PlayerRole::kOutfield, 40, 34);
  s.Add("H2", TeamSide::kHome, PlayerRole::kOutfield, 70, 34);
  s.Add("A1", TeamSide::kAway, PlayerRole::kOutfield, 55, 34.5);
  s.Ball({{0, 40, 34}, {1, 40, 34}, {2, 70, 34}, {3, 70, 34}});
  auto found = DetectEventsByRules(SeenFromVideo(s.Build(), 4.0), {});
  ASSERT_TRUE(found) << found.error().ToString();
  auto passes = OfType(found->events, EventType::kPass);
  ASSERT_EQ(passes.size(), 1u);
  EXPECT_EQ(passes[0]->receiver, "H2");
  EXPECT_EQ(passes[0]->outcome, Outcome::kSuccess);
  EXPECT_TRUE(OfType(found->events, EventType::kInterception).empty());
  EXPECT_GT(found->flybys_rejected, 0);
}

TEST(RuleEngine, InterceptionAndFlyBy) {
  Scene s;
  s.Add("H1", TeamSide::kHome, PlayerRole::kOutfield, 40, 34);
  s.Add("H2", TeamSide::kHome, PlayerRole::kOutfield, 70, 34);
  // A1 stands 0.5 m off the path of the first pass (a fly-by at 30 m/s);
  // A2 stops the second one.
  s.Add("A1", TeamSide::kAway, PlayerRole::kOutfield, 50, 34.5);
  s.Add("A2", TeamSide::kAway, PlayerRole::kOutfield, 60, 40);
  s.Add("A3", TeamSide::kAway, PlayerRole::kOutfield, 90, 20);  // Goal-side: no through ball.
  s.Ball({{0, 40, 34}, {1, 40, 34}, {2, 70, 34}, {3, 70, 34}, {3.5, 60, 40}, {4.5, 60, 40}});
  auto events = Detect(s);
  auto passes = OfType(events, EventType::kPass);
  ASSERT_EQ(passes.size(), 2u);
  EXPECT_EQ(passes[0]->receiver, "H2");
  EXPECT_EQ(passes[0]->outcome, Outcome::kSuccess);
  EXPECT_EQ(passes[0]->pass_type, PassType::kLong);
  EXPECT_EQ(passes[1]->player, "H2");
  EXPECT_EQ(passes[1]->outcome, Outcome::kFailure);
  auto interceptions = OfType(events, EventType::kInterception);
  ASSERT_EQ(interceptions.size(), 1u);
  EXPECT_EQ(interceptions[0]->player, "A2");
  EXPECT_EQ(interceptions[0]->team, TeamSide::kAway);
  for (const auto& e : events) EXPECT_NE(e.player, "A1") << ToString(e.type);
}

TEST(RuleEngine, BallOutOverTouchlineThenThrowIn) {
  Scene s;
  s.Add("H1", TeamSide::kHome, PlayerRole::kOutfield, 40, 60);
  s.Add("A1", TeamSide::kAway, PlayerRole::kOutfield, 50, 68.5);
  s.Add("A2", TeamSide::kAway, PlayerRole::kOutfield, 52, 55);
  s.Ball({{0, 40, 60},
          {1, 40, 60},
          {1.5, 45, 70},
          {1.6, 45, 70, true},
          {4, 50, 68.5},
          {5, 50, 68.5},
          {5.5, 52, 55},
          {6.5, 52, 55}});
  auto events = Detect(s);
  auto outs = OfType(events, EventType::kBallOut);
  ASSERT_EQ(outs.size(), 1u);
  EXPECT_EQ(outs[0]->team, TeamSide::kHome);
  EXPECT_NEAR(outs[0]->start_s, 1.0, 0.08);  // The touch that sent it out.
  ASSERT_TRUE(outs[0]->end_y_m);
  EXPECT_NEAR(*outs[0]->end_y_m, 68, 0.5);  // Where it crossed the line.
  auto throws = OfType(events, EventType::kThrowIn);
  ASSERT_EQ(throws.size(), 1u);
  EXPECT_EQ(throws[0]->player, "A1");
  EXPECT_NEAR(throws[0]->start_s, 5.0, 0.08);  // Taken when the ball leaves the taker.
  auto passes = OfType(events, EventType::kPass);
  ASSERT_EQ(passes.size(), 1u);
  EXPECT_EQ(passes[0]->receiver, "A2");
}

TEST(RuleEngine, ShotGoalKickOff) {
  Scene s;
  s.Add("H1", TeamSide::kHome, PlayerRole::kOutfield, 88, 30);
  s.Add("A1", TeamSide::kAway, PlayerRole::kOutfield, 52.5, 34);
  s.Add("A2", TeamSide::kAway, PlayerRole::kOutfield, 45, 30);
  // 25 m/s towards the goal mouth, over the line 1 m inside the post.
  s.Ball({{0, 88, 30},
          {1, 88, 30},
          {1.7, 105.5, 36},
          {1.8, 105.5, 36, true},
          {10, 52.5, 34},
          {11, 52.5, 34},
          {11.5, 45, 30},
          {12.5, 45, 30}});
  auto events = Detect(s);
  auto shots = OfType(events, EventType::kShot);
  ASSERT_EQ(shots.size(), 1u);
  EXPECT_EQ(shots[0]->player, "H1");
  EXPECT_EQ(shots[0]->outcome, Outcome::kSuccess);
  auto goals = OfType(events, EventType::kGoal);
  ASSERT_EQ(goals.size(), 1u);
  EXPECT_EQ(goals[0]->team, TeamSide::kHome);
  EXPECT_GT(goals[0]->start_s, shots[0]->start_s);
  auto kickoffs = OfType(events, EventType::kKickOff);
  // Only the one after the goal: the data starts in open play, H1 on the ball
  // 16 m from goal.
  ASSERT_EQ(kickoffs.size(), 1u);
  EXPECT_EQ(kickoffs[0]->team, TeamSide::kAway);
  EXPECT_GT(kickoffs[0]->confidence, 0.9);  // At the centre spot.
  EXPECT_TRUE(OfType(events, EventType::kBallOut).empty());
}

TEST(RuleEngine, CornerAfterDefenderAndGoalKickAfterAttacker) {
  Scene s;
  s.Add("H1", TeamSide::kHome, PlayerRole::kOutfield, 92, 12);
  s.Add("A1", TeamSide::kAway, PlayerRole::kOutfield, 100, 12);
  s.Add("H2", TeamSide::kHome, PlayerRole::kOutfield, 105.3, 0.3);  // At the corner flag.
  s.Add("H3", TeamSide::kHome, PlayerRole::kOutfield, 95, 30);
  s.Add("A2", TeamSide::kAway, PlayerRole::kOutfield, 99.5, 30);  // Goal-area line.
  s.Add("A3", TeamSide::kAway, PlayerRole::kOutfield, 80, 30);
  // A1 (away defends x = 105) clears it over his own goal line wide of the
  // post: corner to home. Then H3 kicks it over, wide: goal kick to away.
  s.Ball({{0, 100, 12},
          {1, 100, 12},
          {1.3, 106, 8},
          {1.4, 106, 8, true},
          {4, 105.3, 0.3},
          {5, 105.3, 0.3},
          {6, 95, 30},
          {7, 95, 30},
          {7.4, 106, 50},
          {7.5, 106, 50, true},
          {10, 99.5, 30},
          {11, 99.5, 30},
          {12, 80, 30},
          {13, 80, 30}});
  auto events = Detect(s);
  auto corners = OfType(events, EventType::kCorner);
  ASSERT_EQ(corners.size(), 1u);
  EXPECT_EQ(corners[0]->team, TeamSide::kHome);
  EXPECT_GT(corners[0]->confidence, 0.8);  // Consistent: a defender touched last.
  auto kicks = OfType(events, EventType::kGoalKick);
  ASSERT_EQ(kicks.size(), 1u);
  EXPECT_EQ(kicks[0]->team, TeamSide::kAway);
  EXPECT_EQ(kicks[0]->player, "A2");
  EXPECT_EQ(OfType(events, EventType::kBallOut).size(), 2u);
  EXPECT_TRUE(OfType(events, EventType::kGoal).empty());
}

TEST(RuleEngine, SpansAndOrder) {
  Scene s;
  s.Add("H1", TeamSide::kHome, PlayerRole::kOutfield, 40, 34);
  s.Add("H2", TeamSide::kHome, PlayerRole::kOutfield, 60, 34);
  s.Ball({{0, 40, 34}, {1, 40, 34}, {2, 60, 34}, {3, 60, 34}});
  auto summary = DetectEventsByRules(s.Build());
  ASSERT_TRUE(summary);
  for (size_t i = 1; i < summary->events.size(); ++i)
    EXPECT_LE(summary->events[i - 1].start_s, summary->events[i].start_s);
  int in_play = 0, possession = 0;
  for (const auto& span : summary->spans) {
    if (span.kind == SpanKind::kBallInPlay) ++in_play;
    if (span.kind == SpanKind::kPossession) {
      ++possession;
      EXPECT_EQ(span.team, TeamSide::kHome);
    }
  }
  EXPECT_EQ(in_play, 1);
  EXPECT_EQ(possession, 1);
}

TEST(RuleEngine, Degenerate) {
  Scene s;
  s.Ball({{0, 0, 0, true}, {2, 0, 0, true}});  // No ball at all.
  auto summary = DetectEventsByRules(s.Build());
  ASSERT_TRUE(summary);
  EXPECT_TRUE(summary->events.empty());
  TrackingData empty;
  auto none = DetectEventsByRules(empty);
  ASSERT_TRUE(none);
  EXPECT_TRUE(none->events.empty());
}

TEST(RuleEngine, InvalidInput) {
  RuleEngineOptions o;
  o.control_radius_m = 0;
  auto r = DetectEventsByRules(TrackingData{}, o);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("control_radius_m"), std::string::npos);
  o = {};
  o.min_confidence = 2;
  EXPECT_FALSE(o.Validate());
  TrackingData bad;
  bad.source = "bad";
  bad.frames.resize(2);
  bad.frames[0].time_s = 1;
  bad.frames[1].time_s = 1;  // Not increasing.
  auto v = DetectEventsByRules(bad);
  ASSERT_FALSE(v);
  EXPECT_NE(v.error().message.find("bad: frame"), std::string::npos);
}

}  // namespace
}  // namespace touchline::events
