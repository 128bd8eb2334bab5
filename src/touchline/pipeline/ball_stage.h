// Ball stage: the ball of each frame from a ball tracker of track/
// (track/ball_tracker.h), fed with the frame's ball and people detections,
// its calibration, the camera motion and the image. On frames between two
// detector runs it gets no ball detections (and no image, so no detection
// window either), so a tracker that predicts carries the ball and the
// greedy baseline reports none.
#pragma once

#include <memory>

#include "touchline/pipeline/stage.h"
#include "touchline/track/ball_tracker.h"

namespace touchline {

struct BallStageOptions {
  // The tracker the analyze wiring builds: kalman (default) or greedy.
  BallTrackerOptions tracker;
  // Kalman: a window detector (the frame detector's model at the window
  // size, on a full-resolution crop around the prediction) when no frame
  // detection fits the ball.
  bool window = true;
  Status Validate() const { return tracker.Validate(); }
};

class BallStage : public Stage {
 public:
  explicit BallStage(std::unique_ptr<BallTracker> tracker) : tracker_(std::move(tracker)) {}
  std::string_view Name() const override { return "ball"; }
  // Appends the ball row (if any) to work.rows.
  Status Process(FrameWork& work) override;
  // Forgets the ball; ball ids keep counting.
  void OnCut() override { tracker_->Reset(); }
  const BallTracker& tracker() const { return *tracker_; }
  // The stage's state for a checkpoint (math/state_io.h; analyze --resume).
  void SaveState(StateWriter& out) const {
    out.Section("ball");
    tracker_->SaveState(out);
  }
  Status LoadState(StateReader& in) {
    in.Section("ball");
    return tracker_->LoadState(in);
  }

 private:
  std::unique_ptr<BallTracker> tracker_;
};

}  // namespace touchline
