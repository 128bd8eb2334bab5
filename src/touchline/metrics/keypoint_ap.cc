#include "touchline/metrics/keypoint_ap.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>
#include <string>
#include <unordered_set>
#include <utility>

namespace touchline {
namespace {

// np.spacing(1): COCOeval adds it to the OKS area and to the precision
// denominator; kept so that results agree with pycocotools to rounding.
constexpr double kEps = std::numeric_limits<double>::epsilon();

// np.linspace(start, stop, num) as numpy computes it (i * step + start, the
// last value set to stop), so that a recall or OKS landing exactly on a
// threshold is judged as pycocotools judges it (i * 0.01 is not always i / 100).
std::vector<double> Linspace(double start, double stop, int num) {
  std::vector<double> values(num);
  const double step = (stop - start) / (num - 1);
  for (int i = 0; i < num; ++i) values[i] = i * step + start;
  values[num - 1] = stop;
  return values;
}

// Sum in numpy's pairwise order (np.sum / np.mean on a contiguous float64
// array: blocks of up to 128 summed with 8 interleaved accumulators, larger
// arrays split in halves), so that OKS and the AP/AR means round as in
// pycocotools rather than merely agreeing to 1e-15.
double NumpySum(const double* a, size_t n) {
  if (n < 8) {
    double s = 0;
    for (size_t i = 0; i < n; ++i) s += a[i];
    return s;
  }
  if (n <= 128) {
    double r[8];
    for (int j = 0; j < 8; ++j) r[j] = a[j];
    size_t i = 8;
    for (; i < n - n % 8; i += 8) {
      for (int j = 0; j < 8; ++j) r[j] += a[i + j];
    }
    double s = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]));
    for (; i < n; ++i) s += a[i];
    return s;
  }
  size_t half = n / 2;
  half -= half % 8;
  return NumpySum(a, half) + NumpySum(a + half, n - half);
}

// Evaluation state of one prediction at one threshold.
enum class Outcome : std::uint8_t { kFalsePositive, kTruePositive, kIgnored };

// pycocotools' loadRes sets a keypoint result's area to that of the extent of
// all 17 keypoints (labelled or not); it only decides whether an unmatched
// prediction is ignored outside an area range.
double PredictionArea(const KeypointPrediction& p) {
  double x0 = p.keypoints[0][0], x1 = x0, y0 = p.keypoints[0][1], y1 = y0;
  for (const auto& k : p.keypoints) {
    x0 = std::min(x0, k[0]);
    x1 = std::max(x1, k[0]);
    y0 = std::min(y0, k[1]);
    y1 = std::max(y1, k[1]);
  }
  return (x1 - x0) * (y1 - y0);
}

bool IgnoredAlways(const KeypointGroundTruth& g) { return g.iscrowd || g.num_keypoints == 0; }

Status ValidateGroundTruth(const std::vector<KeypointGroundTruth>& ground_truth) {
  std::unordered_set<std::int64_t> ids;
  for (size_t i = 0; i < ground_truth.size(); ++i) {
    const KeypointGroundTruth& g = ground_truth[i];
    const std::string where =
        fmt::format("ground truth #{} (id {}, image {})", i, g.id, g.image_id);
    if (g.id == 0) {
      return InvalidArgument(
          where + ": id 0 (pycocotools reads a match to id 0 as no match; use ids != 0)");
    }
    if (!ids.insert(g.id).second) return InvalidArgument(where + ": duplicate id");
    const Box& b = g.box;
    if (!std::isfinite(b.x_px) || !std::isfinite(b.y_px) || !std::isfinite(b.w_px) ||
        !std::isfinite(b.h_px)) {
      return InvalidArgument(where + ": bbox has a non-finite value");
    }
    if (b.w_px < 0 || b.h_px < 0) {
      return InvalidArgument(
          fmt::format("{}: bbox size {} x {} (must be >= 0)", where, b.w_px, b.h_px));
    }
    if (!std::isfinite(g.area) || g.area < 0) {
      return InvalidArgument(fmt::format("{}: area {} (must be finite and >= 0)", where, g.area));
    }
    int labelled = 0;
    for (int k = 0; k < kCocoNumKeypoints; ++k) {
      const auto& [x, y, v] = g.keypoints[k];
      const std::string kp = fmt::format("{}: keypoint {} ({})", where, k, kCocoKeypointNames[k]);
      if (!std::isfinite(x) || !std::isfinite(y)) {
        return InvalidArgument(fmt::format("{}: x, y = {}, {} (must be finite)", kp, x, y));
      }
      if (v != 0 && v != 1 && v != 2) {
        return InvalidArgument(fmt::format("{}: v = {} (must be 0, 1 or 2)", kp, v));
      }
      labelled += v > 0;
    }
    if (g.num_keypoints != labelled) {
      // COCOeval ignores by num_keypoints but computes OKS from v: a mismatch
      // would make the two disagree.
      return InvalidArgument(fmt::format("{}: num_keypoints {} but {} keypoints have v > 0", where,
                                         g.num_keypoints, labelled));
    }
  }
  return OkStatus();
}

