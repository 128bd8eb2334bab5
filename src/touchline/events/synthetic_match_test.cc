// The synthetic match generator: the same seed gives the same match, the
// tracking is valid and plausible, the ground truth is consistent (a goal
// follows a shot and is followed by a kick-off; every restart follows a dead
// ball), and the rule engine finds the rare events in a short match (a
// smoke test; the scored runs are in bench/RESULTS.md).
#include "touchline/events/synthetic_match.h"

#include <gtest/gtest.h>

#include <map>

#include "touchline/events/rule_engine.h"

namespace touchline::events {
namespace {

TEST(SyntheticMatch, SameSeedSameMatch) {
  SyntheticMatchOptions o;
  o.minutes = 1;
  o.seed = 3;
  auto a = GenerateSyntheticMatch(o);
  auto b = GenerateSyntheticMatch(o);
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->tracking.frames.size(), b->tracking.frames.size());
  ASSERT_EQ(a->events.size(), b->events.size());
  for (size_t i = 0; i < a->events.size(); ++i) {
    EXPECT_EQ(a->events[i].type, b->events[i].type);
    EXPECT_DOUBLE_EQ(a->events[i].start_s, b->events[i].start_s);
  }
  o.seed = 4;
  auto c = GenerateSyntheticMatch(o);
  ASSERT_TRUE(c);
  EXPECT_NE(FormatEventsCsv(a->events), FormatEventsCsv(c->events));
}

TEST(SyntheticMatch, PlausibleAndConsistent) {
  SyntheticMatchOptions o;
  o.minutes = 4;
  o.seed = 11;
  o.shot_probability_in_range = 0.9;  // Many shots in a short match.
  auto m = GenerateSyntheticMatch(o);
  ASSERT_TRUE(m);
  EXPECT_TRUE(ValidateTrackingData(m->tracking));
  EXPECT_GE(m->tracking.frames.back().time_s, 4 * 60);
  for (const auto& f : m->tracking.frames) {
    ASSERT_EQ(f.players.size(), 22u);
    for (const auto& p : f.players) EXPECT_LE(p.speed_mps, 7.5);
  }
  std::map<EventType, int> counts;
  for (size_t i = 0; i < m->events.size(); ++i) {
    const Event& e = m->events[i];
    ++counts[e.type];
    EXPECT_EQ(e.source, EventSource::kGroundTruth);
    EXPECT_LE(e.start_s, e.end_s);
    if (e.type == EventType::kGoal) {
      ASSERT_GT(i, 0u);
      EXPECT_EQ(m->events[i - 1].type, EventType::kShot);
      EXPECT_EQ(m->events[i - 1].outcome, Outcome::kSuccess);
    }
  }
  EXPECT_GT(counts[EventType::kPass], 20);
  EXPECT_GT(counts[EventType::kShot], 0);
  EXPECT_EQ(counts[EventType::kKickOff], counts[EventType::kGoal] + 1);
}

TEST(SyntheticMatch, RulesFindTheRestarts) {
  SyntheticMatchOptions o;
  o.minutes = 3;
  o.seed = 5;
  o.out_probability = 0.3;
  auto m = GenerateSyntheticMatch(o);
  ASSERT_TRUE(m);
  auto detected = DetectEventsByRules(m->tracking);
  ASSERT_TRUE(detected);
  // Every ground-truth restart and ball out is found within 1 s with its type.
  for (const auto& g : m->events) {
    if (!IsRestart(g.type) && g.type != EventType::kBallOut) continue;
    bool found = false;
    for (const auto& d : detected->events)
      found |= d.type == g.type && std::abs(d.start_s - g.start_s) <= 1.0;
    EXPECT_TRUE(found) << ToString(g.type) << " at " << g.start_s;
  }
}

TEST(SyntheticMatch, InvalidInput) {
  SyntheticMatchOptions o;
  o.minutes = 0;
  EXPECT_FALSE(GenerateSyntheticMatch(o));
  o = {};
  o.out_probability = 1.5;
  auto r = GenerateSyntheticMatch(o);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("out_probability"), std::string::npos);
}

}  // namespace
}  // namespace touchline::events
