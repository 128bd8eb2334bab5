// Carry stage: between two detector runs (FramePlan::detect false) the
// people boxes of the previous frame are carried into this one by sparse
// optical flow: Shi-Tomasi corners in each box and on its outline
// (Shi & Tomasi 1994), pyramidal Lucas-Kanade forward and back (Bouguet
// 2000; points whose forward-backward error exceeds max_fb_error_px are
// dropped, Kalal et al. 2010), and each box moved by the median motion of
// its points. The carried boxes are the tracker's measurements on those
// frames, so its Kalman prediction is corrected with them (track_stage.h).
// A box with too few points is not carried (the tracker predicts it alone).
#pragma once

#include <opencv2/core.hpp>
#include <vector>

#include "touchline/math/state_io.h"
#include "touchline/pipeline/stage.h"

namespace touchline {

struct CarryStageOptions {
  // Corners per box, their quality level and spacing (px).
  int points_per_box = 24;
  double feature_quality = 0.01;
  double feature_spacing_px = 2.0;
  // Fewest points that survived the forward-backward check to move a box.
  int min_points = 3;
  double max_fb_error_px = 1.0;
  // Lucas-Kanade window (px) and pyramid levels.
  int window_px = 15;
  int pyramid_levels = 2;
  // A carried box keeps its detection's score times this per carried frame
  // (carried boxes never outrank fresh detections).
  double score_decay = 0.98;
  // Boxes smaller than this (px, height) are not carried: too few pixels
  // to follow.
  double min_box_height_px = 8.0;
  // Frames wider than this are worked shrunk to it (0: full resolution);
  // the boxes' motion is scaled back. A 1080p frame at 960 px: its
  // pyramid (with derivatives) costs a quarter, and a player 40 px tall
  // keeps 20 px of texture to follow. window_px, feature_spacing_px and
  // max_fb_error_px are px of the worked image; min_box_height_px is of the
  // frame.
  int max_width_px = 960;

  Status Validate() const;
};

class CarryStage : public Stage {
 public:
  explicit CarryStage(const CarryStageOptions& options) : options_(options) {}
  std::string_view Name() const override { return "carry"; }
  // Detected frames: remembers their people. Other frames: fills
  // work.people with the carried boxes.
  Status Process(FrameWork& work) override;
  // Forgets the previous frame: nothing is carried across a cut.
  void OnCut() override;
  // Carries a box between two frames of this size (WarmUpFrame) without
  // touching the stage's state.
  void WarmUp(cv::Size frame_size) const;
  long long carried_boxes() const { return carried_; }
  long long lost_boxes() const { return lost_; }
  // The stage's state for a checkpoint (math/state_io.h; analyze --resume).
  void SaveState(StateWriter& out) const;
  Status LoadState(StateReader& in);

 private:
  CarryStageOptions options_;
  cv::Mat previous_gray_;  // At the working scale (CarryScale).
  // Its LK pyramid (with derivatives), kept from the frame that carried so
  // that each frame's pyramid is built once; empty after a detected frame.
  std::vector<cv::Mat> previous_pyramid_;
  std::vector<Detection> previous_people_;
  long long carried_ = 0, lost_ = 0;
};

// The boxes of `people` moved from `previous_gray` to `gray` (see above).
// Boxes that could not be followed are left out.
std::vector<Detection> CarryBoxes(const cv::Mat& previous_gray, const cv::Mat& gray,
                                  const std::vector<Detection>& people,
                                  const CarryStageOptions& options);
// The same with the two frames' LK pyramids given (CarryPyramid), so that a
// video's frames each build theirs once; `previous_gray` is where the
// corners are found. Empty or mismatched inputs carry nothing. When
// `carried_from` is given it receives, for each box returned, the index in
// `people` of the box it was carried from.
std::vector<Detection> CarryBoxes(const cv::Mat& previous_gray,
                                  const std::vector<cv::Mat>& previous_pyramid,
                                  const std::vector<cv::Mat>& pyramid,
                                  const std::vector<Detection>& people,
                                  const CarryStageOptions& options,
                                  std::vector<size_t>* carried_from = nullptr);

// The factor CarryStage shrinks a frame `width` px wide by (<= 1; 1 when
// max_width_px is 0 or the frame is no wider).
double CarryScale(const CarryStageOptions& options, int width);
// The Lucas-Kanade pyramid of a grey frame, with derivatives, for the
// window and levels of `options`.
std::vector<cv::Mat> CarryPyramid(const cv::Mat& gray, const CarryStageOptions& options);

}  // namespace touchline
