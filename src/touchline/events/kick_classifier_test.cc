// The learned shot classifier: trained on two short synthetic matches it
// separates their shots from other kicks, survives a save/load round trip
// with its card, and refuses a missing, foreign or mismatched model file.
#include "touchline/events/kick_classifier.h"

#include <gtest/gtest.h>

#include <cmath>

#include "touchline/events/synthetic_match.h"
#include "touchline/testing/test_data.h"
#include "touchline/util/file.h"

namespace touchline::events {
namespace {

void Collect(std::uint64_t seed, std::vector<KickFeatures>& kicks, std::vector<int>& labels) {
  SyntheticMatchOptions o;
  o.seed = seed;
  o.minutes = 3;
  o.shot_probability_in_range = 0.9;
  auto m = GenerateSyntheticMatch(o);
  ASSERT_TRUE(m);
  auto d = DetectEventsByRules(m->tracking);
  ASSERT_TRUE(d);
  for (const auto& k : d->kicks) {
    bool shot = false;
    for (const auto& e : m->events)
      shot |= e.type == EventType::kShot && std::abs(e.start_s - k.time_s) <= 0.3;
    kicks.push_back(k);
    labels.push_back(shot);
  }
}

TEST(ForestKickClassifier, TrainSaveLoad) {
  std::vector<KickFeatures> kicks;
  std::vector<int> labels;
  Collect(21, kicks, labels);
  Collect(22, kicks, labels);
  KickTrainingOptions options;
  options.trees = 30;
  KickTrainingSummary summary;
  auto model = ForestKickClassifier::Train(kicks, labels, options, &summary);
  ASSERT_TRUE(model) << model.error().ToString();
  EXPECT_GT(summary.shots, 0);
  EXPECT_GT(summary.shot_weight, 1);  // Inverse frequency: shots are rare.
  EXPECT_GE(summary.train_recall, 0.8);
  const auto dir = testing::TempDir();
  ASSERT_TRUE((*model)->Save(dir / "shots.yml", OrderedJson{{"training_data", "test"}}));
  auto card = ReadJsonFile(dir / "shots.yml.card.json");
  ASSERT_TRUE(card);
  EXPECT_EQ((*card)["features"].size(), KickFeatureNames().size());
  EXPECT_EQ((*card)["training_data"], "test");
  auto loaded = ForestKickClassifier::Load(dir / "shots.yml");
  ASSERT_TRUE(loaded) << loaded.error().ToString();
  for (size_t i = 0; i < kicks.size(); ++i)
    EXPECT_DOUBLE_EQ((*loaded)->ShotProbability(kicks[i]), (*model)->ShotProbability(kicks[i]));
  // The hybrid on a held-out synthetic match marks its shots with the
  // classifier's probability.
  // The first seed from 23 on whose 3 minutes hold a shot.
  SyntheticMatchOptions o;
  o.minutes = 3;
  o.shot_probability_in_range = 0.9;
  Result<SyntheticMatch> m = InvalidArgument("none");
  int gt_shots = 0;
  for (o.seed = 23; o.seed < 63 && gt_shots == 0; ++o.seed) {
    m = GenerateSyntheticMatch(o);
    ASSERT_TRUE(m);
    for (const auto& e : m->events) gt_shots += e.type == EventType::kShot;
  }
  ASSERT_GT(gt_shots, 0);
  auto hybrid = DetectEventsByRules(m->tracking, {}, loaded->get());
  ASSERT_TRUE(hybrid);
  int shots = 0;
  for (const auto& e : hybrid->events) {
    if (e.type != EventType::kShot) continue;
    ++shots;
    EXPECT_EQ(e.source, EventSource::kHybrid);
    EXPECT_GE(e.confidence, 0.5);
  }
  EXPECT_GT(shots, 0);
}

TEST(ForestKickClassifier, InvalidInput) {
  KickTrainingOptions options;
  EXPECT_FALSE(ForestKickClassifier::Train({KickFeatures{}}, {0}, options, nullptr));  // No shots.
  EXPECT_FALSE(ForestKickClassifier::Train({KickFeatures{}}, {0, 1}, options, nullptr));
  options.trees = 0;
  EXPECT_FALSE(options.Validate());
  const auto dir = testing::TempDir();
  auto missing = ForestKickClassifier::Load(dir / "none.yml");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("none.yml"), std::string::npos);
  ASSERT_TRUE(WriteFileAtomic(dir / "junk.yml", "%YAML:1.0\nfoo: 3\n"));
  EXPECT_FALSE(ForestKickClassifier::Load(dir / "junk.yml"));
  ASSERT_TRUE(WriteFileAtomic(dir / "junk.yml.card.json", R"({"features": ["x"]})"));
  auto mismatch = ForestKickClassifier::Load(dir / "junk.yml");
  ASSERT_FALSE(mismatch);
  EXPECT_NE(mismatch.error().message.find("features"), std::string::npos);
}

}  // namespace
}  // namespace touchline::events
