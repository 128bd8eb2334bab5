// Event detection scores: detected events matched one-to-one to reference
// events of the same type within a time tolerance, by an optimal assignment
// (most matches, then least total time error; Kuhn-Munkres in the form of
// Jonker-Volgenant 1987, math/linear_assignment.h) rather than greedily.
// Per type: precision, recall, F1 and the median time error of the matches;
// overall: micro F1 (pooled counts) and macro F1 (mean over types with any
// reference or detection).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "touchline/util/status.h"

namespace touchline {

// One event reduced to what scoring needs.
struct ScoredEvent {
  std::string type;  // Vocabulary shared by both sides (e.g. Metrica's type names).
  double time_s = 0;
};

struct EventEvalOptions {
  // Largest |t_pred - t_gt| of a match (s).
  double tolerance_s = 1.0;
  // Types to score; empty: every type in either list. Events of other types
  // are ignored.
  std::vector<std::string> types;
  Status Validate() const;
};

struct EventTypeScore {
  int gt = 0, pred = 0, tp = 0;
  double precision = 0, recall = 0, f1 = 0;  // 0 when undefined (no events).
  double median_time_error_s = 0;            // Of the matched pairs; 0 without any.
};

struct EventEvalReport {
  std::map<std::string, EventTypeScore> types;
  double micro_f1 = 0;
  double macro_f1 = 0;
  double tolerance_s = 0;
};

Result<EventEvalReport> EvaluateEvents(const std::vector<ScoredEvent>& gt,
                                       const std::vector<ScoredEvent>& pred,
                                       const EventEvalOptions& options = {});

}  // namespace touchline
