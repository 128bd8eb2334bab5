// The learned part of the hybrid event engine: a random forest (Breiman
// 2001; OpenCV ml RTrees, doc/dependencies.md) that decides whether a kick
// is a shot from what the ball did after it (KickFeatures in
// rule_engine.h). Shots are rare (about one kick in fifty), so training
// weights the classes by their inverse frequency (RTrees class priors). A
// model is an OpenCV YAML file with a model card beside it
// (MODEL.card.json: features, training data, counts, parameters).
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "touchline/events/rule_engine.h"
#include "touchline/util/json.h"
#include "touchline/util/status.h"

namespace touchline::events {

struct KickTrainingOptions {
  int trees = 100;      // Forest size; 100 is plenty for 11 features.
  int max_depth = 8;    // Limits over-fitting on a few hundred shots.
  int min_samples = 5;  // Smallest node that is split.
  // Weight of the shot class relative to other kicks; 0: n_other / n_shot
  // (inverse frequency).
  double shot_weight = 0;
  Status Validate() const;
};

struct KickTrainingSummary {
  int kicks = 0;
  int shots = 0;
  double shot_weight = 0;
  double train_precision = 0, train_recall = 0;  // On the training kicks themselves.
};

class ForestKickClassifier : public KickClassifier {
 public:
  // Trains on kicks with labels (1 shot, 0 other).
  static Result<std::unique_ptr<ForestKickClassifier>> Train(const std::vector<KickFeatures>& kicks,
                                                             const std::vector<int>& labels,
                                                             const KickTrainingOptions& options,
                                                             KickTrainingSummary* summary);
  // Loads MODEL (and checks its card's feature list when the card exists).
  static Result<std::unique_ptr<ForestKickClassifier>> Load(const std::filesystem::path& path);
  // Writes MODEL and MODEL.card.json (`card` is merged into the card).
  Status Save(const std::filesystem::path& path, const OrderedJson& card) const;

  double ShotProbability(const KickFeatures& features) const override;
  ~ForestKickClassifier() override;

 private:
  struct Impl;
  explicit ForestKickClassifier(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace touchline::events
