// Whole-command tests of `touchline tags ...` and `touchline stats
// agreement` (needs the `touchline` binary built): published reference
// values through the CLI, a two-analyst workflow from import to agreement,
// merge and query with clips, and the error paths (exit 1 with file/line,
// exit 2 for bad flags).
#include <gtest/gtest.h>

#include <fstream>

#include "touchline/tagging/internal/process.h"
#include "touchline/testing/test_data.h"
#include "touchline/track/tracking_table.h"
#include "touchline/util/file.h"
#include "touchline/util/json.h"

namespace touchline::tagging {
namespace {

using testing::RunTouchline;

Json ParseOut(const testing::CommandResult& r) {
  auto j = ParseJson(r.out);
  EXPECT_TRUE(j) << r.out << "\n" << r.err;
  return j ? *j : Json();
}

TEST(StatsAgreementCli, PublishedValues) {
  auto sas = testing::RequireData("interrater/sas_cohen_3x3_contingency.csv");
  auto r = RunTouchline("stats agreement --table " + sas.string() + " --method cohen --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  Json j = ParseOut(r);
  EXPECT_EQ(j["method"], "cohen");
  EXPECT_NEAR(j["value"].get<double>(), 0.4842, 5e-5);
  EXPECT_NEAR(j["se"].get<double>(), 0.1380, 5e-5);
  EXPECT_NEAR(j["ci95"][0].get<double>(), 0.2137, 5e-5);
  EXPECT_NEAR(j["ci95"][1].get<double>(), 0.7547, 5e-5);
  EXPECT_EQ(j["n"], 19);
  for (const char* key : {"method", "value", "se", "ci95", "observed", "expected", "n"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  auto lin = RunTouchline("stats agreement --table " + sas.string() +
                          " --method cohen --weights linear --json");
  ASSERT_EQ(lin.exit_code, 0) << lin.err;
  EXPECT_NEAR(ParseOut(lin)["value"].get<double>(), 0.4701, 5e-5);

  auto wiki = testing::RequireData("interrater/wikipedia_fleiss_10subjects_14raters_counts.csv");
  auto f = RunTouchline("stats agreement --table " + wiki.string() + " --method fleiss --json");
  ASSERT_EQ(f.exit_code, 0) << f.err;
  Json fj = ParseOut(f);
  EXPECT_NEAR(fj["value"].get<double>(), 0.210, 5e-4);
  EXPECT_TRUE(fj["ci95"].is_null());

  auto diag = testing::RequireData("interrater/fleiss1971_diagnoses_30subjects_6raters.csv");
  auto d = RunTouchline("stats agreement --table " + diag.string() +
                        " --method fleiss --layout raters --json");
  ASSERT_EQ(d.exit_code, 0) << d.err;
  Json dj = ParseOut(d);
  EXPECT_NEAR(dj["value"].get<double>(), 0.4302445, 5e-8);
  EXPECT_NEAR(dj["z"].get<double>(), 17.65183, 5e-6);

  // Krippendorff (2011) example as a rater matrix with missing cells.
  auto dir = testing::TempDir();
  auto kcsv = dir / "k.csv";
  ASSERT_TRUE(WriteFileAtomic(
      kcsv,
      "A,B,C,D\n1,1,,1\n2,2,3,2\n3,3,3,3\n3,3,3,3\n2,2,2,2\n1,2,3,4\n4,4,4,4\n1,1,2,1\n"
      "2,2,2,2\n,5,5,5\n,,1,1\n,3,,\n"));
  auto k = RunTouchline("stats agreement --table " + kcsv.string() +
                        " --method krippendorff --level interval --json");
  ASSERT_EQ(k.exit_code, 0) << k.err;
  Json kj = ParseOut(k);
  EXPECT_NEAR(kj["value"].get<double>(), 0.849, 5e-4);
  EXPECT_TRUE(kj["se"].is_null());
  EXPECT_EQ(kj["level"], "interval");
}

TEST(StatsAgreementCli, Errors) {
  auto dir = testing::TempDir();
  auto bad = dir / "bad.csv";
  ASSERT_TRUE(WriteFileAtomic(bad, "c1,c2\n1,2\n3,x\n"));
  auto r = RunTouchline("stats agreement --table " + bad.string() + " --method cohen");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("bad.csv:3"), std::string::npos) << r.err;
  auto usage = RunTouchline("stats agreement --table " + bad.string() + " --method kendall");
  EXPECT_EQ(usage.exit_code, 2);
  EXPECT_NE(usage.err.find("--method"), std::string::npos);
  auto missing = RunTouchline("stats agreement --table " + (dir / "none.csv").string());
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("none.csv"), std::string::npos);
}

TEST(TagsCli, TwoAnalystWorkflow) {
  auto dir = testing::TempDir();
  std::string db = (dir / "tags.db").string();
  auto init = RunTouchline("tags init --db " + db);
  ASSERT_EQ(init.exit_code, 0) << init.err;
  EXPECT_EQ(ParseOut(init)["schema_version"], 6);  // doc/database.md: migrations 1-6
  // The hand-computed case of tag_agreement_test.cc, through files.
  ASSERT_TRUE(WriteFileAtomic(
      dir / "alice.csv",
      "start_ms,code,players,q.outcome\n0,attacking.pass.short,H8,success\n"
      "10000,attacking.pass.long,H8,success\n20000,attacking.shot.open_play,H9,failure\n"));
  ASSERT_TRUE(WriteFileAtomic(
      dir / "bob.csv",
      "start_ms,code,players\n400,attacking.pass.short,H8\n10200,attacking.pass.medium,H8\n"
      "30000,attacking.shot.open_play,H9\n"));
  for (const char* who : {"alice", "bob"}) {
    auto imp = RunTouchline("tags import --db " + db + " --match m1 --analyst " + who + " --file " +
                            (dir / (std::string(who) + ".csv")).string());
    ASSERT_EQ(imp.exit_code, 0) << imp.err;
    EXPECT_EQ(ParseOut(imp)["imported"], 3);
  }
  auto agree = RunTouchline("tags agreement --db " + db +
                            " --match m1 --raters alice,bob --tolerance-s 1.0 --json");
  ASSERT_EQ(agree.exit_code, 0) << agree.err;
  Json a = ParseOut(agree);
  EXPECT_EQ(a["events"], 4);
  EXPECT_NEAR(a["levels"][2]["kappa"]["value"].get<double>(), 1.0 / 13.0, 1e-9);
  EXPECT_NEAR(a["levels"][1]["kappa"]["value"].get<double>(), 0.2, 1e-9);
  EXPECT_NEAR(a["sigma_t_s"].get<double>(), std::sqrt(0.05), 1e-9);
  EXPECT_EQ(a["worst_codes"][0], "attacking.shot.open_play");
  auto text = RunTouchline("tags agreement --db " + db + " --match m1 --raters alice,bob");
  ASSERT_EQ(text.exit_code, 0);
  EXPECT_NE(text.out.find("sigma_t = 0.224 s"), std::string::npos) << text.out;

  auto add = RunTouchline(
      "tags add --db " + db +
      " --match m1 --analyst carol --code attacking.pass.through_ball --start-s 61.5 --player H8 "
      "--qualifier outcome=success --check-builtin");
  ASSERT_EQ(add.exit_code, 0) << add.err;
  auto bad_add = RunTouchline("tags add --db " + db +
                              " --match m1 --analyst carol --code defending.block --start-s 1 "
                              "--check-builtin");
  EXPECT_EQ(bad_add.exit_code, 1);
  EXPECT_NE(bad_add.err.find("missing from the schema"), std::string::npos) << bad_add.err;

  auto list = RunTouchline("tags list --db " + db + " --match m1 --analyst alice --json");
  ASSERT_EQ(list.exit_code, 0) << list.err;
  EXPECT_EQ(ParseOut(list).size(), 3u);

  // Sportscode XML export and re-import into another match round-trips.
  auto xml = dir / "m1.xml";
  ASSERT_EQ(
      RunTouchline("tags export --db " + db + " --match m1 --format xml --out " + xml.string())
          .exit_code,
      0);
  auto reimport = RunTouchline("tags import --db " + db +
                               " --match m2 --format xml --analyst x --file " + xml.string());
  ASSERT_EQ(reimport.exit_code, 0) << reimport.err;
  EXPECT_EQ(ParseOut(reimport)["imported"], 7);

  // Roster + tracking, then the chapter's query with clips.
  ASSERT_TRUE(WriteFileAtomic(dir / "roster.csv",
                              "player,name,team,role,shirt_number,track_id\nH8,Eight,A,CM,8,8\n"
                              "H9,Nine,A,ST,9,9\n"));
  ASSERT_EQ(
      RunTouchline("tags roster --db " + db + " --match m1 --file " + (dir / "roster.csv").string())
          .exit_code,
      0);
  std::vector<TrackingRow> rows;
  for (int f = 0; f <= 70 * 25; f += 5) {  // 5 Hz sample of 70 s
    auto row = [&](track_id_t id, Role role, std::string team, double x, double y) {
      TrackingRow r;
      r.frame = f;
      r.time_ms = f * 40.0;
      r.track_id = id;
      r.role = role;
      r.team = std::move(team);
      r.x_m = x;
      r.y_m = y;
      return r;
    };
    rows.push_back(row(1, Role::kGoalkeeper, "A", 3, 34));
    rows.push_back(row(8, Role::kPlayer, "A", 45, 30));
    rows.push_back(row(9, Role::kPlayer, "A", 70, 40));
    rows.push_back(row(20, Role::kGoalkeeper, "B", 102, 34));
    // B's back line sits 45 m from its goal before 30 s and 25 m after.
    rows.push_back(row(21, Role::kPlayer, "B", f * 40.0 < 30000 ? 60 : 80, 30));
    rows.push_back(row(22, Role::kPlayer, "B", 50, 40));
  }
  auto tracks = dir / "tracks.csv";
  ASSERT_TRUE(WriteTrackingCsv(tracks, rows));
  auto merge = RunTouchline("tags merge-tracking --db " + db + " --match m1 --tracking " +
                            tracks.string() + " --tolerance-ms 500 --direction nearest");
  ASSERT_EQ(merge.exit_code, 0) << merge.err;
  Json mj = ParseOut(merge);
  EXPECT_EQ(mj["tags"], 7);
  EXPECT_EQ(mj["merged"], 7);
  auto video = dir / "m1.mp4";
  auto gen = internal::RunProcess({"ffmpeg", "-hide_banner", "-loglevel", "error", "-y", "-f",
                                   "lavfi", "-i", "testsrc=duration=70:size=96x64:rate=10", "-c:v",
                                   "libx264", "-g", "10", "-pix_fmt", "yuv420p", video.string()});
  ASSERT_TRUE(gen && gen->exit_code == 0);
  auto clips = dir / "clips";
  auto q = RunTouchline("tags query --db " + db +
                        " --match m1 --where \"code ^= attacking.pass and player.role = CM and "
                        "opponent.defensive_line_m > 40\" --clips " +
                        clips.string() + " --video " + video.string() + " --json");
  ASSERT_EQ(q.exit_code, 0) << q.err;
  Json qj = ParseOut(q);
  // Passes by H8 (CM) before 30 s: alice 0 s short, 10 s long; bob 0.4 s,
  // 10.2 s. Carol's through ball at 61.5 s is after the line dropped.
  ASSERT_EQ(qj["count"], 4) << qj.dump(2);
  for (const auto& h : qj["hits"]) {
    EXPECT_LT(h["tag"]["start_ms"].get<double>(), 30000);
    EXPECT_TRUE(std::filesystem::exists(h["clip"].get<std::string>())) << h["clip"];
  }
  auto parse_error = RunTouchline("tags query --db " + db + " --where \"code = \"");
  EXPECT_EQ(parse_error.exit_code, 1);
  EXPECT_NE(parse_error.err.find("query column 8: expected a value"), std::string::npos)
      << parse_error.err;
}

TEST(TagsCli, SchemaAndErrors) {
  auto builtin = RunTouchline("tags schema --builtin");
  ASSERT_EQ(builtin.exit_code, 0);
  Json s = ParseOut(builtin);
  EXPECT_EQ(s["name"], "touchline-builtin");
  auto check = RunTouchline("tags schema --check builtin");
  EXPECT_EQ(check.exit_code, 0) << check.out;
  auto dir = testing::TempDir();
  ASSERT_TRUE(WriteFileAtomic(
      dir / "s.json",
      R"({"codes": [{"code": "a", "hotkey": "x"}, {"code": "b", "hotkey": "x"}]})"));
  auto clash = RunTouchline("tags schema --check " + (dir / "s.json").string() + " --json");
  EXPECT_EQ(clash.exit_code, 1);
  EXPECT_EQ(ParseOut(clash)["issues"][0]["kind"], "hotkey_clash");

  std::string db = (dir / "t.db").string();
  auto no_db = RunTouchline("tags list --db " + db);
  EXPECT_EQ(no_db.exit_code, 1);
  EXPECT_NE(no_db.err.find("tags init"), std::string::npos) << no_db.err;
  ASSERT_EQ(RunTouchline("tags init --db " + db).exit_code, 0);
  ASSERT_TRUE(WriteFileAtomic(dir / "bad.xml",
                              "<file><ALL_INSTANCES>\n<instance><start>x</start></instance>\n"));
  auto bad = RunTouchline("tags import --db " + db + " --match m --analyst a --format xml --file " +
                          (dir / "bad.xml").string());
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("bad.xml:"), std::string::npos) << bad.err;
  auto nothing = RunTouchline("tags list --db " + db + " --json");
  EXPECT_EQ(ParseOut(nothing).size(), 0u);  // the failed import stored nothing
  EXPECT_EQ(RunTouchline("tags import --db " + db + " --match m --format pdf --file x").exit_code,
            2);
  EXPECT_EQ(
      RunTouchline("tags merge-tracking --db " + db + " --match m --tracking t.csv --direction up")
          .exit_code,
      2);
  EXPECT_EQ(RunTouchline("tags frobnicate").exit_code, 2);

  // A match's own schema: a flawed one is refused, a clean one is stored and
  // shown; without one the built-in schema is shown.
  const std::string m = " --db " + db + " --match m";
  ASSERT_EQ(RunTouchline("tags add" + m + " --analyst a --code attacking.pass.short --start-s 1").exit_code, 0);
  auto shown = RunTouchline("tags schema --show" + m);
  ASSERT_EQ(shown.exit_code, 0) << shown.err;
  EXPECT_EQ(ParseOut(shown)["own"], false);
  EXPECT_EQ(ParseOut(shown)["schema"]["name"], "touchline-builtin");
  auto refused = RunTouchline("tags schema --set " + (dir / "s.json").string() + m);
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find("hotkey"), std::string::npos) << refused.err;
  ASSERT_TRUE(WriteFileAtomic(dir / "ok.json", R"({"name": "mine", "codes": [{"code": "a", "hotkey": "x"}]})"));
  auto set = RunTouchline("tags schema --set " + (dir / "ok.json").string() + m);
  ASSERT_EQ(set.exit_code, 0) << set.err;
  shown = RunTouchline("tags schema --show" + m);
  EXPECT_EQ(ParseOut(shown)["own"], true);
  EXPECT_EQ(ParseOut(shown)["schema"]["name"], "mine");
  auto no_file = RunTouchline("tags schema --set " + (dir / "none.json").string() + m);
  EXPECT_EQ(no_file.exit_code, 1);
  EXPECT_NE(no_file.err.find("none.json"), std::string::npos) << no_file.err;
  ASSERT_TRUE(WriteFileAtomic(dir / "broken.json", "{\"codes\": ["));
  auto broken = RunTouchline("tags schema --set " + (dir / "broken.json").string() + m);
  EXPECT_EQ(broken.exit_code, 1);
  EXPECT_NE(broken.err.find("broken.json"), std::string::npos) << broken.err;
  EXPECT_EQ(ParseOut(RunTouchline("tags schema --show" + m))["schema"]["name"], "mine");  // Unchanged.
  EXPECT_EQ(RunTouchline("tags schema --show --db " + db).exit_code, 2);  // --match missing
  EXPECT_EQ(RunTouchline("tags schema --show --db " + db + " --match nobody").exit_code, 1);
}

TEST(TagsCli, ImportsMetricaSampleGame) {
  auto csv =
      testing::RequireData("metrica-events/data/Sample_Game_2/Sample_Game_2_RawEventsData.csv");
  auto dir = testing::TempDir();
  std::string db = (dir / "tags.db").string();
  ASSERT_EQ(RunTouchline("tags init --db " + db).exit_code, 0);
  auto imp = RunTouchline("tags import --db " + db + " --match game2 --format metrica-csv --file " +
                          csv.string());
  ASSERT_EQ(imp.exit_code, 0) << imp.err;
  EXPECT_EQ(ParseOut(imp)["imported"], 1935);  // SOURCES.md: 1,935 events
  auto check = RunTouchline("tags schema --check builtin --db " + db + " --json");
  // Metrica events without a built-in equivalent are reported as unknown codes.
  EXPECT_EQ(check.exit_code, 1);
  Json issues = ParseOut(check)["issues"];
  ASSERT_FALSE(issues.empty());
  for (const auto& i : issues)
    EXPECT_TRUE(i["message"].get<std::string>().find("metrica.") != std::string::npos) << i;
}

}  // namespace
}  // namespace touchline::tagging
