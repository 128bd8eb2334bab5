// Event F1 by optimal one-to-one matching: known small cases where greedy
// matching would lose a pair, tolerance bounds, micro/macro F1, and bad input.
#include "touchline/metrics/event_eval.h"

#include <gtest/gtest.h>

#include <cmath>

namespace touchline {
namespace {

TEST(EvaluateEvents, OptimalNotGreedy) {
  // gt 0.0 and 1.0; pred 0.6 and 1.7 with tolerance 1: greedy nearest-first
  // would pair 1.0-0.6 and leave 0.0 and 1.7 apart (0.0-1.7 > 1); the optimal
  // matching pairs 0.0-0.6 and 1.0-1.7.
  std::vector<ScoredEvent> gt = {{"PASS", 0.0}, {"PASS", 1.0}};
  std::vector<ScoredEvent> pred = {{"PASS", 0.6}, {"PASS", 1.7}};
  auto r = EvaluateEvents(gt, pred, {.tolerance_s = 1.0});
  ASSERT_TRUE(r);
  const auto& s = r->types.at("PASS");
  EXPECT_EQ(s.tp, 2);
  EXPECT_DOUBLE_EQ(s.f1, 1.0);
  EXPECT_NEAR(s.median_time_error_s, 0.65, 1e-12);
}

TEST(EvaluateEvents, CountsPerTypeMicroMacro) {
  std::vector<ScoredEvent> gt = {{"PASS", 1}, {"PASS", 5}, {"PASS", 9}, {"SHOT", 3}};
  std::vector<ScoredEvent> pred = {
      {"PASS", 1.2}, {"PASS", 6.5}, {"SHOT", 3.1}, {"SHOT", 8}, {"CARRY", 2}};
  auto r = EvaluateEvents(gt, pred, {.tolerance_s = 1.0, .types = {"PASS", "SHOT", "BALL OUT"}});
  ASSERT_TRUE(r);
  const auto& pass = r->types.at("PASS");
  EXPECT_EQ(pass.gt, 3);
  EXPECT_EQ(pass.pred, 2);
  EXPECT_EQ(pass.tp, 1);  // 6.5 is 1.5 s from 5: outside the tolerance.
  EXPECT_DOUBLE_EQ(pass.precision, 0.5);
  EXPECT_DOUBLE_EQ(pass.recall, 1.0 / 3);
  EXPECT_DOUBLE_EQ(pass.f1, 0.4);
  const auto& shot = r->types.at("SHOT");
  EXPECT_DOUBLE_EQ(shot.f1, 2.0 / 3);
  EXPECT_EQ(r->types.at("BALL OUT").gt, 0);  // Listed, with no events: not in the macro mean.
  EXPECT_FALSE(r->types.contains("CARRY"));  // Not a scored type.
  EXPECT_DOUBLE_EQ(r->micro_f1, 2.0 * 2 / (4 + 4));
  EXPECT_DOUBLE_EQ(r->macro_f1, (0.4 + 2.0 / 3) / 2);
  // Tolerance is inclusive.
  auto edge = EvaluateEvents({{"PASS", 0}}, {{"PASS", 0.5}}, {.tolerance_s = 0.5});
  ASSERT_TRUE(edge);
  EXPECT_EQ(edge->types.at("PASS").tp, 1);
}

TEST(EvaluateEvents, Degenerate) {
  auto r = EvaluateEvents({}, {}, {});
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->types.empty());
  EXPECT_DOUBLE_EQ(r->micro_f1, 0);
  auto only_pred = EvaluateEvents({}, {{"PASS", 1}}, {});
  ASSERT_TRUE(only_pred);
  EXPECT_DOUBLE_EQ(only_pred->types.at("PASS").precision, 0);
}

TEST(EvaluateEvents, InvalidInput) {
  EXPECT_FALSE(EvaluateEvents({}, {}, {.tolerance_s = -1}));
  auto r = EvaluateEvents({{"PASS", NAN}}, {}, {});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("PASS"), std::string::npos);
}

}  // namespace
}  // namespace touchline
