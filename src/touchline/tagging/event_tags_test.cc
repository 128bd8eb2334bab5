// Detected events into the tag store as analyst `auto`: the code mapping,
// the fields carried over, a whole import into a fresh store, and bad input.
#include "touchline/tagging/event_tags.h"

#include <gtest/gtest.h>

#include "touchline/tagging/tag_store.h"

namespace touchline::tagging {
namespace {

using events::Event;
using events::EventType;

TEST(EventTags, Mapping) {
  Event pass;
  pass.type = EventType::kPass;
  pass.start_s = 10;
  pass.end_s = 11.5;
  pass.team = events::TeamSide::kAway;
  pass.player = "P1";
  pass.receiver = "P2";
  pass.start_x_m = 30;
  pass.start_y_m = 20;
  pass.pass_type = events::PassType::kThroughBall;
  pass.outcome = events::Outcome::kSuccess;
  Event corner;
  corner.type = EventType::kCorner;
  corner.start_s = corner.end_s = 20;
  corner.team = events::TeamSide::kHome;
  Event shot = corner;
  shot.type = EventType::kShot;
  shot.start_s = shot.end_s = 22;
  Event goal = shot;
  goal.type = EventType::kGoal;
  auto tags = TagsFromEvents({pass, corner, shot, goal});
  ASSERT_EQ(tags.size(), 4u);
  EXPECT_EQ(tags[0].analyst, "auto");
  EXPECT_EQ(tags[0].tag.code, "attacking.pass.through_ball");
  EXPECT_DOUBLE_EQ(tags[0].tag.start_ms, 10000);
  EXPECT_DOUBLE_EQ(tags[0].tag.end_ms, 11500);
  EXPECT_EQ(tags[0].tag.team, "B");
  EXPECT_EQ(tags[0].tag.players, (std::vector<std::string>{"P1", "P2"}));
  EXPECT_EQ(tags[0].tag.qualifiers.at("outcome"), "success");
  EXPECT_DOUBLE_EQ(*tags[0].tag.x_m, 30);
  EXPECT_EQ(tags[1].tag.code, "events.corner");
  EXPECT_EQ(tags[1].tag.team, "A");
  EXPECT_EQ(tags[2].tag.code, "attacking.shot.set_piece");  // 2 s after the same team's corner.
  EXPECT_EQ(tags[3].tag.code, "events.goal");
}

TEST(EventTags, ImportIntoStore) {
  const std::string json =
      R"({"format": "touchline-events", "version": 1, "events": [
        {"type": "carry", "start_s": 1, "end_s": 2, "team": "home", "player": "P9"},
        {"type": "throw_in", "start_s": 5, "end_s": 5, "team": "away"}]})";
  auto parsed = ParseTouchlineEventsAsTags(json, "events.json");
  ASSERT_TRUE(parsed) << parsed.error().ToString();
  auto store = TagStore::Create({.path = ":memory:"});
  ASSERT_TRUE(store) << store.error().ToString();
  auto match = (*store)->AddMatch({.name = "m"});
  ASSERT_TRUE(match) << match.error().ToString();
  auto summary = ImportTags(**store, match->id, "ignored", *parsed);
  ASSERT_TRUE(summary) << summary.error().ToString();
  EXPECT_EQ(summary->ids.size(), 2u);
  EXPECT_EQ(summary->analysts_created, 1);
  auto analysts = (*store)->ListAnalysts();
  ASSERT_TRUE(analysts);
  ASSERT_EQ(analysts->size(), 1u);
  EXPECT_EQ((*analysts)[0].name, "auto");
  EXPECT_EQ(TagFileFormatFromString("touchline-events"), TagFileFormat::kTouchlineEvents);
  EXPECT_EQ(ToString(TagFileFormat::kTouchlineEvents), "touchline-events");
}

TEST(EventTags, InvalidInput) {
  auto r = ParseTouchlineEventsAsTags(R"({"format": "touchline-events", "events": [{"type": 3}]})",
                                      "ev.json");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("ev.json: events[0]"), std::string::npos) << r.error().message;
}

}  // namespace
}  // namespace touchline::tagging
