// Calibrate stage: the frame's pitch homography. A given calibration
// anchors the first frame; the pitch tracker (calib/pitch_tracker.h)
// follows the camera by optical flow and re-anchors on the painted lines
// when the plan says so; a lost calibration is recovered from the last
// homography or from the pitch lines alone (calib/line_calibration.h,
// through CalibrateFromPitchLines below). When and in which order is the
// policy's (frame_policy.h); this stage carries it out.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "touchline/calib/image_calibration.h"
#include "touchline/calib/line_calibration.h"
#include "touchline/calib/pitch_tracker.h"
#include "touchline/geometry/homography.h"
#include "touchline/geometry/pitch_model.h"
#include "touchline/math/state_io.h"
#include "touchline/pipeline/stage.h"

namespace touchline {

struct CalibrateStageOptions {
  PitchTrackerOptions pitch_tracker;
  LineCalibrationOptions line_calibration;
  // Run the calibration from the image (landmark model, line search: about
  // a second, more at 720p+ or under load) in a background thread instead
  // of on the frame that needs it (real time: the per-frame path keeps its
  // latency budget). While it runs the frames stay uncalibrated and the
  // camera is followed by flow from the frame it was started on; its
  // homography is carried along that flow to the frame it is handed over
  // on and anchored there (line re-anchoring included).
  bool background = false;
  // With background: hand the result over exactly this many frames after
  // the frame it was started on, waiting for it if need be (deterministic:
  // the same frames get the same calibration on every run); 0 = on the
  // first frame after it is done, never waiting (real time).
  int handover_frames = 0;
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

// The affine map closest (least squares over a 5x5 grid of points spanning
// the image) to an image-to-image homography: the camera motion the player
// tracker takes (track/tracker.h), from the pitch tracker's flow fit.
cv::Matx23d AffineFromHomography(const cv::Matx33d& image_from_previous, cv::Size image_size);

class CalibrateStage : public Stage {
 public:
  // `given`: the calibration of the first frame, if any.
  CalibrateStage(PitchModel pitch, std::optional<Homography> given,
                 const CalibrateStageOptions& options);
  ~CalibrateStage() override;
  std::string_view Name() const override { return "calibrate"; }
  // Sets work.calibration, work.calibration_step and, when valid,
  // work.homography and work.region; when the pitch tracker followed the
  // camera by flow, also work.camera_motion (AffineFromHomography of its
  // frame-to-frame fit), which the track stage then uses as it is.
  Status Process(FrameWork& work) override;
  // Forgets the calibration (the next shot is calibrated from its lines
  // first); the last homography stays as a starting guess.
  // A background calibration still running belongs to the previous shot:
  // its result is dropped.
  void OnCut() override;
  // Runs the calibration from the image once (landmark model, no line
  // search) on a frame of this size (WarmUpFrame), which loads the model
  // and pays OpenCV's first forward pass before the live feed starts; the
  // stage's state and counts are left as they are. An error only when
  // the model cannot be loaded or run (a refused calibration is the
  // expected outcome).
  Status WarmUp(cv::Size frame_size) const;

  // Calibrations from the image tried (in the background: started) and
  // accepted.
  int line_tries() const { return line_tries_; }
  int line_calibrations() const { return line_calibrations_; }
  // Of the accepted ones, those the landmark model found (the rest: the
  // line search).
  int model_calibrations() const { return model_calibrations_; }
  long long calibrated_frames() const { return calibrated_frames_; }
  // The stage's state for a checkpoint (math/state_io.h; analyze --resume);
  // not with options.background (real time, which writes no checkpoints:
  // a calibration in flight in a thread cannot be saved).
  void SaveState(StateWriter& out) const;
  Status LoadState(StateReader& in);

 private:
  Status TryLast(FrameWork& work, const std::vector<Box>& people);
  Status TryLines(FrameWork& work, const std::vector<Box>& people);
  // Background calibration: start it, follow the camera while it runs,
  // hand its result over (CalibrateStageOptions::background).
  Status TryLinesInBackground(FrameWork& work, const std::vector<Box>& people);
  Status HandOver(FrameWork& work, const std::vector<Box>& people, Result<ImageCalibration> found);
  void CountAccepted(ImageCalibrationMethod source);
  // The calibration of one frame from nothing but its pitch lines (the
  // calib/ entry point this stage uses; a model-based calibrator slots in
  // here).
  Result<ImageCalibration> CalibrateFromPitchLines(const FrameWork& work,
                                                   const std::vector<Box>& people);

  PitchModel pitch_;
  std::optional<Homography> given_;
  CalibrateStageOptions options_;
  PitchTracker tracker_;
  // The background calibration in flight: the frame it was started on, the
  // camera followed from there by flow (`scout_`, anchored on the identity,
  // so its homography is the image motion since that frame; `scout_lost_`
  // when the flow lost it), and the thread.
  struct Background;
  std::unique_ptr<Background> background_;
  bool start_pending_ = false;
  int line_tries_ = 0;
  int line_calibrations_ = 0;
  int model_calibrations_ = 0;
  long long calibrated_frames_ = 0;
};

}  // namespace touchline
