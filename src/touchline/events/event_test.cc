// Event vocabulary (every enum round-trips through ToString/FromString),
// events.json round trip, and malformed events.json naming the field.
#include "touchline/events/event.h"

#include <gtest/gtest.h>

namespace touchline::events {
namespace {

TEST(EventEnums, RoundTrip) {
  for (int i = 0; i < kNumEventTypes; ++i) {
    const auto t = static_cast<EventType>(i);
    auto back = EventTypeFromString(ToString(t));
    ASSERT_TRUE(back) << ToString(t);
    EXPECT_EQ(*back, t);
  }
  for (auto p : {PassType::kShort, PassType::kMedium, PassType::kLong, PassType::kCross,
                 PassType::kThroughBall}) {
    EXPECT_EQ(*PassTypeFromString(ToString(p)), p);
  }
  for (auto o : {Outcome::kNone, Outcome::kSuccess, Outcome::kFailure})
    EXPECT_EQ(*OutcomeFromString(ToString(o)), o);
  for (auto s : {EventSource::kRules, EventSource::kLearned, EventSource::kHybrid,
                 EventSource::kGroundTruth})
    EXPECT_EQ(*EventSourceFromString(ToString(s)), s);
  for (auto s : {TeamSide::kHome, TeamSide::kAway}) EXPECT_EQ(*TeamSideFromString(ToString(s)), s);
  for (auto r : {PlayerRole::kOutfield, PlayerRole::kGoalkeeper})
    EXPECT_EQ(*PlayerRoleFromString(ToString(r)), r);
  for (auto d : {AttackDirection::kLeftToRight, AttackDirection::kRightToLeft})
    EXPECT_EQ(*AttackDirectionFromString(ToString(d)), d);
  for (auto k : {SpanKind::kBallInPlay, SpanKind::kPossession})
    EXPECT_EQ(*SpanKindFromString(ToString(k)), k);
  EXPECT_FALSE(EventTypeFromString("tackle"));
  EXPECT_FALSE(PassTypeFromString("lob"));
}

TEST(PassTypeForLength, SchemaBounds) {
  EXPECT_EQ(PassTypeForLength(14.99), PassType::kShort);
  EXPECT_EQ(PassTypeForLength(15), PassType::kMedium);
  EXPECT_EQ(PassTypeForLength(29.99), PassType::kMedium);
  EXPECT_EQ(PassTypeForLength(30), PassType::kLong);
}

TEST(EventsJson, RoundTrip) {
  Event pass;
  pass.type = EventType::kPass;
  pass.start_s = 14.6;
  pass.end_s = 15.2;
  pass.start_frame = 365;
  pass.end_frame = 380;
  pass.team = TeamSide::kHome;
  pass.player = "P3577";
  pass.receiver = "P3574";
  pass.start_x_m = 52.5;
  pass.start_y_m = 34;
  pass.pass_type = PassType::kShort;
  pass.outcome = Outcome::kSuccess;
  pass.confidence = 0.8;
  Event goal;
  goal.type = EventType::kGoal;
  goal.start_s = goal.end_s = 20;
  auto parsed = ParseEventsJson(FormatEventsJson({pass, goal}), "mem");
  ASSERT_TRUE(parsed) << parsed.error().ToString();
  ASSERT_EQ(parsed->size(), 2u);
  const Event& p = (*parsed)[0];
  EXPECT_EQ(p.type, EventType::kPass);
  EXPECT_DOUBLE_EQ(p.start_s, 14.6);
  EXPECT_EQ(p.end_frame, 380);
  EXPECT_EQ(p.team, TeamSide::kHome);
  EXPECT_EQ(p.receiver, "P3574");
  EXPECT_EQ(p.pass_type, PassType::kShort);
  EXPECT_EQ(p.outcome, Outcome::kSuccess);
  EXPECT_DOUBLE_EQ(*p.start_x_m, 52.5);
  EXPECT_FALSE(p.end_x_m);
  EXPECT_FALSE((*parsed)[1].team);
  const std::string csv = FormatEventsCsv({pass});
  EXPECT_NE(csv.find("pass,14.600,15.200,365,380,1,home,P3577,P3574,52.50,34.00,,,short,success"),
            std::string::npos)
      << csv;
}

TEST(EventsJson, InvalidInput) {
  auto check = [](std::string_view text, std::string_view needle) {
    auto r = ParseEventsJson(text, "ev.json");
    ASSERT_FALSE(r) << text;
    EXPECT_NE(r.error().message.find(needle), std::string::npos) << r.error().message;
  };
  check("{", "ev.json");
  check(R"({"format": "other", "events": []})", "'format'");
  check(R"({"format": "touchline-events"})", "events");
  check(R"({"format": "touchline-events", "events": [{"type": "tackle", "start_s": 1}]})",
        "events[0]: field 'type'");
  check(R"({"format": "touchline-events", "events": [{"type": "pass"}]})", "start_s");
  check(R"({"format": "touchline-events", "events": [{"type": "pass", "start_s": 2, "end_s": 1}]})",
        "end >= start");
  check(
      R"({"format": "touchline-events", "events": [{"type": "pass", "start_s": 1, "team": "red"}]})",
      "field 'team'");
  check(
      R"({"format": "touchline-events", "events": [{"type": "pass", "start_s": 1, "confidence": 3}]})",
      "confidence");
}

}  // namespace
}  // namespace touchline::events
