// How a run of `touchline analyze` ended (complete, failed, interrupted by a
// signal), the stop request it checks once per frame, and the summary.json
// keys that report the ending and the state of the input (timestamp repairs,
// decode errors, truncation); doc/formats.md, "summary.json".
#pragma once

#include <atomic>
#include <optional>
#include <string>
#include <string_view>

#include "touchline/util/json.h"
#include "touchline/video/frame_source.h"

namespace touchline {

enum class RunStatus {
  kComplete,     // Every frame (up to --max-frames) processed, every output written.
  kFailed,       // Stopped by an error; the outputs written so far are kept.
  kInterrupted,  // Stopped by a stop request (SIGINT, SIGTERM); outputs finalised.
};
// "complete", "failed", "interrupted" (summary.json "status").
std::string_view ToString(RunStatus status);
std::optional<RunStatus> RunStatusFromString(std::string_view name);

struct RunOutcome {
  RunStatus status = RunStatus::kComplete;
  std::string reason;  // Empty when complete: the error message, or the signal.
  // When not complete: frames fully processed before the stop, which is the
  // index of the first frame not processed (or not rendered).
  std::optional<long long> frame;
};

// Set to a signal number (or any non-zero value) to ask a run to stop; the
// run reads it once per frame. A lock-free atomic, so a signal handler may
// store into it and do nothing else.
using StopFlag = std::atomic<int>;
static_assert(StopFlag::is_always_lock_free);

// True when `stop` is set. The first time, records the interruption in
// *outcome ("interrupted by SIGTERM (stage)", frame), so a later check in
// another stage keeps the first stop's place.
bool CheckStop(const StopFlag* stop, std::string_view stage, long long frame, RunOutcome* outcome);

// "SIGINT", "SIGTERM", or "signal N".
std::string SignalName(int signal_number);

// summary.json: "status" and, when not complete, "reason" and "frame".
void WriteRunOutcome(const RunOutcome& outcome, OrderedJson* summary);
// summary.json: "timestamp_repairs" {"total", one key per kind},
// "decode_errors", "truncated".
void WriteDecodeReport(const DecodeReport& report, OrderedJson* summary);

}  // namespace touchline
