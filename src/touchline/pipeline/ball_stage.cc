#include "touchline/pipeline/ball_stage.h"

namespace touchline {

Status BallStage::Process(FrameWork& work) {
  BallFrame ball_frame;
  ball_frame.frame = work.frame.index;
  ball_frame.time_ms = work.frame.time_ms;
  ball_frame.balls = work.balls;
  ball_frame.people = work.people;
  ball_frame.homography = work.homography;
  ball_frame.image_from_previous = work.camera_motion;
  // The image (for the Kalman tracker's detection window) only on frames the
  // detector ran on: between them the detection rate's budget holds and the
  // tracker predicts.
  ball_frame.image = work.detected ? &work.frame.image : nullptr;
  TL_ASSIGN_OR_RETURN(auto row, tracker_->Update(ball_frame));
  if (row) {
    row->frame = work.frame.index;
    row->time_ms = work.frame.time_ms;
    work.rows.push_back(*row);
  }
  return OkStatus();
}

}  // namespace touchline
