// Repair of presentation timestamps (PTS) that a decoder reports wrong:
// zero (OpenCV's FFmpeg reader returns 0 ms for a frame without a PTS, as for
// the last frames of many H.264 MP4s with B-frames), missing (not a finite
// number), repeated, going backwards, or jumping forward by more than any gap
// in real footage. Frames with plausible times keep them exactly, so a
// variable frame rate survives; a bad time is replaced by the previous
// frame's time plus the median of the recent frame steps. The policy is in
// doc/concepts.md, "Time".
#pragma once

#include <array>
#include <deque>
#include <optional>
#include <string_view>

#include "touchline/util/ids.h"
#include "touchline/util/status.h"

namespace touchline {

enum class TimestampRepairKind {
  kZero,       // 0 ms after the first frame: OpenCV's value for a frame without a PTS.
  kMissing,    // Not a finite number.
  kRepeated,   // The same value as the frame before.
  kBackwards,  // Before the previous frame's time.
  kJump,       // More than TimestampRepairOptions::max_step_ms after the previous frame.
};
inline constexpr int kTimestampRepairKindCount = 5;

// "zero", "missing", "repeated", "backwards", "jump" (the keys of
// summary.json's timestamp_repairs).
std::string_view ToString(TimestampRepairKind kind);
Result<TimestampRepairKind> TimestampRepairKindFromString(std::string_view name);

struct TimestampRepairCounts {
  std::array<long long, kTimestampRepairKindCount> by_kind{};

  long long& operator[](TimestampRepairKind kind) { return by_kind[static_cast<int>(kind)]; }
  long long operator[](TimestampRepairKind kind) const { return by_kind[static_cast<int>(kind)]; }
  long long total() const;
  // "zero 2, repeated 1" (kinds with a count only); "none" when nothing was repaired.
  std::string ToString() const;
};

struct TimestampRepairOptions {
  // A forward step longer than this is a clock discontinuity (a stream that
  // restarted, an MPEG-TS clock wrap, recordings concatenated byte by byte),
  // not footage: the frame is placed one typical step after the previous one
  // and the later frames keep their spacing from there. Match video has no
  // hole of 10 s between two frames; a screen recording that shows one still
  // picture for longer has that still shortened to one step.
  double max_step_ms = 10000.0;
  // Accepted frame steps whose median is the extrapolated step (8 frames:
  // a third of a second at 25 fps, short enough to follow a frame-rate
  // change, long enough that one odd step does not decide it).
  int history_frames = 8;

  Status Validate() const;
};

// Turns the decoder's timestamps into strictly increasing ones, one frame at
// a time, in decode order. After a bad time, the next frame is first judged
// against the clock before it (an isolated glitch, as at the end of an MP4);
// if it fits only the bad frame's clock, the clock was re-based (stream
// restart, concatenated files) and from then on frames keep their steps
// counted from the repaired time.
class TimestampRepairer {
 public:
  // `nominal_fps` (the container's rate, may be wrong or 0) gives the step
  // only while no real step has been seen: used when the second frame is
  // already bad. Outside 1-1000 fps it is ignored and 40 ms (25 fps) is used.
  explicit TimestampRepairer(const TimestampRepairOptions& options, double nominal_fps = 0);

  struct Repaired {
    time_ms_t time_ms = 0;
    std::optional<TimestampRepairKind> repair;  // Set when the raw time was replaced.
  };
  Repaired Next(double raw_ms);

  const TimestampRepairCounts& counts() const { return counts_; }
  // Median of the recent accepted steps (the fallback before the first one).
  double TypicalStepMs() const;
  // Video time covered so far: the larger of the raw clock's span (largest
  // raw time minus the first) and the repaired span. Used to tell a
  // truncated file from one whose frame count is wrong.
  double CoveredMs() const;
  long long frames() const { return frames_; }

 private:
  void Accept(double time_ms);

  TimestampRepairOptions options_;
  double fallback_step_ms_ = 40.0;
  long long frames_ = 0;
  double offset_ms_ = 0;  // Repaired time = raw time + offset for accepted frames.
  double last_ms_ = 0;    // Last returned time.
  double first_ms_ = 0;
  std::optional<double> previous_raw_ms_;  // Raw time of the frame before (finite only).
  std::optional<double> first_raw_ms_, max_raw_ms_;
  // The last repaired frame (its raw and repaired time), kept until a frame
  // is accepted: the following frame tells a glitch from a re-based clock.
  struct Pending {
    double raw_ms;
    double time_ms;
  };
  std::optional<Pending> pending_;
  std::deque<double> steps_ms_;
  TimestampRepairCounts counts_;
};

}  // namespace touchline
