// Camera-motion compensation for tracking, as in BoT-SORT (Aharon, Orfaig,
// Bobrovsky 2022, "BoT-SORT: Robust Associations Multi-Pedestrian Tracking",
// its sparse optical flow "GMC"): Shi-Tomasi corners (Shi & Tomasi 1994) on the
// background of the previous frame (detection boxes masked out), tracked into
// the current frame with pyramidal Lucas-Kanade (Bouguet 2000), and a
// similarity transform (rotation, uniform scale, translation) fitted with
// RANSAC. The tracker moves its predictions by this transform before
// association (Tracker::Update).
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "touchline/math/box.h"
#include "touchline/math/state_io.h"
#include "touchline/util/status.h"

namespace touchline {

struct CameraMotionOptions {
  // Images are shrunk by this factor before feature tracking (BoT-SORT: 2),
  // which is faster and ignores pixel-level noise.
  double downscale = 2.0;
  // ... and further when the frame is wider than this after it (0: no cap):
  // the motion of the whole image needs no more pixels at 1080p than at
  // 720p, and corner finding and flow cost grow with the area.
  int max_width_px = 640;
  // Corners per frame (BoT-SORT: 1000).
  int max_corners = 1000;
  // Shi-Tomasi quality relative to the best corner (BoT-SORT: 0.01).
  double quality_level = 0.01;
  // Minimum distance between corners, pixels of the shrunk image (BoT-SORT: 1).
  double min_distance_px = 1.0;
  // Grow each detection box by this fraction of its size before masking, so
  // limbs just outside the box are not taken as background.
  double box_margin = 0.1;
  // Border fraction ignored on each side (BoT-SORT masks 2 %: overlays, edges).
  double border_fraction = 0.02;
  // RANSAC inlier threshold, pixels of the shrunk image (OpenCV default 3).
  double ransac_threshold_px = 3.0;
  // Fewer RANSAC inliers than this gives no estimate (identity is then used).
  int min_inliers = 12;
  // CameraMotionTracker only: the RANSAC inliers of one frame pair, where
  // they landed, are the next pair's corners (as a KLT tracker keeps its
  // features), and Shi-Tomasi corners are found afresh only when fewer than
  // this fraction of max_corners remain (1: every frame, as BoT-SORT).
  // Corner finding is about a third of the estimate's cost.
  double refill_fraction = 1.0;
  Status Validate() const;
};

// The factor a frame `width` px wide is shrunk by: downscale, or more to
// bring it to max_width_px.
double CameraMotionDownscale(const CameraMotionOptions& options, int width);

// Motion between two consecutive frames.
struct CameraMotionEstimate {
  // Maps previous-frame pixels to current-frame pixels: x' = A x + t.
  cv::Matx23d image_from_previous = cv::Matx23d(1, 0, 0, 0, 1, 0);
  bool valid = false;  // False when too few background points could be followed.
  int tracked_points = 0;
  int inliers = 0;
};

// Estimates the global motion from `previous` to `current` (same size, 8-bit
// gray or BGR), ignoring `previous_boxes` (the objects, which move on their
// own). An invalid estimate (textureless or fully masked frame) is data, not an
// error; mismatched or empty images are an error.
Result<CameraMotionEstimate> EstimateCameraMotion(const cv::Mat& previous, const cv::Mat& current,
                                                  const std::vector<Box>& previous_boxes,
                                                  const CameraMotionOptions& options);

// Keeps the previous frame (and, with refill_fraction < 1, the corners
// followed into it) between calls.
class CameraMotionTracker {
 public:
  explicit CameraMotionTracker(const CameraMotionOptions& options) : options_(options) {}
  // Motion from the previous frame to `frame`; the first frame (and the first
  // after Reset) gives the identity with valid = false. `boxes` are this
  // frame's detections, masked when this frame becomes the previous one.
  Result<CameraMotionEstimate> Process(const cv::Mat& frame, const std::vector<Box>& boxes);
  // Forget the previous frame (camera cut).
  void Reset() {
    previous_.release();
    corners_.clear();
  }
  // Corners carried into the previous frame (shrunk pixels); empty when the
  // next call finds them afresh.
  const std::vector<cv::Point2f>& carried_corners() const { return corners_; }
  // The previous frame, boxes and corners, for a checkpoint (math/state_io.h).
  void SaveState(StateWriter& out) const {
    out.Section("camera_motion");
    out.Mat(previous_);
    out.PodVector(previous_boxes_);
    out.PodVector(corners_);
  }
  Status LoadState(StateReader& in) {
    in.Section("camera_motion");
    in.Mat(&previous_);
    in.PodVector(&previous_boxes_);
    in.PodVector(&corners_);
    return in.status();
  }

 private:
  CameraMotionOptions options_;
  cv::Mat previous_;  // Downscaled gray.
  std::vector<Box> previous_boxes_;
  std::vector<cv::Point2f> corners_;  // In previous_, to follow next (refill_fraction < 1).
};

}  // namespace touchline
