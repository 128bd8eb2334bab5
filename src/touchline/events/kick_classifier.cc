#include "touchline/events/kick_classifier.h"

#include <fmt/format.h>

#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include "touchline/util/file.h"

namespace touchline::events {

struct ForestKickClassifier::Impl {
  cv::Ptr<cv::ml::RTrees> forest;
};

ForestKickClassifier::ForestKickClassifier(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ForestKickClassifier::~ForestKickClassifier() = default;

Status KickTrainingOptions::Validate() const {
  if (trees < 1) return InvalidArgument("kick training: trees must be >= 1");
  if (max_depth < 1) return InvalidArgument("kick training: max_depth must be >= 1");
  if (min_samples < 1) return InvalidArgument("kick training: min_samples must be >= 1");
  if (!(shot_weight >= 0)) return InvalidArgument("kick training: shot_weight must be >= 0");
  return OkStatus();
}

Result<std::unique_ptr<ForestKickClassifier>> ForestKickClassifier::Train(
    const std::vector<KickFeatures>& kicks, const std::vector<int>& labels,
    const KickTrainingOptions& options, KickTrainingSummary* summary) {
  TL_RETURN_IF_ERROR(options.Validate());
  if (kicks.size() != labels.size())
    return InvalidArgument("kick training: one label per kick needed");
  int shots = 0;
  for (int l : labels) shots += l == 1;
  const int others = static_cast<int>(labels.size()) - shots;
  if (shots == 0 || others == 0)
    return Degenerate(
        fmt::format("kick training: need shots and other kicks, have {} and {}", shots, others));
  const int nf = static_cast<int>(KickFeatureNames().size());
  cv::Mat x(static_cast<int>(kicks.size()), nf, CV_32F);
  cv::Mat y(static_cast<int>(kicks.size()), 1, CV_32S);
  for (size_t i = 0; i < kicks.size(); ++i) {
    const auto v = KickFeatureVector(kicks[i]);
    for (int j = 0; j < nf; ++j) x.at<float>(static_cast<int>(i), j) = v[static_cast<size_t>(j)];
    y.at<int>(static_cast<int>(i)) = labels[i];
  }
  const double weight =
      options.shot_weight > 0 ? options.shot_weight : static_cast<double>(others) / shots;
  auto impl = std::make_unique<Impl>();
  try {
    impl->forest = cv::ml::RTrees::create();
    impl->forest->setMaxDepth(options.max_depth);
    impl->forest->setMinSampleCount(options.min_samples);
    impl->forest->setPriors(cv::Mat(cv::Matx12f(1.0f, static_cast<float>(weight))));
    impl->forest->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER, options.trees, 0));
    impl->forest->train(cv::ml::TrainData::create(x, cv::ml::ROW_SAMPLE, y));
  } catch (const cv::Exception& e) {
    return InternalError(std::string("kick training: OpenCV: ") + e.what());
  }
  std::unique_ptr<ForestKickClassifier> model(new ForestKickClassifier(std::move(impl)));
  if (summary) {
    int tp = 0, fp = 0;
    for (size_t i = 0; i < kicks.size(); ++i) {
      const bool shot = model->ShotProbability(kicks[i]) >= 0.5;
      tp += shot && labels[i] == 1;
      fp += shot && labels[i] != 1;
    }
    summary->kicks = static_cast<int>(kicks.size());
    summary->shots = shots;
    summary->shot_weight = weight;
    summary->train_precision = tp + fp > 0 ? static_cast<double>(tp) / (tp + fp) : 0;
    summary->train_recall = static_cast<double>(tp) / shots;
  }
  return model;
}

double ForestKickClassifier::ShotProbability(const KickFeatures& features) const {
  const auto v = KickFeatureVector(features);
  cv::Mat sample(1, static_cast<int>(v.size()), CV_32F);
  for (size_t j = 0; j < v.size(); ++j) sample.at<float>(0, static_cast<int>(j)) = v[j];
  cv::Mat votes;
  impl_->forest->getVotes(sample, votes, 0);
  // Row 0 holds the class labels, row 1 the votes for each.
  double shot = 0, total = 0;
  for (int c = 0; c < votes.cols; ++c) {
    const double n = votes.at<int>(1, c);
    total += n;
    if (votes.at<int>(0, c) == 1) shot += n;
  }
  return total > 0 ? shot / total : 0;
}

Status ForestKickClassifier::Save(const std::filesystem::path& path,
                                  const OrderedJson& card) const {
  TL_RETURN_IF_ERROR(EnsureDirectory(path.parent_path().empty() ? "." : path.parent_path()));
  try {
    impl_->forest->save(path.string());
  } catch (const cv::Exception& e) {
    return IoError(fmt::format("{}: cannot write the model: {}", path.string(), e.what()));
  }
  OrderedJson c = card;
  c["model"] = path.filename().string();
  c["kind"] = "shot classifier at kicks (OpenCV ml RTrees)";
  c["features"] = KickFeatureNames();
  c["classes"] = {"other", "shot"};
  return WriteFileAtomic(path.string() + ".card.json", c.dump(2) + "\n");
}

Result<std::unique_ptr<ForestKickClassifier>> ForestKickClassifier::Load(
    const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) return NotFound(path.string() + ": no such model file");
  const std::filesystem::path card_path = path.string() + ".card.json";
  if (std::filesystem::exists(card_path)) {
    TL_ASSIGN_OR_RETURN(Json card, ReadJsonFile(card_path));
    if (!card.contains("features") || card["features"] != Json(KickFeatureNames())) {
      return InvalidArgument(card_path.string() +
                             ": field 'features': not the features this build computes");
    }
  }
  auto impl = std::make_unique<Impl>();
  try {
    impl->forest = cv::ml::RTrees::load(path.string());
  } catch (const cv::Exception& e) {
    return ParseError(fmt::format("{}: not an OpenCV RTrees model: {}", path.string(), e.what()));
  }
  if (!impl->forest || !impl->forest->isTrained() ||
      impl->forest->getVarCount() != static_cast<int>(KickFeatureNames().size())) {
    return ParseError(path.string() + ": not a trained kick classifier");
  }
  return std::unique_ptr<ForestKickClassifier>(new ForestKickClassifier(std::move(impl)));
}

}  // namespace touchline::events
