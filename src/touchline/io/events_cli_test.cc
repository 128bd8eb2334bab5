// Whole-command tests of `touchline events` and `touchline eval events`
// (needs the built binary): the Game 3 excerpt end to end with the JSON
// report keys of issue 14, and the error paths (exit 1 naming the file,
// exit 2 for bad flags).
#include <gtest/gtest.h>

#include "touchline/events/event.h"
#include "touchline/testing/test_data.h"
#include "touchline/util/file.h"
#include "touchline/util/json.h"

namespace touchline {
namespace {

using testing::RunTouchline;

TEST(EventsCli, Game3EndToEnd) {
  const auto dir = testing::RequireData("metrica-tracking-game3-excerpt");
  const auto gt =
      testing::RequireData("metrica-events/data/Sample_Game_3/Sample_Game_3_events.json");
  const auto tmp = testing::TempDir();
  auto r = RunTouchline("events --tracking " + (dir / "tracking.txt").string() + " --out " +
                        (tmp / "events.json").string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto summary = ParseJson(r.out);
  ASSERT_TRUE(summary) << r.out;
  EXPECT_EQ((*summary)["frames"], 2100);
  EXPECT_TRUE(std::filesystem::exists(tmp / "events.csv"));
  auto events = events::ReadEventsJson(tmp / "events.json");
  ASSERT_TRUE(events) << events.error().ToString();
  EXPECT_GT(events->size(), 40u);
  r = RunTouchline("eval events --gt " + gt.string() + " --gt-format metrica-json --pred " +
                   (tmp / "events.json").string() + " --tolerance-s 1 --to-s 84 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = ParseJson(r.out);
  ASSERT_TRUE(j) << r.out;
  for (const char* type :
       {"PASS", "CARRY", "RECOVERY", "BALL LOST", "CHALLENGE", "SET PIECE", "BALL OUT", "SHOT"}) {
    ASSERT_TRUE((*j)["types"].contains(type)) << type;
    for (const char* key : {"gt", "pred", "tp", "precision", "recall", "f1", "time_error_s"})
      EXPECT_TRUE((*j)["types"][type].contains(key)) << type << " " << key;
  }
  EXPECT_EQ((*j)["types"]["PASS"]["gt"], 22);
  EXPECT_EQ((*j)["types"]["CARRY"]["gt"], 25);
  EXPECT_GE((*j)["types"]["PASS"]["f1"].get<double>(), 0.85);
  EXPECT_GE((*j)["types"]["CARRY"]["f1"].get<double>(), 0.70);
  EXPECT_TRUE((*j)["types"]["PASS"]["time_error_s"].contains("median"));
  EXPECT_TRUE(j->contains("micro_f1"));
  EXPECT_TRUE(j->contains("macro_f1"));
  // Into the tag store as the analyst `auto`.
  const std::string db = (tmp / "tags.db").string();
  r = RunTouchline("tags init --db " + db);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunTouchline("tags import --db " + db + " --match game3 --format touchline-events --file " +
                   (tmp / "events.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto imported = ParseJson(r.out);
  ASSERT_TRUE(imported) << r.out;
  EXPECT_EQ((*imported)["imported"].get<size_t>(), events->size());
  r = RunTouchline("tags list --db " + db + " --match game3 --analyst auto");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("attacking.pass.short"), std::string::npos);
  EXPECT_NE(r.out.find("events.throw_in"), std::string::npos);
  // Touchline events as ground truth: scoring a file against itself is perfect.
  r = RunTouchline("eval events --gt " + (tmp / "events.json").string() +
                   " --gt-format touchline --pred " + (tmp / "events.json").string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto self = ParseJson(r.out);
  ASSERT_TRUE(self);
  EXPECT_DOUBLE_EQ((*self)["micro_f1"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ((*self)["types"]["pass"]["f1"].get<double>(), 1.0);
}

TEST(EventsCli, SynthMatchRoundTrip) {
  const auto tmp = testing::TempDir();
  auto r = RunTouchline("synth match --seed 2 --minutes 0.5 --out " + tmp.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto gt = events::ReadEventsJson(tmp / "events.json");
  ASSERT_TRUE(gt) << gt.error().ToString();
  EXPECT_GT(gt->size(), 10u);
  r = RunTouchline("events --tracking " + (tmp / "tracks.csv").string() + " --out " +
                   (tmp / "pred.json").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = RunTouchline("eval events --gt " + (tmp / "events.json").string() +
                   " --gt-format touchline --pred " + (tmp / "pred.json").string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = ParseJson(r.out);
  ASSERT_TRUE(j) << r.out;
  EXPECT_GE((*j)["types"]["pass"]["f1"].get<double>(), 0.9);
  // The hybrid: a shot model trained on a short synthetic match with shots.
  r = RunTouchline("events train --seeds 22 --minutes 2 --shot-probability 0.9 --trees 10 --out " +
                   (tmp / "model" / "shots.yml").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto card = ReadJsonFile(tmp / "model" / "shots.yml.card.json");
  ASSERT_TRUE(card) << r.out;
  EXPECT_EQ((*card)["trees"], 10);
  r = RunTouchline("events --tracking " + (tmp / "tracks.csv").string() + " --out " +
                   (tmp / "hybrid.json").string() + " --engine hybrid --model " +
                   (tmp / "model" / "shots.yml").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(events::ReadEventsJson(tmp / "hybrid.json"));
  r = RunTouchline("events --tracking " + (tmp / "tracks.csv").string() + " --engine hybrid");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--model"), std::string::npos) << r.err;
  r = RunTouchline("events train --seeds x --out " + (tmp / "m.yml").string());
  EXPECT_EQ(r.exit_code, 2);
  r = RunTouchline("synth match --minutes 0 --out " + tmp.string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("minutes"), std::string::npos) << r.err;
}

// Figures of a run of `eval events` on the Game 3 excerpt (start frame <=
// 2100, tolerance 1 s) for events.json at `pred`.
Json ScoreGame3(const std::filesystem::path& pred) {
  const auto gt =
      testing::RequireData("metrica-events/data/Sample_Game_3/Sample_Game_3_events.json");
  auto r = RunTouchline("eval events --gt " + gt.string() + " --gt-format metrica-json --pred " +
                        pred.string() + " --tolerance-s 1 --to-s 84 --json");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  auto j = ParseJson(r.out);
  EXPECT_TRUE(j) << r.out;
  return j ? *j : Json();
}

// The standalone learned engine with the committed model (trained on
// synthetic matches only, models/events/learned.yml.gz.card.json) on the
// real Metrica excerpt it never saw: the figures of bench/RESULTS.md are
// the floors.
TEST(EventsCli, LearnedEngineOnGame3) {
  const auto dir = testing::RequireData("metrica-tracking-game3-excerpt");
  const std::filesystem::path model =
      std::filesystem::path(TOUCHLINE_SOURCE_DIR) / "models/events/learned.yml.gz";
  const auto tmp = testing::TempDir();
  auto r =
      RunTouchline("events --tracking " + (dir / "tracking.txt").string() + " --out " +
                   (tmp / "learned.json").string() + " --engine learned --model " + model.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto events = events::ReadEventsJson(tmp / "learned.json");
  ASSERT_TRUE(events) << events.error().ToString();
  for (const auto& e : *events) EXPECT_EQ(e.source, events::EventSource::kLearned);
  const Json j = ScoreGame3(tmp / "learned.json");
  EXPECT_GE(j["types"]["PASS"]["f1"].get<double>(), 0.87);
  EXPECT_GE(j["types"]["CARRY"]["f1"].get<double>(), 0.91);
  EXPECT_GE(j["types"]["SET PIECE"]["f1"].get<double>(), 1.0);
  r = RunTouchline("events --tracking " + (dir / "tracking.txt").string() + " --engine learned");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--model"), std::string::npos) << r.err;
  r = RunTouchline("events --tracking " + (dir / "tracking.txt").string() +
                   " --engine learned --model " + (tmp / "learned.json").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("learned.json"), std::string::npos) << r.err;
  r = RunTouchline("events train --engine learned --seeds 1-2 --valid-seeds 2 --out " +
                   (tmp / "m.yml").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--valid-seeds"), std::string::npos) << r.err;
}

TEST(EventsCli, InvalidInput) {
  const auto tmp = testing::TempDir();
  auto r = RunTouchline("events --tracking " + (tmp / "missing.txt").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("missing.txt"), std::string::npos) << r.err;
  r = RunTouchline("events --tracking x --format statsperform");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--format"), std::string::npos) << r.err;
  r = RunTouchline("events");
  EXPECT_EQ(r.exit_code, 2);
  ASSERT_TRUE(WriteFileAtomic(tmp / "bad.json", "{\"format\": \"touchline-events\"}"));
  r = RunTouchline("eval events --gt " + (tmp / "bad.json").string() +
                   " --gt-format touchline --pred " + (tmp / "bad.json").string());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("bad.json"), std::string::npos) << r.err;
  r = RunTouchline("eval events --gt a --gt-format sportscode --pred b");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--gt-format"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace touchline
