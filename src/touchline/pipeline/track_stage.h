// Track stage: people boxes into player tracks. The camera motion since the
// previous frame moves the tracks' Kalman predictions: the pitch tracker's
// flow fit when the calibrate stage followed the camera (work.camera_motion
// set), else estimated here (track/camera_motion.h); the tracker (SORT or ByteTrack,
// track/tracker.h) associates the frame's boxes (detections, or boxes carried by flow), and every
// confirmed, matched track gives a row: the matched box (not the Kalman
// estimate, which lags behind a player who changes pace), its foot point
// and, when calibrated and inside the visible part of the pitch, its pitch
// position. A position that implies a speed no player reaches is dropped
// for that frame (the box stays, its confidence halved); speeds are
// smoothed exponentially.
#pragma once

#include <memory>
#include <unordered_map>

#include "touchline/math/state_io.h"
#include "touchline/pipeline/stage.h"
#include "touchline/track/camera_motion.h"
#include "touchline/track/tracker.h"

namespace touchline {

struct TrackStageOptions {
  TrackerOptions tracker;
  CameraMotionOptions camera_motion;
  // Top sprint speeds are about 10 m/s; 12 leaves room for foot-point noise.
  double max_player_speed_mps = 12.0;
  // Time constant of the speed smoothing (ms).
  double speed_smoothing_ms = 320.0;
  Status Validate() const;
};

class TrackStage : public Stage {
 public:
  static Result<std::unique_ptr<TrackStage>> Create(const TrackStageOptions& options);
  std::string_view Name() const override { return "track"; }
  // Sets work.camera_motion (unless given), work.rows (players: role and team unknown
  // until the team stage), work.row_person, work.removed_tracks.
  Status Process(FrameWork& work) override;
  // Forgets every track, the camera motion and the speeds; ids keep counting.
  void OnCut() override;
  // Estimates the camera motion between two frames of this size
  // (WarmUpFrame) with an estimator of its own: the stage's state is left
  // as it is.
  Status WarmUp(cv::Size frame_size) const;
  // The stage's state for a checkpoint (math/state_io.h; analyze --resume).
  void SaveState(StateWriter& out) const;
  Status LoadState(StateReader& in);

 private:
  explicit TrackStage(const TrackStageOptions& options)
      : options_(options), motion_(options.camera_motion) {}
  struct Speed {
    std::optional<cv::Point2d> last_m;
    time_ms_t last_ms = 0;
    std::optional<double> speed_mps;
  };
  TrackStageOptions options_;
  std::unique_ptr<Tracker> tracker_;
  CameraMotionTracker motion_;
  std::unordered_map<track_id_t, Speed> speeds_;
};

}  // namespace touchline
