// The events stage of analyze on a hand-made tracks.csv: a pass between
// team-mates gives events.json/events.csv; no ball gives no files; a broken
// tracks.csv is an error naming it.
#include "touchline/pipeline/event_stage.h"

#include <gtest/gtest.h>

#include "touchline/events/event.h"
#include "touchline/testing/test_data.h"
#include "touchline/track/tracking_table.h"
#include "touchline/util/file.h"

namespace touchline {
namespace {

std::vector<TrackingRow> PassRows(bool with_ball) {
  std::vector<TrackingRow> rows;
  for (int i = 0; i <= 75; ++i) {  // 3 s at 25 fps.
    const double t = i * 0.04;
    auto add = [&](track_id_t id, Role role, std::string team, double x, double y) {
      TrackingRow r;
      r.frame = i;
      r.time_ms = t * 1000;
      r.track_id = id;
      r.role = role;
      r.team = std::move(team);
      r.x_m = x;
      r.y_m = y;
      r.confidence = 1;
      rows.push_back(r);
    };
    add(1, Role::kGoalkeeper, "A", 2, 34);
    add(2, Role::kGoalkeeper, "B", 103, 34);
    add(3, Role::kPlayer, "A", 40, 34);
    add(4, Role::kPlayer, "A", 60, 34);
    const double bx = t < 1 ? 40 : (t < 2 ? 40 + 20 * (t - 1) : 60);
    if (with_ball) add(9, Role::kBall, "", bx, 34);
  }
  return rows;
}

TEST(EventStage, PassFromTracks) {
  const auto dir = testing::TempDir();
  ASSERT_TRUE(WriteTrackingCsv(dir / "tracks.csv", PassRows(true)));
  auto r = RunEventStage(dir, 105, 68);
  ASSERT_TRUE(r) << r.error().ToString();
  EXPECT_TRUE(r->written);
  auto events = events::ReadEventsJson(dir / "events.json");
  ASSERT_TRUE(events) << events.error().ToString();
  int passes = 0;
  for (const auto& e : *events) {
    if (e.type != events::EventType::kPass) continue;
    ++passes;
    EXPECT_EQ(e.player, "track-3");
    EXPECT_EQ(e.receiver, "track-4");
  }
  EXPECT_EQ(passes, 1);
  EXPECT_TRUE(std::filesystem::exists(dir / "events.csv"));
}

TEST(EventStage, NoBallNoFiles) {
  const auto dir = testing::TempDir();
  ASSERT_TRUE(WriteTrackingCsv(dir / "tracks.csv", PassRows(false)));
  auto r = RunEventStage(dir, 105, 68);
  ASSERT_TRUE(r) << r.error().ToString();
  EXPECT_FALSE(r->written);
  EXPECT_FALSE(std::filesystem::exists(dir / "events.json"));
}

TEST(EventStage, InvalidInput) {
  const auto dir = testing::TempDir();
  ASSERT_TRUE(WriteFileAtomic(dir / "tracks.csv", "frame,time_ms\n1,x\n"));
  auto r = RunEventStage(dir, 105, 68);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("tracks.csv"), std::string::npos) << r.error().message;
}

}  // namespace
}  // namespace touchline
