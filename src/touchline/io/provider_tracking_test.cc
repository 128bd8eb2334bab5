// DFL/Sportec, TRACAB, SkillCorner and PFF tracking readers on kloppy's fixtures
// (../shared/data/kloppy-testfiles, SOURCES.md). Expected values are
// kloppy's own published test expectations (kloppy/tests/test_sportec.py,
// test_tracab.py, test_skillcorner.py, test_pff.py at PySport/kloppy), converted to Touchline's
// pitch frame (doc/concepts.md: x = xc + L/2, y = W/2 - yc for centred y-up data); where a value is
// counted from the fixture instead, the comment says so.
#include "touchline/io/provider_tracking.h"

#include <gtest/gtest.h>

#include "touchline/io/event_tracking.h"
#include "touchline/testing/test_data.h"
#include "touchline/util/file.h"

namespace touchline::io {
namespace {

using events::AttackDirection;
using events::PlayerRole;
using events::TeamSide;

int FindPlayer(const events::TrackingData& d, std::string_view id) {
  for (size_t i = 0; i < d.players.size(); ++i)
    if (d.players[i].id == id) return static_cast<int>(i);
  return -1;
}

const events::PlayerState* InFrame(const events::TrackingFrame& f, int player) {
  for (const auto& p : f.players)
    if (p.player == player) return &p;
  return nullptr;
}

std::string Read(const std::filesystem::path& p) {
  auto text = ReadFileToString(p);
  EXPECT_TRUE(text) << p;
  return text ? *text : std::string();
}

void ExpectError(const Result<events::TrackingData>& r, std::string_view needle) {
  ASSERT_FALSE(r) << "expected an error containing: " << needle;
  EXPECT_NE(r.error().message.find(needle), std::string::npos) << r.error().message;
}

TEST(SportecTracking, KloppyFixture) {
  const auto meta = testing::RequireData("kloppy-testfiles/sportec_meta.xml");
  const auto pos = testing::RequireData("kloppy-testfiles/sportec_positional.xml");
  auto d = ReadSportecTracking(pos, meta);
  ASSERT_TRUE(d) << d.error().ToString();
  // Pitch from the metadata: PitchX="100.0" PitchY="68.0" (SOURCES.md: 100 x 68 in this sample).
  EXPECT_DOUBLE_EQ(d->pitch_length_m, 100);
  EXPECT_DOUBLE_EQ(d->pitch_width_m, 68);
  // kloppy: len(dataset) == 202, its frames being the ball's; the fixture
  // also has three frames of one player after the ball's last (N 100101-3,
  // counted from the file), which we keep with the ball missing.
  ASSERT_EQ(d->frames.size(), 205u);
  int with_ball = 0;
  for (const auto& f : d->frames) with_ball += f.ball.has_value();
  EXPECT_EQ(with_ball, 202);
  // kloppy: two periods, starting at 400 s and 4000 s (frame 10000 and 100000 at 25 Hz).
  EXPECT_EQ(d->frames.front().period, 1);
  EXPECT_DOUBLE_EQ(d->frames.front().time_s, 400);
  const auto second =
      std::find_if(d->frames.begin(), d->frames.end(), [](const auto& f) { return f.period == 2; });
  ASSERT_NE(second, d->frames.end());
  EXPECT_DOUBLE_EQ(second->time_s, 4000);
  EXPECT_EQ(d->frames.back().period, 2);
  ASSERT_EQ(d->periods.size(), 2u);
  for (const auto& p : d->periods) EXPECT_FALSE(p.from_metadata);  // DFL states none.
  // kloppy: frame 0's ball at sportec (2.69, 0.26) -> Touchline (50 + 2.69, 34 - 0.26).
  ASSERT_TRUE(d->frames[0].ball);
  EXPECT_NEAR(d->frames[0].ball->x_m, 52.69, 1e-9);
  EXPECT_NEAR(d->frames[0].ball->y_m, 33.74, 1e-9);
  // kloppy: away player DFL-OBJ-002G3I at (0.35, -25.26) in frame 0.
  const int lilian = FindPlayer(*d, "DFL-OBJ-002G3I");
  ASSERT_GE(lilian, 0);
  EXPECT_EQ(d->players[static_cast<size_t>(lilian)].team, TeamSide::kAway);
  const auto* p0 = InFrame(d->frames[0], lilian);
  ASSERT_NE(p0, nullptr);
  EXPECT_NEAR(p0->x_m, 50.35, 1e-9);
  EXPECT_NEAR(p0->y_m, 59.26, 1e-9);
  // kloppy: DFL-OBJ-002G5S is not in frame 0 but in frame 26; frame 35 has all 3 players.
  const int bensebaini = FindPlayer(*d, "DFL-OBJ-002G5S");
  ASSERT_GE(bensebaini, 0);
  EXPECT_EQ(InFrame(d->frames[0], bensebaini), nullptr);
  EXPECT_NE(InFrame(d->frames[26], bensebaini), nullptr);
  EXPECT_EQ(d->frames[35].players.size(), 3u);
  // kloppy (event test): teams[0].players[0] is DFL-OBJ-00001D, "A. Schwolow", a goalkeeper.
  const int gk = FindPlayer(*d, "DFL-OBJ-00001D");
  ASSERT_GE(gk, 0);
  EXPECT_EQ(d->players[static_cast<size_t>(gk)].name, "A. Schwolow");
  EXPECT_EQ(d->players[static_cast<size_t>(gk)].team, TeamSide::kHome);
  EXPECT_EQ(d->players[static_cast<size_t>(gk)].role, PlayerRole::kGoalkeeper);
  EXPECT_EQ(d->players[static_cast<size_t>(lilian)].role, PlayerRole::kOutfield);
  // Speeds from positions at 25 Hz; plausible for a footballer.
  for (const auto& f : d->frames)
    for (const auto& p : f.players) EXPECT_LT(p.speed_mps, 12) << "frame " << f.frame;

  // The file with the referee's FrameSets reads to the same players and frames.
  auto r = ReadSportecTracking(
      testing::RequireData("kloppy-testfiles/sportec_positional_w_referee.xml"), meta);
  ASSERT_TRUE(r) << r.error().ToString();
  EXPECT_EQ(r->players.size(), d->players.size());
  EXPECT_EQ(FindPlayer(*r, "DFL-OBJ-000123"), -1);  // The referee, M. Schmidt.

  // Sniffed and read through the events entry point.
  auto format = SniffTrackingFormat(pos);
  ASSERT_TRUE(format) << format.error().ToString();
  EXPECT_EQ(*format, TrackingFormat::kSportecXml);
  auto e = ReadTrackingForEvents(pos, meta, std::nullopt);
  ASSERT_TRUE(e) << e.error().ToString();
  EXPECT_EQ(e->frames.size(), 205u);
}

TEST(SportecTracking, InvalidInput) {
  const auto meta_path = testing::RequireData("kloppy-testfiles/sportec_meta.xml");
  const auto pos_path = testing::RequireData("kloppy-testfiles/sportec_positional.xml");
  const std::string meta = Read(meta_path), pos = Read(pos_path);
  ExpectError(ReadSportecTracking(pos_path.parent_path() / "no-such.xml", meta_path),
              "no-such.xml");
  ExpectError(ReadTrackingForEvents(pos_path, std::nullopt, TrackingFormat::kSportecXml),
              "need --metadata");
  // Wrong files: the TRACAB metadata as match information; the metadata as positions.
  ExpectError(
      ParseSportecTracking(pos, Read(testing::RequireData("kloppy-testfiles/tracab_meta.xml")),
                           "p.xml", "m.xml"),
      "m.xml: no <PutDataRequest><MatchInformation>");
  ExpectError(ParseSportecTracking(meta, meta, "p.xml", "m.xml"),
              "p.xml: no <PutDataRequest><Positions>");
  // Truncated positions: the XML error names the file and line.
  ExpectError(ParseSportecTracking(pos.substr(0, pos.size() / 2), meta, "p.xml", "m.xml"),
              "p.xml:");
  // A frame with a bad coordinate: file, line and attribute (line 8 is frame 10000's).
  std::string bad = pos;
  bad.replace(bad.find("X=\"2.69\""), 8, "X=\"2,x\"");
  ExpectError(ParseSportecTracking(bad, meta, "p.xml", "m.xml"),
              "p.xml:8: <Frame> X: not a number: '2,x'");
  // Metadata of another match, another pitch, a player it does not list.
  std::string other = meta;
  other.replace(other.find("MatchId=\"DFL-MAT-003BN1\""), 24, "MatchId=\"DFL-MAT-000000\"");
  ExpectError(ParseSportecTracking(pos, other, "p.xml", "m.xml"),
              "p.xml:7: FrameSet of match 'DFL-MAT-003BN1', but the metadata m.xml is of "
              "'DFL-MAT-000000'");
  std::string pitch = meta;
  pitch.replace(pitch.find("PitchX=\"100.0\""), 14, "PitchX=\"105.0\"");
  ExpectError(ParseSportecTracking(pos, pitch, "p.xml", "m.xml"),
              "p.xml:5: PitchSize 100 x 68 m, but the metadata m.xml says 105 x 68 m");
  std::string person = meta;
  person.replace(person.find("PersonId=\"DFL-OBJ-002G3I\""), 25, "PersonId=\"DFL-OBJ-XXXXXX\"");
  ExpectError(ParseSportecTracking(pos, person, "p.xml", "m.xml"),
              "p.xml:110: FrameSet: PersonId 'DFL-OBJ-002G3I' is not a player of m.xml");
}

TEST(TracabDat, KloppyFixture) {
  const auto meta = testing::RequireData("kloppy-testfiles/tracab_meta.xml");
  const auto dat = testing::RequireData("kloppy-testfiles/tracab_raw.dat");
  auto d = ReadTracabDat(dat, meta);
  ASSERT_TRUE(d) << d.error().ToString();
  EXPECT_DOUBLE_EQ(d->pitch_length_m, 105);
  EXPECT_DOUBLE_EQ(d->pitch_width_m, 68);
  // kloppy: 7 records (the 18 frames minus the 11 of half time, outside both periods).
  ASSERT_EQ(d->frames.size(), 7u);
  // kloppy: period 1 starts at 73940.32 s (frame 1848508 at 25 fps), period 2 at 77684.56 s.
  EXPECT_EQ(d->frames[0].frame, 1848508);
  EXPECT_EQ(d->frames[0].period, 1);
  EXPECT_NEAR(d->frames[0].time_s, 73940.32, 1e-6);
  EXPECT_EQ(d->frames[4].frame, 1942114);
  EXPECT_EQ(d->frames[4].period, 2);
  EXPECT_NEAR(d->frames[4].time_s, 77684.56, 1e-6);
  // kloppy (normalised, y down): home #1 at (1.0019047619047619, 0.49602941176470583) of
  // 105 x 68 in record 0 (TRACAB 5270, 27 cm).
  int home1 = -1, away12 = -1;
  for (size_t i = 0; i < d->players.size(); ++i) {
    if (d->players[i].id == "8216") home1 = static_cast<int>(i);  // JerseyNo 1, HomeTeam.
  }
  ASSERT_GE(home1, 0);
  EXPECT_EQ(d->players[static_cast<size_t>(home1)].team, TeamSide::kHome);
  EXPECT_EQ(d->players[static_cast<size_t>(home1)].name, "Player One");
  const auto* h1 = InFrame(d->frames[0], home1);
  ASSERT_NE(h1, nullptr);
  EXPECT_NEAR(h1->x_m, 1.0019047619047619 * 105, 1e-9);
  EXPECT_NEAR(h1->y_m, 0.49602941176470583 * 68, 1e-9);
  // kloppy: away #12 at TRACAB (-4722, 28) cm in record 0.
  for (const auto& p : d->frames[0].players) {
    const auto& info = d->players[static_cast<size_t>(p.player)];
    if (info.team == TeamSide::kAway && std::abs(p.x_m - (-47.22 + 52.5)) < 1e-9) {
      away12 = p.player;
      EXPECT_NEAR(p.y_m, 34 - 0.28, 1e-9);
    }
  }
  EXPECT_GE(away12, 0);
  // kloppy: record 1's ball at TRACAB (2710, 3722, 11) cm (off the pitch, as kloppy notes).
  ASSERT_TRUE(d->frames[1].ball);
  EXPECT_NEAR(d->frames[1].ball->x_m, 27.10 + 52.5, 1e-9);
  EXPECT_NEAR(d->frames[1].ball->y_m, 34 - 37.22, 1e-9);
  // kloppy: player 12170 is in record 0, not in record 6.
  const int p12170 = FindPlayer(*d, "12170");
  ASSERT_GE(p12170, 0);
  EXPECT_NE(InFrame(d->frames[0], p12170), nullptr);
  EXPECT_EQ(InFrame(d->frames[6], p12170), nullptr);
  // kloppy: orientation AWAY_HOME (the away team attacks left to right in the
  // first period): home attacks right to left in period 1, inferred here.
  EXPECT_EQ(d->Direction(TeamSide::kHome, 1), AttackDirection::kRightToLeft);
  // TRACAB marks no goalkeeper; the deepest home player is #1 at the right goal line.
  EXPECT_EQ(d->players[static_cast<size_t>(home1)].role, PlayerRole::kGoalkeeper);

  auto format = SniffTrackingFormat(dat);
  ASSERT_TRUE(format) << format.error().ToString();
  EXPECT_EQ(*format, TrackingFormat::kTracabDat);
  // The EPTS fixture still sniffs as EPTS.
  auto epts =
      SniffTrackingFormat(testing::RequireData("kloppy-testfiles/epts_metrica_tracking.txt"));
  ASSERT_TRUE(epts);
  EXPECT_EQ(*epts, TrackingFormat::kMetricaEpts);
  // The other XML metadata layouts kloppy reads the same way: no roster
  // (meta_2: ids "home_<jersey>", kloppy's "home_20") and OptaMetaData with a
  // decimal comma (meta_3); both give kloppy's 7 records.
  auto m2 = ReadTracabDat(dat, testing::RequireData("kloppy-testfiles/tracab_meta_2.xml"));
  ASSERT_TRUE(m2) << m2.error().ToString();
  EXPECT_EQ(m2->frames.size(), 7u);
  const int home20 = FindPlayer(*m2, "home_20");
  ASSERT_GE(home20, 0);
  EXPECT_NE(InFrame(m2->frames[0], home20), nullptr);
  EXPECT_EQ(InFrame(m2->frames[6], home20), nullptr);
  auto m3 = ReadTracabDat(dat, testing::RequireData("kloppy-testfiles/tracab_meta_3.xml"));
  ASSERT_TRUE(m3) << m3.error().ToString();
  EXPECT_EQ(m3->frames.size(), 7u);
  EXPECT_DOUBLE_EQ(m3->pitch_length_m, 105);
}

TEST(TracabDat, InvalidInput) {
  const auto meta_path = testing::RequireData("kloppy-testfiles/tracab_meta.xml");
  const auto dat_path = testing::RequireData("kloppy-testfiles/tracab_raw.dat");
  const std::string meta = Read(meta_path), dat = Read(dat_path);
  ExpectError(ReadTracabDat(dat_path.parent_path() / "no-such.dat", meta_path), "no-such.dat");
  ExpectError(ReadTrackingForEvents(dat_path, std::nullopt, std::nullopt), "needs --metadata");
  // Wrong metadata file: DFL match information.
  ExpectError(ParseTracabDat(dat, Read(testing::RequireData("kloppy-testfiles/sportec_meta.xml")),
                             "t.dat", "m.xml"),
              "m.xml: no <match> element under <PutDataRequest>");
  // A truncated line (file cut inside a player) and a bad ball: file and line.
  const std::string first = dat.substr(0, dat.find('\n'));
  ExpectError(ParseTracabDat(first.substr(0, 40) + "\n", meta, "t.dat", "m.xml"),
              "t.dat:1: expected frame:players:ball:");
  ExpectError(ParseTracabDat("1848508:1,14,1,5270;:0,0,0,0,H,Alive;:\n", meta, "t.dat", "m.xml"),
              "t.dat:1: player 1: expected team,target,jersey,x,y");
  ExpectError(
      ParseTracabDat("\n1848508:1,14,1,5270,27,0;:abc,0,0,0,H,Alive;:\n", meta, "t.dat", "m.xml"),
      "t.dat:2: ball: expected x,y,z,speed,owner,state");
  // Metadata that does not match: a jersey the roster lacks, periods that do not cover the data.
  ExpectError(
      ParseTracabDat("1848508:1,14,99,5270,27,0;:0,0,0,0,H,Alive;:\n", meta, "t.dat", "m.xml"),
      "t.dat:1: player 1: home jersey 99 is not in the metadata m.xml");
  ExpectError(ParseTracabDat("5:1,14,1,5270,27,0;:0,0,0,0,H,Alive;:\n", meta, "t.dat", "m.xml"),
              "t.dat: no frame inside the periods of m.xml");
}

TEST(SkillCornerTracking, KloppyFixture) {
  const auto meta = testing::RequireData("kloppy-testfiles/skillcorner_meta_data.json");
  const auto raw = testing::RequireData("kloppy-testfiles/skillcorner_v3_raw_data.jsonl");
  auto d = ReadSkillCornerTracking(raw, meta);
  ASSERT_TRUE(d) << d.error().ToString();
  EXPECT_DOUBLE_EQ(d->pitch_length_m, 105);  // kloppy: x from -52.5 to 52.5, y -34 to 34.
  EXPECT_DOUBLE_EQ(d->pitch_width_m, 68);
  // kloppy (test_correct_deserialization_v3): 27 records, the first frame 10,
  // the last 60990; period 1 starts at 1 s, period 2 at 6097.7 s.
  ASSERT_EQ(d->frames.size(), 27u);
  EXPECT_EQ(d->frames.front().frame, 10);
  EXPECT_EQ(d->frames.back().frame, 60990);
  EXPECT_DOUBLE_EQ(d->frames.front().time_s, 1);
  const auto second =
      std::find_if(d->frames.begin(), d->frames.end(), [](const auto& f) { return f.period == 2; });
  ASSERT_NE(second, d->frames.end());
  EXPECT_NEAR(second->time_s, 6097.7, 1e-9);
  // kloppy: record 10 has home goalkeeper "133" at (40.46, -0.58) and away
  // goalkeeper "76" at (-41.97, -0.61), SkillCorner's centred metres.
  const int home_gk = FindPlayer(*d, "133"), away_gk = FindPlayer(*d, "76");
  ASSERT_GE(home_gk, 0);
  ASSERT_GE(away_gk, 0);
  EXPECT_EQ(d->players[static_cast<size_t>(home_gk)].team, TeamSide::kHome);
  EXPECT_EQ(d->players[static_cast<size_t>(home_gk)].role, PlayerRole::kGoalkeeper);
  EXPECT_EQ(d->players[static_cast<size_t>(away_gk)].team, TeamSide::kAway);
  EXPECT_EQ(d->players[static_cast<size_t>(away_gk)].role, PlayerRole::kGoalkeeper);
  const auto* h = InFrame(d->frames[10], home_gk);
  const auto* a = InFrame(d->frames[10], away_gk);
  ASSERT_NE(h, nullptr);
  ASSERT_NE(a, nullptr);
  EXPECT_NEAR(h->x_m, 40.46 + 52.5, 1e-9);
  EXPECT_NEAR(h->y_m, 34 + 0.58, 1e-9);
  EXPECT_NEAR(a->x_m, -41.97 + 52.5, 1e-9);
  EXPECT_NEAR(a->y_m, 34 + 0.61, 1e-9);
  // Frame 20's ball (0.0, -0.31) from the file; frames 10-19 have none.
  EXPECT_FALSE(d->frames[0].ball);
  ASSERT_TRUE(d->frames[10].ball);
  EXPECT_NEAR(d->frames[10].ball->x_m, 52.5, 1e-9);
  EXPECT_NEAR(d->frames[10].ball->y_m, 34.31, 1e-9);
  // Directions as the meta data states them (home_team_side), consistent with
  // the home goalkeeper standing at the right goal in period 1.
  ASSERT_EQ(d->periods.size(), 2u);
  EXPECT_EQ(d->Direction(TeamSide::kHome, 1), AttackDirection::kRightToLeft);
  EXPECT_EQ(d->Direction(TeamSide::kHome, 2), AttackDirection::kLeftToRight);
  for (const auto& p : d->periods) EXPECT_TRUE(p.from_metadata);

  auto format = SniffTrackingFormat(raw);
  ASSERT_TRUE(format) << format.error().ToString();
  EXPECT_EQ(*format, TrackingFormat::kSkillCorner);
  auto e = ReadTrackingForEvents(raw, meta, std::nullopt);
  ASSERT_TRUE(e) << e.error().ToString();
  EXPECT_EQ(e->frames.size(), 27u);
}

TEST(SkillCornerTracking, InvalidInput) {
  const auto meta_path = testing::RequireData("kloppy-testfiles/skillcorner_meta_data.json");
  const auto raw_path = testing::RequireData("kloppy-testfiles/skillcorner_v3_raw_data.jsonl");
  const std::string meta = Read(meta_path), raw = Read(raw_path);
  ExpectError(ReadSkillCornerTracking(raw_path.parent_path() / "no-such.jsonl", meta_path),
              "no-such.jsonl");
  ExpectError(ReadTrackingForEvents(raw_path, std::nullopt, std::nullopt), "needs --metadata");
  // Wrong metadata: DFL XML; a JSON without the pitch.
  ExpectError(
      ParseSkillCornerTracking(raw, Read(testing::RequireData("kloppy-testfiles/sportec_meta.xml")),
                               "t.jsonl", "m.json"),
      "m.json: not a JSON object");
  ExpectError(ParseSkillCornerTracking(raw, "{\"players\": []}", "t.jsonl", "m.json"),
              "m.json: no numeric pitch_length");
  // A truncated line names the file and line.
  const size_t third = raw.find('\n', raw.find('\n') + 1);
  ExpectError(ParseSkillCornerTracking(raw.substr(0, third + 30), meta, "t.jsonl", "m.json"),
              "t.jsonl:3: not a JSON object (truncated or malformed line)");
  // A player the meta data does not list (the raw data of another match).
  ExpectError(
      ParseSkillCornerTracking("{\"frame\": 5, \"period\": 1, \"ball_data\": {}, \"player_data\": "
                               "[{\"x\": 1, \"y\": 2, \"player_id\": 9999}]}\n",
                               meta, "t.jsonl", "m.json"),
      "t.jsonl:1: player_data[0]: player_id 9999 is not a player of m.json");
  ExpectError(
      ParseSkillCornerTracking("{\"frame\": 5, \"period\": null}\n", meta, "t.jsonl", "m.json"),
      "t.jsonl: no frame with a period");
}

TEST(PffTracking, KloppyFixtures) {
  const auto meta = testing::RequireData("kloppy-testfiles/pff_metadata_10517.json");
  const auto rosters = testing::RequireData("kloppy-testfiles/pff_rosters_10517.json");
  const auto raw = testing::RequireData("kloppy-testfiles/pff_10517.jsonl");
  auto d = ReadPffTracking(raw, meta, rosters);
  ASSERT_TRUE(d) << d.error().ToString();
  EXPECT_DOUBLE_EQ(d->pitch_length_m, 105);  // kloppy: x -52.5..52.5, y -34..34.
  EXPECT_DOUBLE_EQ(d->pitch_width_m, 68);
  // kloppy (test_correct_deserialization): 200 records in 4 periods; first
  // and last frame of each period.
  ASSERT_EQ(d->frames.size(), 200u);
  const std::pair<long long, long long> bounds[4] = {
      {4630, 99119}, {100240, 196639}, {197541, 226468}, {230627, 265050}};
  for (int p = 0; p < 4; ++p) {
    EXPECT_EQ(d->frames[static_cast<size_t>(50 * p)].frame, bounds[p].first) << p;
    EXPECT_EQ(d->frames[static_cast<size_t>(50 * p)].period, p + 1) << p;
    EXPECT_EQ(d->frames[static_cast<size_t>(50 * p + 49)].frame, bounds[p].second) << p;
  }
  // The first frame's videoTimeMs (154487.821, from the file; 4630 / 29.97 fps).
  EXPECT_NEAR(d->frames[0].time_s, 154.487821, 1e-9);
  // kloppy: home players[0] is 13222 "Nahuel Molina"; away players[0] 4622 "Kingsley Coman".
  const int molina = FindPlayer(*d, "13222"), coman = FindPlayer(*d, "4622");
  ASSERT_GE(molina, 0);
  ASSERT_GE(coman, 0);
  EXPECT_EQ(d->players[static_cast<size_t>(molina)].name, "Nahuel Molina");
  EXPECT_EQ(d->players[static_cast<size_t>(molina)].team, TeamSide::kHome);
  EXPECT_EQ(d->players[static_cast<size_t>(coman)].team, TeamSide::kAway);
  // kloppy: record 0 has Julian Alvarez (home #9) at (4.987, -1.993), Olivier
  // Giroud (away #9) at (0.763, -18.099), the ball at (0.42, 1.59) in PFF's
  // centred metres; kloppy's normalised values (y down) for Alvarez
  // (0.547495238095238, 0.5293088235294118) and the ball confirm y up.
  int alvarez = -1, giroud = -1;
  for (size_t i = 0; i < d->players.size(); ++i) {
    if (d->players[i].name == "Julian Alvarez") alvarez = static_cast<int>(i);
    if (d->players[i].name == "Olivier Giroud") giroud = static_cast<int>(i);
  }
  ASSERT_GE(alvarez, 0);
  ASSERT_GE(giroud, 0);
  const auto* a = InFrame(d->frames[0], alvarez);
  const auto* g = InFrame(d->frames[0], giroud);
  ASSERT_NE(a, nullptr);
  ASSERT_NE(g, nullptr);
  EXPECT_NEAR(a->x_m, 0.547495238095238 * 105, 1e-9);
  EXPECT_NEAR(a->y_m, 0.5293088235294118 * 68, 1e-9);
  EXPECT_NEAR(g->x_m, 0.763 + 52.5, 1e-9);
  EXPECT_NEAR(g->y_m, 34 + 18.099, 1e-9);
  ASSERT_TRUE(d->frames[0].ball);
  EXPECT_NEAR(d->frames[0].ball->x_m, 0.504 * 105, 1e-9);
  EXPECT_NEAR(d->frames[0].ball->y_m, 0.4766176470588235 * 68, 1e-9);
  // kloppy: orientation HOME_AWAY (home attacks left to right in period 1) for
  // 10517 (homeTeamStartLeft), AWAY_HOME for 3812.
  EXPECT_EQ(d->Direction(TeamSide::kHome, 1), AttackDirection::kLeftToRight);
  EXPECT_EQ(d->Direction(TeamSide::kHome, 2), AttackDirection::kRightToLeft);
  ASSERT_EQ(d->periods.size(), 4u);
  for (const auto& p : d->periods) EXPECT_TRUE(p.from_metadata);
  // Argentina's starting goalkeeper in the rosters (positionGroupType GK).
  const int martinez = FindPlayer(*d, "144");  // Emiliano Martinez.
  ASSERT_GE(martinez, 0);
  EXPECT_EQ(d->players[static_cast<size_t>(martinez)].role, PlayerRole::kGoalkeeper);
  EXPECT_EQ(d->players[static_cast<size_t>(martinez)].team, TeamSide::kHome);

  auto r = ReadTrackingForEvents(testing::RequireData("kloppy-testfiles/pff_3812.jsonl"),
                                 testing::RequireData("kloppy-testfiles/pff_metadata_3812.json"),
                                 std::nullopt);  // Sniffed; rosters found by name.
  ASSERT_TRUE(r) << r.error().ToString();
  EXPECT_EQ(r->frames.size(), 100u);  // SOURCES.md: 100 frames.
  EXPECT_EQ(r->Direction(TeamSide::kHome, 1), AttackDirection::kRightToLeft);
  bool ndiaye = false;
  for (const auto& p : r->players) ndiaye |= p.name == "Moussa N'Diaye";  // kloppy's name check.
  EXPECT_TRUE(ndiaye);
}

TEST(PffTracking, InvalidInput) {
  const auto meta_path = testing::RequireData("kloppy-testfiles/pff_metadata_10517.json");
  const auto rosters_path = testing::RequireData("kloppy-testfiles/pff_rosters_10517.json");
  const auto raw_path = testing::RequireData("kloppy-testfiles/pff_10517.jsonl");
  const std::string meta = Read(meta_path), rosters = Read(rosters_path), raw = Read(raw_path);
  ExpectError(ReadPffTracking(raw_path.parent_path() / "no-such.jsonl", meta_path, rosters_path),
              "no-such.jsonl");
  ExpectError(ReadTrackingForEvents(raw_path, std::nullopt, TrackingFormat::kPff),
              "needs --metadata");
  ExpectError(ReadTrackingForEvents(raw_path, rosters_path, TrackingFormat::kPff),
              "cannot find the rosters file");
  ExpectError(ParsePffTracking(raw, rosters, rosters, "t.jsonl", "m.json", "r.json"),
              "m.json: not PFF metadata");
  ExpectError(ParsePffTracking(raw, meta, meta, "t.jsonl", "m.json", "r.json"),
              "r.json: entry 0: needs player and team objects");
  const size_t second = raw.find('\n');
  ExpectError(
      ParsePffTracking(raw.substr(0, second + 100), meta, rosters, "t.jsonl", "m.json", "r.json"),
      "t.jsonl:2: not a JSON object (truncated or malformed line)");
  // The rosters of another match (3812) do not fit 10517's teams.
  ExpectError(ParsePffTracking(raw, meta,
                               Read(testing::RequireData("kloppy-testfiles/pff_rosters_3812.json")),
                               "t.jsonl", "m.json", "r.json"),
              "is neither homeTeam 364 nor awayTeam 363 of m.json");
  ExpectError(ParsePffTracking("{\"frameNum\": 1, \"videoTimeMs\": 0, \"period\": 1, "
                               "\"homePlayersSmoothed\": [{\"jerseyNum\": \"98\", \"x\": 0, "
                               "\"y\": 0}]}\n",
                               meta, rosters, "t.jsonl", "m.json", "r.json"),
              "t.jsonl:1: homePlayersSmoothed[0]: home jersey 98 is not in the rosters r.json");
}

}  // namespace
}  // namespace touchline::io
