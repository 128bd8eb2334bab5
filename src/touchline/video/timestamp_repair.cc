#include "touchline/video/timestamp_repair.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>

namespace touchline {

namespace {
constexpr TimestampRepairKind kAllKinds[] = {
    TimestampRepairKind::kZero, TimestampRepairKind::kMissing, TimestampRepairKind::kRepeated,
    TimestampRepairKind::kBackwards, TimestampRepairKind::kJump};
}  // namespace

std::string_view ToString(TimestampRepairKind kind) {
  switch (kind) {
    case TimestampRepairKind::kZero:
      return "zero";
    case TimestampRepairKind::kMissing:
      return "missing";
    case TimestampRepairKind::kRepeated:
      return "repeated";
    case TimestampRepairKind::kBackwards:
      return "backwards";
    case TimestampRepairKind::kJump:
      return "jump";
  }
  return "missing";
}

Result<TimestampRepairKind> TimestampRepairKindFromString(std::string_view name) {
  for (TimestampRepairKind kind : kAllKinds) {
    if (ToString(kind) == name) return kind;
  }
  return InvalidArgument(fmt::format(
      "unknown timestamp repair kind '{}' (expected zero, missing, repeated, backwards or jump)",
      name));
}

long long TimestampRepairCounts::total() const {
  long long n = 0;
  for (long long c : by_kind) n += c;
  return n;
}

std::string TimestampRepairCounts::ToString() const {
  std::string text;
  for (TimestampRepairKind kind : kAllKinds) {
    if ((*this)[kind] == 0) continue;
    text +=
        fmt::format("{}{} {}", text.empty() ? "" : ", ", touchline::ToString(kind), (*this)[kind]);
  }
  return text.empty() ? "none" : text;
}

Status TimestampRepairOptions::Validate() const {
  if (!(max_step_ms > 0) || !std::isfinite(max_step_ms)) {
    return InvalidArgument(
        fmt::format("TimestampRepairOptions.max_step_ms: {} (must be > 0)", max_step_ms));
  }
  if (history_frames < 1) {
    return InvalidArgument(
        fmt::format("TimestampRepairOptions.history_frames: {} (must be >= 1)", history_frames));
  }
  return OkStatus();
}

TimestampRepairer::TimestampRepairer(const TimestampRepairOptions& options, double nominal_fps)
    : options_(options) {
  if (nominal_fps >= 1.0 && nominal_fps <= 1000.0) fallback_step_ms_ = 1000.0 / nominal_fps;
}

double TimestampRepairer::TypicalStepMs() const {
  if (steps_ms_.empty()) return fallback_step_ms_;
  std::vector<double> sorted(steps_ms_.begin(), steps_ms_.end());
  const auto mid = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), mid, sorted.end());
  return *mid;
}

double TimestampRepairer::CoveredMs() const {
  if (frames_ == 0) return 0;
  double covered = last_ms_ - first_ms_;
  if (first_raw_ms_ && max_raw_ms_) covered = std::max(covered, *max_raw_ms_ - *first_raw_ms_);
  return covered;
}

void TimestampRepairer::Accept(double time_ms) {
  if (frames_ > 0) {
    steps_ms_.push_back(time_ms - last_ms_);
    while (static_cast<int>(steps_ms_.size()) > options_.history_frames) steps_ms_.pop_front();
  }
  last_ms_ = time_ms;
  pending_.reset();
}

TimestampRepairer::Repaired TimestampRepairer::Next(double raw_ms) {
  Repaired out;
  const bool finite = std::isfinite(raw_ms);
  if (finite) {
    if (!first_raw_ms_) first_raw_ms_ = raw_ms;
    max_raw_ms_ = max_raw_ms_ ? std::max(*max_raw_ms_, raw_ms) : raw_ms;
  }
  if (frames_ == 0) {
    // The first frame defines the clock: whatever finite time it has is kept
    // (a stream may start anywhere); without one it starts at 0.
    out.time_ms = finite ? raw_ms : 0.0;
    if (!finite) out.repair = TimestampRepairKind::kMissing;
    first_ms_ = out.time_ms;
    last_ms_ = out.time_ms;
  } else if (!finite) {
    out.repair = TimestampRepairKind::kMissing;
  } else {
    auto plausible = [&](double candidate) {
      const double step = candidate - last_ms_;
      return step > 0 && step <= options_.max_step_ms;
    };
    const double on_old_clock = raw_ms + offset_ms_;
    if (raw_ms != 0.0 && plausible(on_old_clock)) {
      out.time_ms = on_old_clock;
      Accept(out.time_ms);
    } else if (pending_ && raw_ms > pending_->raw_ms &&
               raw_ms - pending_->raw_ms <= options_.max_step_ms &&
               plausible(pending_->time_ms + (raw_ms - pending_->raw_ms))) {
      // Two frames in step on a new clock: it was re-based, not a glitch.
      offset_ms_ = pending_->time_ms - pending_->raw_ms;
      out.time_ms = raw_ms + offset_ms_;
      Accept(out.time_ms);
    } else if (raw_ms == 0.0) {
      out.repair = TimestampRepairKind::kZero;
    } else if (previous_raw_ms_ && raw_ms == *previous_raw_ms_) {
      out.repair = TimestampRepairKind::kRepeated;
    } else if (on_old_clock <= last_ms_) {
      out.repair = TimestampRepairKind::kBackwards;
    } else {
      out.repair = TimestampRepairKind::kJump;
    }
  }
  if (out.repair && frames_ > 0) {
    out.time_ms = last_ms_ + TypicalStepMs();
    if (finite) pending_ = Pending{raw_ms, out.time_ms};
    last_ms_ = out.time_ms;
  }
  if (out.repair) ++counts_[*out.repair];
  if (finite) previous_raw_ms_ = raw_ms;
  ++frames_;
  return out;
}

}  // namespace touchline
