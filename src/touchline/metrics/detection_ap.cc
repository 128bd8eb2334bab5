#include "touchline/metrics/detection_ap.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace touchline {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

struct Scored {
  double score;
  bool matched;  // At the threshold being evaluated.
};

}  // namespace

std::vector<double> ApOptions::DefaultIouThresholds() {
  // Computed as numpy's linspace does (start + i * step), so a box whose IoU
  // is exactly at a threshold is judged as pycocotools judges it.
  std::vector<double> t;
  const double step = (0.95 - 0.5) / 9.0;
  for (int i = 0; i < 10; ++i) t.push_back(0.5 + i * step);
  return t;
}

Status ApOptions::Validate() const {
  if (iou_thresholds.empty()) return InvalidArgument("ApOptions.iou_thresholds: empty");
  for (double t : iou_thresholds) {
    if (!(t > 0 && t <= 1)) {
      return InvalidArgument(fmt::format("ApOptions.iou_thresholds: {} (must be in (0, 1])", t));
    }
  }
  if (recall_points < 2) {
    return InvalidArgument(
        fmt::format("ApOptions.recall_points: {} (must be >= 2)", recall_points));
  }
  if (!(operating_score >= 0 && operating_score <= 1)) {
    return InvalidArgument(
        fmt::format("ApOptions.operating_score: {} (must be in 0..1)", operating_score));
  }
  if (max_detections_per_image <= 0) {
    return InvalidArgument(fmt::format("ApOptions.max_detections_per_image: {} (must be > 0)",
                                       max_detections_per_image));
  }
  return OkStatus();
}

double MeanIgnoringNan(const std::vector<double>& values) {
  double sum = 0;
  int n = 0;
  for (double v : values) {
    if (std::isfinite(v)) {
      sum += v;
      ++n;
    }
  }
  return n ? sum / n : kNan;
}

ClassApResult EvaluateClassAp(const std::vector<ImageBoxes>& images, const ApOptions& options) {
  ClassApResult result;
  const size_t num_iou = options.iou_thresholds.size();
  // Per threshold, every evaluated detection over all images, in the order
  // pycocotools concatenates them (image by image, best first within one).
  std::vector<std::vector<Scored>> per_iou(num_iou);
  for (const ImageBoxes& image : images) {
    result.num_truth += static_cast<int>(image.truth.size());
    std::vector<int> order(image.detections.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return image.detections[a].score > image.detections[b].score;
    });
    if (static_cast<int>(order.size()) > options.max_detections_per_image) {
      order.resize(options.max_detections_per_image);
    }
    result.num_detections += static_cast<int>(order.size());
    // IoU of every kept detection with every truth box.
    std::vector<std::vector<double>> ious(order.size(), std::vector<double>(image.truth.size()));
    for (size_t d = 0; d < order.size(); ++d) {
      for (size_t g = 0; g < image.truth.size(); ++g) {
        ious[d][g] = IoU(image.detections[order[d]].box, image.truth[g]);
      }
    }
    for (size_t t = 0; t < num_iou; ++t) {
      const double threshold = std::min(options.iou_thresholds[t], 1.0 - 1e-10);
      std::vector<bool> taken(image.truth.size(), false);
      for (size_t d = 0; d < order.size(); ++d) {
        double best = threshold;
        int match = -1;
        for (size_t g = 0; g < image.truth.size(); ++g) {
          // ">=": among equal IoUs the last box wins, as in COCOeval.evaluateImg.
          if (taken[g] || ious[d][g] < best) continue;
          best = ious[d][g];
          match = static_cast<int>(g);
        }
        if (match >= 0) taken[match] = true;
        per_iou[t].push_back({image.detections[order[d]].score, match >= 0});
      }
    }
  }

  const int n_recall = options.recall_points;
  for (size_t t = 0; t < num_iou; ++t) {
    if (result.num_truth == 0) {
      result.ap_per_iou.push_back(kNan);
      continue;
    }
    std::vector<Scored>& dets = per_iou[t];
    std::stable_sort(dets.begin(), dets.end(),
                     [](const Scored& a, const Scored& b) { return a.score > b.score; });
    const size_t n = dets.size();
    std::vector<double> recall(n), precision(n);
    double tp = 0, fp = 0;
    for (size_t i = 0; i < n; ++i) {
      (dets[i].matched ? tp : fp) += 1;
      recall[i] = tp / result.num_truth;
      precision[i] = tp / (tp + fp);
    }
    // Precision envelope: the best precision at this recall or beyond.
    for (size_t i = n; i-- > 1;) precision[i - 1] = std::max(precision[i - 1], precision[i]);
    double sum = 0;
    for (int k = 0; k < n_recall; ++k) {
      const double r = static_cast<double>(k) / (n_recall - 1);
      // First position whose recall reaches r (numpy searchsorted, side='left').
      const auto it = std::lower_bound(recall.begin(), recall.end(), r);
      if (it != recall.end()) sum += precision[it - recall.begin()];
    }
    result.ap_per_iou.push_back(sum / n_recall);

    if (t == 0 || std::abs(options.iou_thresholds[t] - 0.5) < 1e-9) {
      // Best F1 over score cuts; equal scores are cut together.
      double best_f1 = 0;
      double cum_tp = 0;
      double op_tp = 0, op_n = 0;
      for (const Scored& d : dets) {
        if (d.score < options.operating_score) break;
        op_tp += d.matched;
        op_n += 1;
      }
      result.precision_at_operating = op_n > 0 ? op_tp / op_n : 0;
      result.recall_at_operating = op_tp / result.num_truth;
      for (size_t i = 0; i < n; ++i) {
        cum_tp += dets[i].matched;
        if (i + 1 < n && dets[i + 1].score == dets[i].score) continue;
        const double p = cum_tp / static_cast<double>(i + 1);
        const double rc = cum_tp / result.num_truth;
        const double f1 = (p + rc) > 0 ? 2 * p * rc / (p + rc) : 0;
        if (f1 > best_f1) {
          best_f1 = f1;
          result.best_f1 = f1;
          result.precision = p;
          result.recall = rc;
          result.score_threshold = dets[i].score;
        }
      }
    }
  }
  result.ap50 = kNan;
  result.ap75 = kNan;
  for (size_t t = 0; t < num_iou; ++t) {
    if (std::abs(options.iou_thresholds[t] - 0.5) < 1e-9) result.ap50 = result.ap_per_iou[t];
    if (std::abs(options.iou_thresholds[t] - 0.75) < 1e-9) result.ap75 = result.ap_per_iou[t];
  }
  result.ap = result.num_truth == 0 ? kNan : MeanIgnoringNan(result.ap_per_iou);
  return result;
}

}  // namespace touchline
