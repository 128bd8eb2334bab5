// Tracking readers for event detection on real provider files: the Metrica
// Game 3 EPTS excerpt (shared data), kloppy's EPTS and Metrica CSV fixtures,
// Touchline's tracks.csv; and bad input for each reader, whose message must
// name the file, line and field.
#include "touchline/io/event_tracking.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "touchline/testing/test_data.h"
#include "touchline/track/tracking_table.h"
#include "touchline/util/file.h"

namespace touchline::io {
namespace {

using events::AttackDirection;
using events::PlayerRole;
using events::TeamSide;

const events::PlayerInfo* FindPlayer(const events::TrackingData& d, std::string_view id) {
  for (const auto& p : d.players)
    if (p.id == id) return &p;
  return nullptr;
}

TEST(MetricaEpts, Game3Excerpt) {
  // SOURCES.md: frames 1..2100 at 25 fps, all 22 players every frame, the
  // ball on 75 % of frames; Team A (home) attacks right to left in the first half.
  const auto dir = testing::RequireData("metrica-tracking-game3-excerpt");
  auto d = ReadMetricaEpts(dir / "tracking.txt", dir / "metadata.xml");
  ASSERT_TRUE(d) << d.error().ToString();
  ASSERT_EQ(d->frames.size(), 2100u);
  EXPECT_EQ(d->frames.front().frame, 1);
  EXPECT_DOUBLE_EQ(d->frames[360].time_s, 361 / 25.0);  // Kick-off, as in the events file.
  EXPECT_EQ(d->players.size(), 35u);                    // Whole squads in the metadata.
  int with_ball = 0;
  for (const auto& f : d->frames) {
    EXPECT_EQ(f.players.size(), 22u);
    with_ball += f.ball.has_value();
  }
  EXPECT_NEAR(with_ball / 2100.0, 0.75, 0.01);
  EXPECT_DOUBLE_EQ(d->pitch_length_m, 105);
  EXPECT_DOUBLE_EQ(d->pitch_width_m, 68);
  const auto* gk = FindPlayer(*d, "P3578");  // Player 11, Team A's goalkeeper.
  ASSERT_NE(gk, nullptr);
  EXPECT_EQ(gk->team, TeamSide::kHome);
  EXPECT_EQ(gk->role, PlayerRole::kGoalkeeper);
  EXPECT_EQ(gk->name, "Player 11");
  EXPECT_EQ(d->Direction(TeamSide::kHome, 1), AttackDirection::kRightToLeft);
  // Every period, stated or inferred, has the home goalkeeper's side right.
  for (const auto& p : d->periods)
    EXPECT_EQ(p.home_direction, AttackDirection::kRightToLeft) << "period " << p.period;
  // First frame, first player: 0.84722,0.52855 of 105 x 68.
  const auto& p0 = d->frames[0].players[0];
  EXPECT_NEAR(p0.x_m, 0.84722 * 105, 1e-9);
  EXPECT_NEAR(p0.y_m, 0.52855 * 68, 1e-9);
  EXPECT_FALSE(d->frames[0].ball);
  ASSERT_TRUE(d->frames[360].ball);
  // Speeds are filled and plausible for footballers (the provider's data
  // has a few jumps, so the 99th percentile rather than the maximum).
  std::vector<double> speeds;
  for (const auto& f : d->frames)
    for (const auto& p : f.players) speeds.push_back(p.speed_mps);
  std::sort(speeds.begin(), speeds.end());
  EXPECT_GT(speeds[speeds.size() * 99 / 100], 3);
  EXPECT_LT(speeds[speeds.size() * 99 / 100], 10);
  EXPECT_LT(speeds[speeds.size() / 2], 3);
}

TEST(MetricaEpts, KloppyFixtures) {
  auto meta = testing::RequireData("kloppy-testfiles/epts_metrica_metadata.xml");
  auto d =
      ReadMetricaEpts(testing::RequireData("kloppy-testfiles/epts_metrica_tracking.txt"), meta);
  ASSERT_TRUE(d) << d.error().ToString();
  EXPECT_EQ(d->players.size(), 22u);
  EXPECT_GT(d->frames.size(), 0u);
  EXPECT_EQ(d->frames.front().frame, 450);
  // Empty values ("",,,) are "not seen", not an error.
  auto e = ReadMetricaEpts(
      testing::RequireData("kloppy-testfiles/epts_metrica_tracking_with_empty_values.txt"), meta);
  ASSERT_TRUE(e) << e.error().ToString();
  EXPECT_LT(e->frames.front().players.size(), d->frames.front().players.size());
}

TEST(MetricaEpts, InvalidInput) {
  const auto dir = testing::RequireData("metrica-tracking-game3-excerpt");
  auto xml = ReadFileToString(dir / "metadata.xml");
  ASSERT_TRUE(xml);
  auto check = [&](std::string_view text, std::string_view meta, std::string_view needle) {
    auto r = ParseMetricaEpts(text, meta, "t.txt", "m.xml");
    ASSERT_FALSE(r) << text.substr(0, 60);
    EXPECT_NE(r.error().message.find(needle), std::string::npos) << r.error().message;
  };
  check("1:0,0:0,0\n", "<main>", "m.xml");
  check("1:0,0:0,0\n", "<main><Metadata/></main>", "FrameRate");
  check("1:0.5,0.5\n", *xml, "t.txt:1: expected frame:players:ball");
  check("x:0.5,0.5:0.5,0.5\n", *xml, "t.txt:1: frame 'x'");
  check("1:0.5,0.5;0.4,0.4:0.5,0.5\n", *xml, "t.txt:1: 2 player registers, metadata describes 22");
  std::string line = "2:";
  for (int i = 0; i < 22; ++i) line += std::string(i ? ";" : "") + (i == 3 ? "0.5,abc" : "0.5,0.5");
  line += ":0.5,0.5\n";
  check("1:" + line.substr(2), *xml, "t.txt:1: player 4 ('P3570') y: not a number: 'abc'");
  auto missing = ReadMetricaEpts(dir / "no-such.txt", dir / "metadata.xml");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("no-such.txt"), std::string::npos);
}

TEST(MetricaCsv, KloppyFixtures) {
  auto d = ReadMetricaCsv(testing::RequireData("kloppy-testfiles/metrica_home.csv"),
                          testing::RequireData("kloppy-testfiles/metrica_away.csv"));
  ASSERT_TRUE(d) << d.error().ToString();
  // Six frames of Sample Game 1's layout: three from each half.
  ASSERT_EQ(d->frames.size(), 6u);
  EXPECT_EQ(d->frames[3].period, 2);
  EXPECT_EQ(d->frames[3].frame, 145004);
  EXPECT_EQ(d->players.size(), 28u);  // 14 columns per team, some never seen.
  // Frame 1: Player11 of Home at 0.00082,0.48238; the ball at 0.45472,0.38709.
  const auto& f = d->frames[0];
  EXPECT_DOUBLE_EQ(f.time_s, 0.04);
  ASSERT_TRUE(f.ball);
  EXPECT_NEAR(f.ball->x_m, 0.45472 * 105, 1e-9);
  EXPECT_NEAR(f.ball->y_m, 0.38709 * 68, 1e-9);
  EXPECT_EQ(f.players.size(), 22u);
  // Player11 stands on the goal line: the inferred goalkeeper.
  const auto* gk = FindPlayer(*d, "home_Player11");
  ASSERT_NE(gk, nullptr);
  EXPECT_EQ(gk->role, PlayerRole::kGoalkeeper);
  EXPECT_EQ(d->Direction(TeamSide::kHome, 1), AttackDirection::kLeftToRight);
  EXPECT_EQ(d->Direction(TeamSide::kHome, 2), AttackDirection::kRightToLeft);  // Ends changed.
}

TEST(MetricaCsv, InvalidInput) {
  const std::string head =
      ",,,Home,,Home,,\n,,,11,,1,,\nPeriod,Frame,Time [s],Player11,,Player1,,Ball,\n";
  const std::string away =
      ",,,Away,,Away,,\n,,,25,,15,,\nPeriod,Frame,Time [s],Player25,,Player15,,Ball,\n"
      "1,1,0.04,0.9,0.5,0.6,0.2,0.5,0.5\n";
  auto check = [&](const std::string& home, std::string_view needle) {
    auto r = ParseMetricaCsv(home, away, "h.csv", "a.csv");
    ASSERT_FALSE(r) << home;
    EXPECT_NE(r.error().message.find(needle), std::string::npos) << r.error().message;
  };
  check(",,,Home\n", "h.csv: expected 3 header rows");
  check(",,,Home,,\n,,,11,,\nFrame,Period,Time,Player11,,\n", "h.csv:3: expected columns");
  check(head + "1,1,0.04,0.1,0.5,0.4,0.5,0.5\n", "h.csv:4: 8 fields, the header has 9");
  check(head + "1,x,0.04,0.1,0.5,0.4,0.5,0.5,0.5\n", "h.csv:4: column 'Frame'");
  check(head + "1,1,0.04,0.1,zz,0.4,0.5,0.5,0.5\n", "h.csv:4: column 'Player11' y: not a number");
  auto ok = ParseMetricaCsv(head + "1,1,0.04,0.1,0.5,NaN,NaN,0.5,0.5\n", away, "h.csv", "a.csv");
  ASSERT_TRUE(ok) << ok.error().ToString();
  EXPECT_EQ(ok->frames[0].players.size(), 3u);  // NaN: not seen.
}

TEST(TouchlineTracks, NominalAndInvalid) {
  const std::string header = FormatTrackingCsvHeader() + "\n";
  const std::string rows =
      "0,0,1,goalkeeper,A,0,0,1,1,0,0,2,34,0,1,0,0.9\n"
      "0,0,2,player,B,0,0,1,1,0,0,60,30,1.5,1,0,0.9\n"
      "0,0,3,referee,,0,0,1,1,0,0,50,30,,1,0,0.9\n"
      "0,0,9,ball,,0,0,1,1,0,0,55,31,,1,0,0.5\n"
      "1,40,1,goalkeeper,A,0,0,1,1,0,0,2.1,34,,1,0,0.9\n"
      "1,40,2,player,B,0,0,1,1,0,0,60,30,,1,0,0.9\n";
  auto d = ParseTouchlineTracks(header + rows, "tracks.csv");
  ASSERT_TRUE(d) << d.error().ToString();
  ASSERT_EQ(d->frames.size(), 2u);
  EXPECT_EQ(d->players.size(), 2u);  // The referee is not a player of a team.
  EXPECT_DOUBLE_EQ(d->frames[1].time_s, 0.04);
  ASSERT_TRUE(d->frames[0].ball);
  EXPECT_DOUBLE_EQ(d->frames[0].ball->x_m, 55);
  EXPECT_FALSE(d->frames[1].ball);
  EXPECT_EQ(d->players[0].role, PlayerRole::kGoalkeeper);
  EXPECT_EQ(d->players[1].team, TeamSide::kAway);
  EXPECT_EQ(d->Direction(TeamSide::kHome, 1), AttackDirection::kLeftToRight);
  auto bad =
      ParseTouchlineTracks(header + "0,0,1,player,A,0,0,1,1,0,0,abc,34,0,1,0,0.9\n", "tracks.csv");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("column 'x_m': not a number: 'abc'"), std::string::npos)
      << bad.error().message;
  TouchlineTracksOptions o;
  o.pitch_width_m = 0;
  EXPECT_FALSE(ParseTouchlineTracks(header + rows, "tracks.csv", o));
}

