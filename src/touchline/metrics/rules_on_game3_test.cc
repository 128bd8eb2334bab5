// The done-when check of issue 14: the rule engine on Metrica's Game 3
// tracking excerpt against the human events (--tolerance-s 1): pass F1 >=
// 0.85, carry F1 >= 0.70.
#include <gtest/gtest.h>

#include "touchline/events/metrica_events.h"
#include "touchline/events/rule_engine.h"
#include "touchline/io/event_tracking.h"
#include "touchline/metrics/event_eval.h"
#include "touchline/testing/test_data.h"

namespace touchline {
namespace {

using events::MetricaEvent;
using events::MetricaScoredTypes;
using events::MetricaTypeOf;

std::vector<MetricaEvent> Game3() {
  auto path = testing::RequireData("metrica-events/data/Sample_Game_3/Sample_Game_3_events.json");
  auto ev = events::ReadMetricaEventsJsonFile(path);
  EXPECT_TRUE(ev) << ev.error().ToString();
  return ev ? *ev : std::vector<MetricaEvent>{};
}

// Issue 14's done-when figures for the rules (bench/RESULTS.md has the run).
// The thresholds were chosen on the excerpt's first 48 s (doc/events.md);
// this scores the whole excerpt, start frame <= 2100.
TEST(RulesOnGame3, PassAndCarryF1) {
  const auto dir = testing::RequireData("metrica-tracking-game3-excerpt");
  auto data = io::ReadMetricaEpts(dir / "tracking.txt", dir / "metadata.xml");
  ASSERT_TRUE(data) << data.error().ToString();
  auto detected = events::DetectEventsByRules(*data);
  ASSERT_TRUE(detected) << detected.error().ToString();
  std::vector<ScoredEvent> gt, pred;
  for (const auto& e : Game3())
    if (e.start_frame <= 2100) gt.push_back({e.type, e.start_s});
  ASSERT_EQ(gt.size(), 60u);
  for (const auto& e : detected->events)
    if (auto t = MetricaTypeOf(e)) pred.push_back({*t, e.start_s});
  EventEvalOptions options;
  options.tolerance_s = 1.0;
  options.types = MetricaScoredTypes();
  auto report = EvaluateEvents(gt, pred, options);
  ASSERT_TRUE(report);
  EXPECT_GE(report->types["PASS"].f1, 0.85);
  EXPECT_GE(report->types["CARRY"].f1, 0.70);
  EXPECT_EQ(report->types["BALL OUT"].tp, 1);
  EXPECT_EQ(report->types["SET PIECE"].tp, 2);  // Kick-off and throw-in.
  // The throw-in is typed as one, by the away team.
  bool throw_in = false;
  for (const auto& e : detected->events)
    throw_in |= e.type == events::EventType::kThrowIn && e.team == events::TeamSide::kAway;
  EXPECT_TRUE(throw_in);
}

}  // namespace
}  // namespace touchline