Status ValidatePredictions(const std::vector<KeypointPrediction>& predictions) {
  for (size_t i = 0; i < predictions.size(); ++i) {
    const KeypointPrediction& p = predictions[i];
    const std::string where = fmt::format("prediction #{} (image {})", i, p.image_id);
    if (!std::isfinite(p.score)) {
      return InvalidArgument(fmt::format("{}: score {} (must be finite)", where, p.score));
    }
    for (int k = 0; k < kCocoNumKeypoints; ++k) {
      const auto& [x, y, c] = p.keypoints[k];
      if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(c)) {
        return InvalidArgument(fmt::format("{}: keypoint {} ({}): {}, {}, {} (must be finite)",
                                           where, k, kCocoKeypointNames[k], x, y, c));
      }
    }
  }
  return OkStatus();
}

// One image: its ground truth (input order) and its predictions sorted by
// score (stable) and capped, with the OKS of every pair, as COCOeval's
// computeOks stores them.
struct ImageEval {
  std::vector<int> gts;
  std::vector<int> preds;
  std::vector<std::vector<double>> oks;  // [prediction][gt], positions in the two lists.
};

// Precision samples [threshold][recall point] and final recall [threshold]
// of one area range (COCOeval.accumulate), or nothing when the range has no
// non-ignored ground truth (COCO's -1).
struct AreaCurves {
  bool defined = false;
  std::vector<std::vector<double>> precision;
  std::vector<double> recall;
  int num_gt = 0;
};