TEST(TouchlineTracks, ImagePositionsForTheRules) {
  // Columns as in tracks.csv: frame, time, track id, role, team, box x y w h,
  // foot x y, x_m, y_m, speed, visible, interpolated, confidence.
  const std::string header = FormatTrackingCsvHeader() + "\n";
  const std::string rows =
      "0,0,1,player,A,100,50,12,36,106,86,40,34,,1,0,0.9\n"
      "0,0,8,ball,,200,80,4,4,202,84,50,30,,1,0,0.3\n"
      "0,0,9,ball,,300,90,4,4,302,94,52,31,,1,0,0.6\n"  // More confident, a track of 1 row.
      "1,40,8,ball,,202,80,4,4,204,84,50.1,30,,1,0,0.3\n"
      "1,40,1,player,A,0,0,0,0,106,86,40.1,34,,0,1,0.5\n"  // Filled in: no box.
      "2,80,11,ball,,300,90,4,4,302,94,52,31,,1,0,0.6\n"
      "2,80,10,ball,,300,90,4,4,302,94,53,31,,1,0,0.7\n";  // Tied tracks: the confident one.
  auto d = ParseTouchlineTracks(header + rows, "tracks.csv");
  ASSERT_TRUE(d) << d.error().ToString();
  ASSERT_EQ(d->frames.size(), 3u);
  const auto& p0 = d->frames[0].players.at(0);
  ASSERT_TRUE(p0.image);
  EXPECT_DOUBLE_EQ(p0.image->x_px, 106);
  EXPECT_DOUBLE_EQ(p0.image->y_px, 86);
  EXPECT_DOUBLE_EQ(p0.image->height_px, 36);
  // Frame 0: the ball of the longer track (8: 2 rows) beats a more confident
  // one-row candidate; frame 2: two candidates of tracks as long, the more
  // confident one.
  ASSERT_TRUE(d->frames[0].ball);
  EXPECT_DOUBLE_EQ(d->frames[0].ball->x_m, 50);
  ASSERT_TRUE(d->frames[0].ball->image);
  EXPECT_DOUBLE_EQ(d->frames[0].ball->image->x_px, 202);
  ASSERT_TRUE(d->frames[2].ball);
  EXPECT_DOUBLE_EQ(d->frames[2].ball->x_m, 53);
  EXPECT_FALSE(d->frames[1].players.at(0).image);  // A row without a box has no image position.
}

