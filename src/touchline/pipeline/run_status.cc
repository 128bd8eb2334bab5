#include "touchline/pipeline/run_status.h"

#include <csignal>

#include <fmt/format.h>

namespace touchline {

std::string_view ToString(RunStatus status) {
  switch (status) {
    case RunStatus::kComplete:
      return "complete";
    case RunStatus::kFailed:
      return "failed";
    case RunStatus::kInterrupted:
      return "interrupted";
  }
  return "failed";
}

std::optional<RunStatus> RunStatusFromString(std::string_view name) {
  for (RunStatus s : {RunStatus::kComplete, RunStatus::kFailed, RunStatus::kInterrupted}) {
    if (ToString(s) == name) return s;
  }
  return std::nullopt;
}

std::string SignalName(int signal_number) {
  if (signal_number == SIGINT) return "SIGINT";
  if (signal_number == SIGTERM) return "SIGTERM";
  return fmt::format("signal {}", signal_number);
}

bool CheckStop(const StopFlag* stop, std::string_view stage, long long frame, RunOutcome* outcome) {
  if (stop == nullptr) return false;
  const int value = stop->load(std::memory_order_relaxed);
  if (value == 0) return false;
  if (outcome->status == RunStatus::kComplete) {
    outcome->status = RunStatus::kInterrupted;
    outcome->reason = fmt::format("interrupted by {} ({})", SignalName(value), stage);
    outcome->frame = frame;
  }
  return true;
}

void WriteRunOutcome(const RunOutcome& outcome, OrderedJson* summary) {
  (*summary)["status"] = std::string(ToString(outcome.status));
  if (outcome.status == RunStatus::kComplete) return;
  (*summary)["reason"] = outcome.reason;
  (*summary)["frame"] = outcome.frame ? OrderedJson(*outcome.frame) : OrderedJson();
}

void WriteDecodeReport(const DecodeReport& report, OrderedJson* summary) {
  OrderedJson repairs = OrderedJson::object();
  repairs["total"] = report.timestamp_repairs.total();
  for (TimestampRepairKind kind :
       {TimestampRepairKind::kZero, TimestampRepairKind::kMissing, TimestampRepairKind::kRepeated,
        TimestampRepairKind::kBackwards, TimestampRepairKind::kJump}) {
    repairs[std::string(ToString(kind))] = report.timestamp_repairs[kind];
  }
  (*summary)["timestamp_repairs"] = repairs;
  (*summary)["decode_errors"] = report.decode_errors;
  (*summary)["truncated"] = report.truncated;
}

}  // namespace touchline
