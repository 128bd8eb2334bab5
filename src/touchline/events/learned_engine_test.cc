// The standalone learned event engine: trained on one short synthetic match
// it finds the passes, carries and restarts of another (ground truth: what
// the generator did), the same training gives the same model, a saved model
// loads back to the same probabilities, and bad models and options are
// refused with a message naming what is wrong. (The committed model on the
// real Metrica excerpt is tested through the CLI, io/events_cli_test.cc.)
#include "touchline/events/learned_engine.h"

#include <gtest/gtest.h>

#include <cmath>

#include "touchline/events/synthetic_match.h"
#include "touchline/testing/test_data.h"
#include "touchline/util/file.h"

namespace touchline::events {
namespace {

SyntheticMatch Match(std::uint64_t seed, double minutes) {
  SyntheticMatchOptions o;
  o.seed = seed;
  o.minutes = minutes;
  o.out_probability = 0.2;  // Some restarts in a short match.
  auto m = GenerateSyntheticMatch(o);
  EXPECT_TRUE(m) << m.error().ToString();
  return std::move(*m);
}

// F1 of one type: detections matched to reference events within 1 s, each
// used once, greedily in time order (enough for a floor).
double F1(const std::vector<Event>& gt, const std::vector<Event>& pred, EventType type) {
  std::vector<double> g, p;
  for (const auto& e : gt)
    if (e.type == type) g.push_back(e.start_s);
  for (const auto& e : pred)
    if (e.type == type) p.push_back(e.start_s);
  std::vector<bool> used(p.size(), false);
  int tp = 0;
  for (double t : g) {
    for (size_t j = 0; j < p.size(); ++j) {
      if (!used[j] && std::abs(p[j] - t) <= 1.0) {
        used[j] = true;
        ++tp;
        break;
      }
    }
  }
  return g.size() + p.size() > 0 ? 2.0 * tp / static_cast<double>(g.size() + p.size()) : 0;
}

struct Trained {
  std::unique_ptr<LearnedEventModel> model;
  LearnedTrainingSummary summary;
};

Trained Train(const SyntheticMatch& m) {
  const FrameFeatures f = ComputeFrameFeatures(m.tracking);
  LearnedTrainingOptions o;
  o.trees = 12;
  o.max_depth = 10;
  Trained t;
  auto model = LearnedEventModel::Train({f}, {FrameLabels(m.tracking, f, m.events)}, o, &t.summary);
  EXPECT_TRUE(model) << model.error().ToString();
  t.model = std::move(*model);
  return t;
}

TEST(LearnedEngine, FindsTheEventsOfAnotherMatch) {
  const SyntheticMatch train = Match(41, 2);
  const Trained t = Train(train);
  ASSERT_TRUE(t.model);
  // Rare classes weigh more than "no event" (inverse frequency).
  ASSERT_EQ(t.summary.priors.size(), 2u);
  EXPECT_DOUBLE_EQ(t.summary.priors[0][0], 1.0);
  EXPECT_GT(t.summary.priors[0][1], 5.0);      // Pass.
  EXPECT_GT(t.summary.class_counts[1][1], 0);  // Carry rows.
  const SyntheticMatch test = Match(42, 2);
  auto events = DetectEventsLearned(test.tracking, *t.model);
  ASSERT_TRUE(events) << events.error().ToString();
  EXPECT_GE(F1(test.events, *events, EventType::kPass), 0.9);
  EXPECT_GE(F1(test.events, *events, EventType::kCarry), 0.9);
  EXPECT_GE(F1(test.events, *events, EventType::kThrowIn), 0.5);
  for (const auto& e : *events) {
    EXPECT_EQ(e.source, EventSource::kLearned);
    EXPECT_GE(e.confidence, 0.0);
    EXPECT_LE(e.confidence, 1.0);
    if (e.type == EventType::kPass && e.outcome == Outcome::kSuccess) {
      EXPECT_FALSE(e.receiver.empty());
      EXPECT_NE(e.receiver, e.player);
    }
  }
}

TEST(LearnedEngine, DeterministicAndSaveLoad) {
  const SyntheticMatch train = Match(43, 1);
  const Trained a = Train(train);
  const Trained b = Train(train);
  ASSERT_TRUE(a.model && b.model);
  const FrameFeatures f = ComputeFrameFeatures(train.tracking);
  ASSERT_EQ(f.rows.front().size(), FrameFeatureNames().size());
  const auto pa = a.model->Probabilities(f);
  EXPECT_EQ(pa, b.model->Probabilities(f));
  const auto dir = testing::TempDir();
  LearnedDecodeOptions d = DefaultLearnedDecode();
  d.thresholds[1][1] = 0.4;
  a.model->set_decode(d);
  ASSERT_TRUE(a.model->Save(dir / "learned.yml.gz", OrderedJson{{"training_data", "test"}}));
  auto card = ReadJsonFile(dir / "learned.yml.gz.card.json");
  ASSERT_TRUE(card);
  EXPECT_EQ((*card)["features"].size(), FrameFeatureNames().size());
  EXPECT_EQ((*card)["training_data"], "test");
  auto loaded = LearnedEventModel::Load(dir / "learned.yml.gz");
  ASSERT_TRUE(loaded) << loaded.error().ToString();
  EXPECT_EQ((*loaded)->Probabilities(f), pa);
  EXPECT_DOUBLE_EQ((*loaded)->decode().thresholds[1][1], 0.4);
}

TEST(LearnedEngine, InvalidInput) {
  const auto dir = testing::TempDir();
  auto missing = LearnedEventModel::Load(dir / "none.yml");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("none.yml"), std::string::npos);
  ASSERT_TRUE(WriteFileAtomic(dir / "other.yml", "%YAML:1.0\n---\nanswer: 42\n"));
  auto other = LearnedEventModel::Load(dir / "other.yml");
  ASSERT_FALSE(other);
  EXPECT_NE(other.error().message.find("not a Touchline learned event model"), std::string::npos);
  ASSERT_TRUE(WriteFileAtomic(dir / "other.yml.card.json", "{\"features\": [\"x\"]}"));
  auto card = LearnedEventModel::Load(dir / "other.yml");
  ASSERT_FALSE(card);
  EXPECT_NE(card.error().message.find("features"), std::string::npos);
  // Labels that do not fit the rows, and a match without events.
  const SyntheticMatch m = Match(44, 0.5);
  const FrameFeatures f = ComputeFrameFeatures(m.tracking);
  auto bad = LearnedEventModel::Train({f}, {{{0}, {0}}}, {}, nullptr);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("one label per row"), std::string::npos);
  std::vector<std::vector<int>> none(2, std::vector<int>(f.rows.size(), 0));
  EXPECT_FALSE(LearnedEventModel::Train({f}, {none}, {}, nullptr));
  LearnedTrainingOptions o;
  o.trees = 0;
  EXPECT_FALSE(LearnedEventModel::Train({f}, {none}, o, nullptr));
  LearnedDecodeOptions d = DefaultLearnedDecode();
  d.thresholds[0][1] = 1.5;
  auto probs = std::vector<std::vector<std::vector<float>>>(2);
  auto decoded = DecodeLearnedEvents(m.tracking, f, probs, d);
  ASSERT_FALSE(decoded);
  EXPECT_NE(decoded.error().message.find("threshold"), std::string::npos);
}

}  // namespace
}  // namespace touchline::events
