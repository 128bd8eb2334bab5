// The tracking model: speeds from positions and times, attacking
// directions inferred from the goalkeepers, and validation messages.
#include "touchline/events/tracking_data.h"

#include <gtest/gtest.h>

namespace touchline::events {
namespace {

TrackingData TwoKeepers(double home_gk_x, double away_gk_x) {
  TrackingData d;
  d.source = "t";
  d.players = {{"h", "h", TeamSide::kHome, PlayerRole::kGoalkeeper},
               {"a", "a", TeamSide::kAway, PlayerRole::kGoalkeeper}};
  for (int i = 0; i < 5; ++i) {
    TrackingFrame f;
    f.frame = i;
    f.time_s = i * 0.5;  // 2 Hz: speeds must use the times, not a nominal rate.
    f.players = {{0, home_gk_x + i * 1.0, 34, 0}, {1, away_gk_x, 34, 0}};
    d.frames.push_back(f);
  }
  return d;
}

TEST(TrackingData, SpeedsFromTimes) {
  TrackingData d = TwoKeepers(5, 100);
  ComputeSpeeds(d);
  EXPECT_NEAR(d.frames[2].players[0].speed_mps, 2.0, 1e-9);  // 1 m per 0.5 s.
  EXPECT_NEAR(d.frames[0].players[0].speed_mps, 2.0, 1e-9);
  EXPECT_NEAR(d.frames[2].players[1].speed_mps, 0.0, 1e-9);
}

TEST(TrackingData, DirectionsFromGoalkeepers) {
  TrackingData d = TwoKeepers(5, 100);
  InferAttackDirections(d);
  EXPECT_EQ(d.Direction(TeamSide::kHome, 1), AttackDirection::kLeftToRight);
  EXPECT_EQ(d.Direction(TeamSide::kAway, 1), AttackDirection::kRightToLeft);
  TrackingData e = TwoKeepers(100, 5);
  InferAttackDirections(e);
  EXPECT_EQ(e.Direction(TeamSide::kHome, 1), AttackDirection::kRightToLeft);
  // Stated directions are kept.
  TrackingData m = TwoKeepers(100, 5);
  m.periods = {{1, AttackDirection::kLeftToRight, true}};
  InferAttackDirections(m);
  EXPECT_EQ(m.Direction(TeamSide::kHome, 1), AttackDirection::kLeftToRight);
}

TEST(TrackingData, InvalidInput) {
  TrackingData d = TwoKeepers(5, 100);
  EXPECT_TRUE(ValidateTrackingData(d));
  d.frames[3].time_s = d.frames[2].time_s;
  auto r = ValidateTrackingData(d);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("t: frame 3"), std::string::npos) << r.error().message;
  d = TwoKeepers(5, 100);
  d.frames[1].players[0].player = 7;
  EXPECT_FALSE(ValidateTrackingData(d));
  d = TwoKeepers(5, 100);
  d.pitch_width_m = 200;
  EXPECT_FALSE(ValidateTrackingData(d));
}

}  // namespace
}  // namespace touchline::events
