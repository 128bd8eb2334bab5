#include "touchline/pipeline/frame_policy.h"

#include <algorithm>
#include <cmath>

namespace touchline {

Status FramePolicyOptions::Validate() const {
  if (!(detection_hz >= 0) || !std::isfinite(detection_hz)) {
    return InvalidArgument("analyze: detection_hz must be >= 0 (0 = every frame)");
  }
  if (line_refine_interval_frames < 1) {
    return InvalidArgument("analyze: line_refine_interval_frames must be >= 1");
  }
  if (auto_calibration_interval_frames < 1) {
    return InvalidArgument("analyze: auto_calibration_interval_frames must be >= 1");
  }
  if (auto_calibration_max_interval_frames < 1) {
    return InvalidArgument("analyze: auto_calibration_max_interval_frames must be >= 1");
  }
  if (line_search_every_tries < 0) {
    return InvalidArgument("analyze: line_search_every_tries must be >= 0 (0: never)");
  }
  if (max_misaligned_frames < 1)
    return InvalidArgument("analyze: max_misaligned_frames must be >= 1");
  return OkStatus();
}

FramePolicy::FramePolicy(FramePolicyOptions options) : options_(options) {}

int FramePolicy::CalibrationTryGap() const {
  const int n = options_.auto_calibration_interval_frames;
  const int m = std::max(n, options_.auto_calibration_max_interval_frames);
  long long gap = n;
  for (int k = 1; k < failed_tries_ && gap < m; ++k) gap *= 2;
  return static_cast<int>(std::min<long long>(gap, m));
}

void FramePolicy::PlanDetection(FrameWork* work) {
  const double t = work->frame.time_ms;
  bool detect = true;
  if (options_.detection_hz > 0 && !first_frame_ && !work->cut) {
    // Half a millisecond of slack: 25 fps timestamps are multiples of 40 ms
    // but repaired or rounded ones may sit a hair early.
    detect = t + 0.5 >= next_detection_ms_;
  }
  if (detect) {
    ++detections_planned_;
    if (options_.detection_hz > 0) {
      const double interval_ms = 1000.0 / options_.detection_hz;
      // The schedule advances by one interval; a gap in the video (or a
      // shot start) restarts it from this frame.
      next_detection_ms_ = (first_frame_ || work->cut || t - next_detection_ms_ > interval_ms)
                               ? t + interval_ms
                               : next_detection_ms_ + interval_ms;
    }
  }
  first_frame_ = false;
  work->plan.detect = detect;
}

void FramePolicy::PlanCalibration(FrameWork* work) {
  FramePlan& p = work->plan;
  p.anchor_given = frames_ == 0 && options_.has_given_calibration;
  if (work->cut) {
    frames_since_refine_ = 0;
    misaligned_frames_ = 0;
    last_valid_ = false;
    failed_tries_ = 0;
  }
  p.refine_lines = !last_valid_ || frames_since_refine_ + 1 >= options_.line_refine_interval_frames;
  p.drop_calibration = misaligned_frames_ > options_.max_misaligned_frames;
  if (p.drop_calibration) misaligned_frames_ = 0;
  p.try_lines = options_.auto_calibration &&
                (work->cut || frames_since_lines_ < 0 ||
                 frames_since_lines_ >= CalibrationTryGap());
  p.lines_first = work->cut;
  // The line search on failed tries N, 3N, 7N, 15N, ... (N =
  // line_search_every_tries): the gap doubles after each search that did
  // not calibrate either, so a view that never calibrates (a fixed fish-eye
  // camera, a long close-up) costs a few searches, not one every N tries
  // for the whole match.
  const int n = options_.line_search_every_tries;
  p.line_search = false;
  if (n > 0 && failed_tries_ > 0 && failed_tries_ % n == 0) {
    const long long k = failed_tries_ / n + 1;
    p.line_search = (k & (k - 1)) == 0;
  }
}

void FramePolicy::ObserveCalibration(const FrameWork& work) {
  ++frames_;
  const bool valid = work.calibration.valid;
  if (work.calibration_step == CalibrationStep::kFromLines) {
    frames_since_lines_ = 0;
    failed_tries_ = valid ? 0 : failed_tries_ + 1;
  } else if (work.calibration_step == CalibrationStep::kLastFailed) {
    ++frames_since_lines_;
  }
  const bool followed = work.calibration_step == CalibrationStep::kTracked ||
                        work.calibration_step == CalibrationStep::kGiven;
  if (followed) {
    misaligned_frames_ = valid ? 0 : misaligned_frames_ + 1;
  } else if (valid) {
    misaligned_frames_ = 0;
  }
  const bool flow_only =
      work.calibration_step == CalibrationStep::kTracked && !work.plan.refine_lines;
  frames_since_refine_ = flow_only ? frames_since_refine_ + 1 : 0;
  last_valid_ = valid;
}

void FramePolicy::SaveCalibrationState(StateWriter& out) const {
  out.Section("frame_policy");
  out.Pod(frames_);
  out.Pod(frames_since_refine_);
  out.Pod(last_valid_);
  out.Pod(misaligned_frames_);
  out.Pod(frames_since_lines_);
  out.Pod(failed_tries_);
}

Status FramePolicy::LoadCalibrationState(StateReader& in) {
  in.Section("frame_policy");
  in.Pod(&frames_);
  in.Pod(&frames_since_refine_);
  in.Pod(&last_valid_);
  in.Pod(&misaligned_frames_);
  in.Pod(&frames_since_lines_);
  in.Pod(&failed_tries_);
  return in.status();
}

}  // namespace touchline
