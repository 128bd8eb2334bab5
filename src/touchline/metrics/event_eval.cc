#include "touchline/metrics/event_eval.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "touchline/math/linear_assignment.h"

namespace touchline {
namespace {

double F1(int tp, int gt, int pred) {
  return gt + pred > 0 ? 2.0 * tp / static_cast<double>(gt + pred) : 0.0;
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

Status EventEvalOptions::Validate() const {
  if (!(tolerance_s >= 0 && std::isfinite(tolerance_s)))
    return InvalidArgument(
        fmt::format("tolerance_s = {}: must be a finite number >= 0", tolerance_s));
  return OkStatus();
}

Result<EventEvalReport> EvaluateEvents(const std::vector<ScoredEvent>& gt,
                                       const std::vector<ScoredEvent>& pred,
                                       const EventEvalOptions& options) {
  TL_RETURN_IF_ERROR(options.Validate());
  for (const auto* list : {&gt, &pred}) {
    for (const auto& e : *list) {
      if (!std::isfinite(e.time_s))
        return InvalidArgument(fmt::format("event of type '{}': non-finite time", e.type));
    }
  }
  std::set<std::string> types(options.types.begin(), options.types.end());
  if (types.empty()) {
    for (const auto& e : gt) types.insert(e.type);
    for (const auto& e : pred) types.insert(e.type);
  }
  EventEvalReport report;
  report.tolerance_s = options.tolerance_s;
  int tp_all = 0, gt_all = 0, pred_all = 0;
  double macro_sum = 0;
  int macro_n = 0;
  for (const auto& type : types) {
    std::vector<double> g, p;
    for (const auto& e : gt)
      if (e.type == type) g.push_back(e.time_s);
    for (const auto& e : pred)
      if (e.type == type) p.push_back(e.time_s);
    EventTypeScore s;
    s.gt = static_cast<int>(g.size());
    s.pred = static_cast<int>(p.size());
    std::vector<double> errors;
    if (!g.empty() && !p.empty()) {
      // +inf forbids pairs beyond the tolerance; the solver then takes the
      // most pairs possible and, among those, the least total |dt|.
      CostMatrix cost(static_cast<int>(g.size()), static_cast<int>(p.size()), INFINITY);
      for (size_t i = 0; i < g.size(); ++i) {
        for (size_t j = 0; j < p.size(); ++j) {
          const double dt = std::abs(g[i] - p[j]);
          if (dt <= options.tolerance_s) cost.at(static_cast<int>(i), static_cast<int>(j)) = dt;
        }
      }
      for (auto [i, j] : SolveLinearAssignment(cost).Pairs()) {
        errors.push_back(std::abs(g[static_cast<size_t>(i)] - p[static_cast<size_t>(j)]));
      }
    }
    s.tp = static_cast<int>(errors.size());
    s.precision = s.pred > 0 ? static_cast<double>(s.tp) / s.pred : 0;
    s.recall = s.gt > 0 ? static_cast<double>(s.tp) / s.gt : 0;
    s.f1 = F1(s.tp, s.gt, s.pred);
    s.median_time_error_s = Median(errors);
    tp_all += s.tp;
    gt_all += s.gt;
    pred_all += s.pred;
    if (s.gt + s.pred > 0) {
      macro_sum += s.f1;
      ++macro_n;
    }
    report.types[type] = s;
  }
  report.micro_f1 = F1(tp_all, gt_all, pred_all);
  report.macro_f1 = macro_n > 0 ? macro_sum / macro_n : 0;
  return report;
}

}  // namespace touchline