AreaCurves EvaluateArea(const std::vector<ImageEval>& images,
                        const std::vector<KeypointGroundTruth>& ground_truth,
                        const std::vector<KeypointPrediction>& predictions,
                        const std::vector<double>& pred_areas, const AreaRange& range,
                        const KeypointEvalOptions& options) {
  const size_t num_t = options.oks_thresholds.size();
  // Every evaluated prediction over all images, images in ascending id order,
  // each image's best first: the order pycocotools concatenates them in.
  std::vector<double> scores;
  std::vector<std::vector<Outcome>> outcomes(num_t);
  int num_gt = 0;
  for (const ImageEval& image : images) {
    // evaluateImg: ignored ground truth (crowd, no keypoints, or area outside
    // the range) moves behind the rest, keeping input order otherwise.
    const auto outside = [&](double area) { return area < range.min_px2 || area > range.max_px2; };
    std::vector<int> order(image.gts.size());
    std::iota(order.begin(), order.end(), 0);
    std::vector<bool> ignore(image.gts.size());
    for (size_t j = 0; j < image.gts.size(); ++j) {
      const KeypointGroundTruth& g = ground_truth[image.gts[j]];
      ignore[j] = IgnoredAlways(g) || outside(g.area);
      num_gt += !ignore[j];
    }
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return !ignore[a] && ignore[b]; });

    for (int p : image.preds) scores.push_back(predictions[p].score);
    for (size_t t = 0; t < num_t; ++t) {
      const double threshold = std::min(options.oks_thresholds[t], 1 - 1e-10);
      std::vector<bool> taken(image.gts.size(), false);
      for (size_t d = 0; d < image.preds.size(); ++d) {
        double best = threshold;
        int match = -1;  // Index into image.gts.
        for (int j : order) {
          const bool crowd = ground_truth[image.gts[j]].iscrowd;
          if (taken[j] && !crowd) continue;  // Crowd regions absorb any number of predictions.
          // Once matched to a regular person, never settle for an ignored one.
          if (match >= 0 && !ignore[match] && ignore[j]) break;
          // ">=": among equal OKS the later person wins, as in evaluateImg.
          if (image.oks[d][j] < best) continue;
          best = image.oks[d][j];
          match = j;
        }
        Outcome outcome;
        if (match >= 0) {
          taken[match] = true;
          outcome = ignore[match] ? Outcome::kIgnored : Outcome::kTruePositive;
        } else {
          outcome =
              outside(pred_areas[image.preds[d]]) ? Outcome::kIgnored : Outcome::kFalsePositive;
        }
        outcomes[t].push_back(outcome);
      }
    }
  }

  AreaCurves curves;
  curves.num_gt = num_gt;
  if (num_gt == 0) return curves;
  curves.defined = true;
  std::vector<int> rank(scores.size());
  std::iota(rank.begin(), rank.end(), 0);
  // np.argsort(-scores, kind='mergesort'): stable, best first.
  std::stable_sort(rank.begin(), rank.end(), [&](int a, int b) { return scores[a] > scores[b]; });
  const std::vector<double> recall_points = Linspace(0, 1, options.recall_points);
  const size_t n = rank.size();
  for (size_t t = 0; t < num_t; ++t) {
    std::vector<double> rc(n), pr(n);
    double tp = 0, fp = 0;
    for (size_t i = 0; i < n; ++i) {
      const Outcome o = outcomes[t][rank[i]];
      tp += o == Outcome::kTruePositive;
      fp += o == Outcome::kFalsePositive;
      rc[i] = tp / num_gt;
      pr[i] = tp / (fp + tp + kEps);
    }
    curves.recall.push_back(n ? rc[n - 1] : 0.0);
    // Precision envelope: the best precision at this recall or beyond.
    for (size_t i = n; i-- > 1;) {
      if (pr[i] > pr[i - 1]) pr[i - 1] = pr[i];
    }
    std::vector<double> q(recall_points.size(), 0.0);
    for (size_t r = 0; r < recall_points.size(); ++r) {
      // First position whose recall reaches the point (searchsorted 'left');
      // points beyond the final recall read 0.
      const auto it = std::lower_bound(rc.begin(), rc.end(), recall_points[r]);
      if (it == rc.end()) break;
      q[r] = pr[it - rc.begin()];
    }
    curves.precision.push_back(std::move(q));
  }
  return curves;
}

double Mean(const std::vector<double>& values) {
  return NumpySum(values.data(), values.size()) / values.size();
}

std::optional<size_t> ThresholdIndex(const std::vector<double>& thresholds, double value) {
  // Exact comparison, as summarize's np.where(iouThr == p.iouThrs).
  for (size_t t = 0; t < thresholds.size(); ++t) {
    if (thresholds[t] == value) return t;
  }
  return std::nullopt;
}

// COCOeval.summarize: AP is the mean of all precision samples of the
// selected thresholds, AR the mean of their final recalls.
void Summarize(const AreaCurves& c, const std::vector<double>& thresholds,
               std::optional<double>* ap, std::optional<double>* ar,
               std::optional<double>* ap50 = nullptr, std::optional<double>* ar50 = nullptr,
               std::optional<double>* ap75 = nullptr, std::optional<double>* ar75 = nullptr) {
  if (!c.defined) return;
  std::vector<double> all;
  for (const auto& q : c.precision) all.insert(all.end(), q.begin(), q.end());
  *ap = Mean(all);
  *ar = Mean(c.recall);
  const auto at = [&](double value, std::optional<double>* p, std::optional<double>* r) {
    if (p == nullptr) return;
    if (const auto t = ThresholdIndex(thresholds, value)) {
      *p = Mean(c.precision[*t]);
      *r = c.recall[*t];
    }
  };
  at(0.5, ap50, ar50);
  at(0.75, ap75, ar75);
}

}  // namespace

