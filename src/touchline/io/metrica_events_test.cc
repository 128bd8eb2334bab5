// Metrica's Game 3 events as reference: the reader on the real file (the
// 60 events of the tracking excerpt, by type as SOURCES.md counts them), bad
// input and the vocabulary mapping. The rules scored against them are in
// metrics/rules_on_game3_test.cc.
#include "touchline/events/metrica_events.h"

#include <gtest/gtest.h>

#include <map>

#include "touchline/io/event_tracking.h"
#include "touchline/testing/test_data.h"
#include "touchline/util/file.h"

namespace touchline::io {
namespace {

using events::MetricaEvent;
using events::MetricaScoredTypes;
using events::MetricaTypeOf;
using events::ParseMetricaEventsJson;
using events::ReadMetricaEventsJsonFile;

std::vector<MetricaEvent> Game3() {
  auto path = testing::RequireData("metrica-events/data/Sample_Game_3/Sample_Game_3_events.json");
  auto ev = ReadMetricaEventsJsonFile(path);
  EXPECT_TRUE(ev) << ev.error().ToString();
  return ev ? *ev : std::vector<MetricaEvent>{};
}

TEST(MetricaEventsJson, Game3) {
  auto all = Game3();
  EXPECT_EQ(all.size(), 3620u);  // metrica-events/SOURCES.md.
  std::map<std::string, int> counts;
  for (const auto& e : all)
    if (e.start_frame <= 2100) ++counts[e.type];
  // metrica-tracking-game3-excerpt/SOURCES.md: 60 events in the span.
  EXPECT_EQ(counts["CARRY"], 25);
  EXPECT_EQ(counts["PASS"], 22);
  EXPECT_EQ(counts["RECOVERY"], 4);
  EXPECT_EQ(counts["BALL LOST"], 4);
  EXPECT_EQ(counts["SET PIECE"], 2);
  EXPECT_EQ(counts["CHALLENGE"], 2);
  EXPECT_EQ(counts["BALL OUT"], 1);
  const MetricaEvent& kickoff = all.front();
  EXPECT_EQ(kickoff.type, "SET PIECE");
  EXPECT_EQ(kickoff.subtype, "KICK OFF");
  EXPECT_EQ(kickoff.start_frame, 361);
  EXPECT_DOUBLE_EQ(kickoff.start_s, 14.44);
  EXPECT_EQ(kickoff.from, "Player 10");
  EXPECT_FALSE(kickoff.start_x);
  EXPECT_EQ(all[33].subtype, "GROUND-LOST");  // Event 34: a challenge with two subtypes.
}

TEST(MetricaEventsJson, InvalidInput) {
  auto check = [](std::string_view text, std::string_view needle) {
    auto r = ParseMetricaEventsJson(text, "ev.json");
    ASSERT_FALSE(r) << text;
    EXPECT_NE(r.error().message.find(needle), std::string::npos) << r.error().message;
  };
  check("[", "ev.json");
  check(R"({"events": []})", "data");
  check(R"({"data": {}})", "field 'data': expected an array");
  check(R"({"data": [{"start": {"time": 1}, "end": {"time": 1}}]})", "data[0]: field 'type.name'");
  check(R"({"data": [{"type": {"name": "PASS"}, "end": {"time": 1}}]})", "data[0]: field 'start'");
  check(R"({"data": [{"type": {"name": "PASS"}, "start": {"frame": 1}, "end": {"time": 1}}]})",
        "data[0].start");
  check(
      R"({"data": [{"type": {"name": "PASS"}, "start": {"time": 1, "frame": "x"}, "end": {"time": 1}}]})",
      "field 'frame'");
  check(
      R"({"data": [{"type": {"name": "PASS"}, "subtypes": [3], "start": {"time": 1}, "end": {"time": 1}}]})",
      "subtypes");
}

// The CSV of Sample Game 1 through the same event type: frames, times,
// subtypes and coordinates as in the file's first rows (SOURCES.md: 1,745
// events).
TEST(MetricaEventsCsv, Game1) {
  auto path =
      testing::RequireData("metrica-events/data/Sample_Game_1/Sample_Game_1_RawEventsData.csv");
  auto text = ReadFileToString(path);
  ASSERT_TRUE(text) << text.error().ToString();
  auto ev = events::ParseMetricaEventsCsv(*text, path.string());
  ASSERT_TRUE(ev) << ev.error().ToString();
  ASSERT_EQ(ev->size(), 1745u);
  const MetricaEvent& kickoff = (*ev)[0];
  EXPECT_EQ(kickoff.type, "SET PIECE");
  EXPECT_EQ(kickoff.subtype, "KICK OFF");
  EXPECT_EQ(kickoff.team, "Away");
  EXPECT_EQ(kickoff.start_frame, 1);
  EXPECT_FALSE(kickoff.start_x);  // NaN in the file.
  const MetricaEvent& pass = (*ev)[1];
  EXPECT_EQ(pass.type, "PASS");
  EXPECT_EQ(pass.end_frame, 3);
  EXPECT_DOUBLE_EQ(pass.end_s, 0.12);
  EXPECT_EQ(pass.to, "Player21");
  ASSERT_TRUE(pass.end_y);
  EXPECT_DOUBLE_EQ(*pass.end_y, 0.43);
  EXPECT_NE(pass.where.find(":3"), std::string::npos) << pass.where;  // Line 3 of the file.
}

TEST(MetricaEventsCsv, InvalidInput) {
  const std::string header =
      "Team,Type,Subtype,Period,Start Frame,Start Time [s],End Frame,End Time [s],From,To,Start X,"
      "Start Y,End X,End Y\n";
  auto check = [](std::string_view text, std::string_view needle) {
    auto r = events::ParseMetricaEventsCsv(text, "ev.csv");
    ASSERT_FALSE(r) << text;
    EXPECT_NE(r.error().message.find(needle), std::string::npos) << r.error().message;
  };
  check("Team,Type\nHome,PASS\n", "Subtype");
  check(header + "Home,,,1,1,0.04,3,0.12,P1,P2,0.1,0.2,0.3,0.4\n",
        "ev.csv:2: column 'Type': empty");
  check(header + "Home,PASS,,1,1,0.04,3,0.12,P1,P2,0.1,west,0.3,0.4\n",
        "column 'Start Y': not a number: 'west'");
  check(header + "Home,PASS,,one,1,0.04,3,0.12,P1,P2,0.1,0.2,0.3,0.4\n", "Period");
  check(header + "Home,PASS,,1,x,0.04,3,0.12,P1,P2,0.1,0.2,0.3,0.4\n", "Start Frame");
}

TEST(MetricaVocabulary, Mapping) {
  using events::Event;
  using events::EventType;
  auto type_of = [](EventType t, events::Outcome o = events::Outcome::kNone) {
    Event e;
    e.type = t;
    e.outcome = o;
    return MetricaTypeOf(e);
  };
  EXPECT_EQ(type_of(EventType::kPass, events::Outcome::kSuccess), "PASS");
  EXPECT_EQ(type_of(EventType::kPass, events::Outcome::kFailure), "BALL LOST");
  EXPECT_EQ(type_of(EventType::kCarry), "CARRY");
  EXPECT_EQ(type_of(EventType::kInterception), "RECOVERY");
  EXPECT_EQ(type_of(EventType::kThrowIn), "SET PIECE");
  EXPECT_EQ(type_of(EventType::kBallOut), "BALL OUT");
  EXPECT_EQ(type_of(EventType::kGoal), std::nullopt);
  // Every Touchline type maps to a scored Metrica type or to none.
  const auto& scored = MetricaScoredTypes();
  for (int i = 0; i < events::kNumEventTypes; ++i) {
    auto m = type_of(static_cast<EventType>(i));
    if (m) EXPECT_NE(std::find(scored.begin(), scored.end(), *m), scored.end()) << *m;
  }
}

}  // namespace
}  // namespace touchline::io