TEST(TrackingFormat, SniffAndNames) {
  const auto dir = testing::RequireData("metrica-tracking-game3-excerpt");
  EXPECT_EQ(SniffTrackingFormat(dir / "tracking.txt").value(), TrackingFormat::kMetricaEpts);
  EXPECT_EQ(SniffTrackingFormat(testing::RequireData("kloppy-testfiles/metrica_home.csv")).value(),
            TrackingFormat::kMetricaCsv);
  auto odd = SniffTrackingFormat(dir / "metadata.xml");
  ASSERT_FALSE(odd);
  EXPECT_NE(odd.error().message.find("metadata.xml:1"), std::string::npos);
  for (auto f : {TrackingFormat::kMetricaEpts, TrackingFormat::kMetricaCsv,
                 TrackingFormat::kTouchlineTracks, TrackingFormat::kSportecXml,
                 TrackingFormat::kTracabDat, TrackingFormat::kSkillCorner, TrackingFormat::kPff})
    EXPECT_EQ(TrackingFormatFromString(ToString(f)).value(), f);
  EXPECT_FALSE(TrackingFormatFromString("statsperform"));
  // Metrica CSV finds its away file beside the home file.
  auto d = ReadTrackingForEvents(testing::RequireData("kloppy-testfiles/metrica_home.csv"),
                                 std::nullopt, std::nullopt);
  ASSERT_TRUE(d) << d.error().ToString();
  EXPECT_EQ(d->frames.size(), 6u);
}

}  // namespace
}  // namespace touchline::io
