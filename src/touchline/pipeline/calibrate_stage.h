// Calibrate stage: the frame's pitch homography. A given calibration
// anchors the first frame; the pitch tracker (calib/pitch_tracker.h)
// follows the camera by optical flow and re-anchors on the painted lines
// when the plan says so; a lost calibration is recovered from the last
// homography or from the pitch lines alone (calib/line_calibration.h,
// through CalibrateFromPitchLines below). When and in which order is the
// policy's (frame_policy.h); this stage carries it out.
#pragma once

#include <optional>
#include <string>

#include "touchline/calib/line_calibration.h"
#include "touchline/calib/pitch_tracker.h"
#include "touchline/geometry/homography.h"
#include "touchline/geometry/pitch_model.h"
#include "touchline/pipeline/stage.h"

namespace touchline {

struct CalibrateStageOptions {
  PitchTrackerOptions pitch_tracker;
  LineCalibrationOptions line_calibration;
  Status Validate() const;
};

// A calibration file (calib.json) for the video: its homography and pitch
// model. Errors name the file: unreadable, or made for another image size.
struct GivenCalibration {
  Homography homography;
  PitchModel pitch;
};
Result<GivenCalibration> LoadGivenCalibration(const std::string& path, int width_px, int height_px,
                                              const std::string& video);

class CalibrateStage : public Stage {
 public:
  // `given`: the calibration of the first frame, if any.
  CalibrateStage(PitchModel pitch, std::optional<Homography> given,
                 const CalibrateStageOptions& options);
  std::string_view Name() const override { return "calibrate"; }
  // Sets work.calibration, work.calibration_step and, when valid,
  // work.homography and work.region.
  Status Process(FrameWork& work) override;
  // Forgets the calibration (the next shot is calibrated from its lines
  // first); the last homography stays as a starting guess.
  void OnCut() override { tracker_.Reset(); }

  int line_tries() const { return line_tries_; }
  int line_calibrations() const { return line_calibrations_; }
  long long calibrated_frames() const { return calibrated_frames_; }

 private:
  Status TryLast(FrameWork& work, const std::vector<Box>& people);
  Status TryLines(FrameWork& work, const std::vector<Box>& people);
  // The calibration of one frame from nothing but its pitch lines (the
  // calib/ entry point this stage uses; a model-based calibrator slots in
  // here).
  Result<Homography> CalibrateFromPitchLines(const FrameWork& work, const std::vector<Box>& people);

  PitchModel pitch_;
  std::optional<Homography> given_;
  CalibrateStageOptions options_;
  PitchTracker tracker_;
  int line_tries_ = 0;
  int line_calibrations_ = 0;
  long long calibrated_frames_ = 0;
};

}  // namespace touchline