KeypointSigmas KeypointEvalOptions::CocoSigmas() {
  KeypointSigmas sigmas = {.26, .25, .25,  .35,  .35, .79, .79, .72, .72,
                           .62, .62, 1.07, 1.07, .87, .87, .89, .89};
  // Divided (not multiplied by 0.1) as pycocotools' np.array([...]) / 10.0.
  for (double& s : sigmas) s /= 10.0;
  return sigmas;
}

std::vector<double> KeypointEvalOptions::DefaultOksThresholds() { return Linspace(0.5, 0.95, 10); }

Status KeypointEvalOptions::Validate() const {
  for (int k = 0; k < kCocoNumKeypoints; ++k) {
    if (!(sigmas[k] > 0) || !std::isfinite(sigmas[k])) {
      return InvalidArgument(fmt::format("KeypointEvalOptions.sigmas[{}] ({}): {} (must be > 0)", k,
                                         kCocoKeypointNames[k], sigmas[k]));
    }
  }
  if (max_detections < 1) {
    return InvalidArgument(
        fmt::format("KeypointEvalOptions.max_detections: {} (must be >= 1)", max_detections));
  }
  if (oks_thresholds.empty()) {
    return InvalidArgument("KeypointEvalOptions.oks_thresholds: empty");
  }
  for (size_t t = 0; t < oks_thresholds.size(); ++t) {
    const double v = oks_thresholds[t];
    if (!(v > 0 && v <= 1)) {
      return InvalidArgument(
          fmt::format("KeypointEvalOptions.oks_thresholds[{}]: {} (must be in (0, 1])", t, v));
    }
    if (t > 0 && !(v > oks_thresholds[t - 1])) {
      return InvalidArgument(fmt::format(
          "KeypointEvalOptions.oks_thresholds[{}]: {} (must be strictly increasing)", t, v));
    }
  }
  if (recall_points < 2) {
    return InvalidArgument(
        fmt::format("KeypointEvalOptions.recall_points: {} (must be >= 2)", recall_points));
  }
  const std::pair<const char*, const AreaRange*> ranges[] = {
      {"all_area", &all_area}, {"medium_area", &medium_area}, {"large_area", &large_area}};
  for (const auto& [name, r] : ranges) {
    if (std::isnan(r->min_px2) || std::isnan(r->max_px2) || r->min_px2 > r->max_px2) {
      return InvalidArgument(fmt::format("KeypointEvalOptions.{}: [{}, {}] (need min <= max)", name,
                                         r->min_px2, r->max_px2));
    }
  }
  return OkStatus();
}

double ComputeOks(const KeypointGroundTruth& gt, const KeypointPrediction& prediction,
                  const KeypointSigmas& sigmas) {
  int labelled = 0;
  for (const auto& k : gt.keypoints) labelled += k[2] > 0;
  // Without labelled keypoints, the distance is to the box grown by its own
  // size on each side (COCOeval's "ignore region" bounds).
  const double x0 = gt.box.x_px - gt.box.w_px, x1 = gt.box.x_px + gt.box.w_px * 2;
  const double y0 = gt.box.y_px - gt.box.h_px, y1 = gt.box.y_px + gt.box.h_px * 2;
  std::array<double, kCocoNumKeypoints> terms;
  size_t n = 0;
  for (int k = 0; k < kCocoNumKeypoints; ++k) {
    const double xd = prediction.keypoints[k][0], yd = prediction.keypoints[k][1];
    double dx, dy;
    if (labelled > 0) {
      if (!(gt.keypoints[k][2] > 0)) continue;
      dx = xd - gt.keypoints[k][0];
      dy = yd - gt.keypoints[k][1];
    } else {
      dx = std::max(0.0, x0 - xd) + std::max(0.0, xd - x1);
      dy = std::max(0.0, y0 - yd) + std::max(0.0, yd - y1);
    }
    const double var = (sigmas[k] * 2) * (sigmas[k] * 2);
    // Same operation order as COCOeval: d^2 / vars / (area + eps) / 2.
    const double e = (dx * dx + dy * dy) / var / (gt.area + kEps) / 2;
    terms[n++] = std::exp(-e);
  }
  return NumpySum(terms.data(), n) / n;
}

Result<KeypointEvalResult> EvaluateKeypoints(const std::vector<KeypointGroundTruth>& ground_truth,
                                             const std::vector<KeypointPrediction>& predictions,
                                             const KeypointEvalOptions& options) {
  TL_RETURN_IF_ERROR(options.Validate());
  TL_RETURN_IF_ERROR(ValidateGroundTruth(ground_truth));
  TL_RETURN_IF_ERROR(ValidatePredictions(predictions));

  KeypointEvalResult result;
  std::map<std::int64_t, ImageEval> by_image;  // Ascending image id, as COCOeval's imgIds.
  for (size_t i = 0; i < ground_truth.size(); ++i) {
    by_image[ground_truth[i].image_id].gts.push_back(static_cast<int>(i));
    result.num_gt_ignored += IgnoredAlways(ground_truth[i]);
  }
  for (size_t i = 0; i < predictions.size(); ++i) {
    by_image[predictions[i].image_id].preds.push_back(static_cast<int>(i));
  }
  std::vector<double> pred_areas(predictions.size());
  for (size_t i = 0; i < predictions.size(); ++i) pred_areas[i] = PredictionArea(predictions[i]);

  std::vector<ImageEval> images;
  images.reserve(by_image.size());
  for (auto& [id, image] : by_image) {
    std::stable_sort(image.preds.begin(), image.preds.end(),
                     [&](int a, int b) { return predictions[a].score > predictions[b].score; });
    if (static_cast<int>(image.preds.size()) > options.max_detections) {
      result.num_predictions_dropped +=
          static_cast<int>(image.preds.size()) - options.max_detections;
      image.preds.resize(options.max_detections);
    }
    result.num_predictions += static_cast<int>(image.preds.size());
    image.oks.assign(image.preds.size(), std::vector<double>(image.gts.size()));
    for (size_t d = 0; d < image.preds.size(); ++d) {
      for (size_t g = 0; g < image.gts.size(); ++g) {
        image.oks[d][g] =
            ComputeOks(ground_truth[image.gts[g]], predictions[image.preds[d]], options.sigmas);
      }
    }
    images.push_back(std::move(image));
  }
  result.num_images = static_cast<int>(images.size());

  const auto& thresholds = options.oks_thresholds;
  const AreaCurves all =
      EvaluateArea(images, ground_truth, predictions, pred_areas, options.all_area, options);
  const AreaCurves medium =
      EvaluateArea(images, ground_truth, predictions, pred_areas, options.medium_area, options);
  const AreaCurves large =
      EvaluateArea(images, ground_truth, predictions, pred_areas, options.large_area, options);
  result.num_gt = all.num_gt;
  Summarize(all, thresholds, &result.ap, &result.ar, &result.ap50, &result.ar50, &result.ap75,
            &result.ar75);
  Summarize(medium, thresholds, &result.ap_medium, &result.ar_medium);
  Summarize(large, thresholds, &result.ap_large, &result.ar_large);
  if (all.defined) {
    for (size_t t = 0; t < thresholds.size(); ++t) {
      result.ap_per_threshold.push_back(Mean(all.precision[t]));
      result.ar_per_threshold.push_back(all.recall[t]);
    }
  }
  return result;
}

}  // namespace touchline
