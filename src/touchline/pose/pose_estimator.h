// Top-down pose estimation: for each person box, a crop around it is warped
// to the model's input, the model predicts one heatmap per COCO keypoint, and
// the refined heatmap peaks are mapped back to frame pixels (the top-down
// paradigm of the chapter's section 23.5; SimpleBaseline, Xiao et al. 2018).
//
// PoseEstimator is an interface so that another model family can be dropped
// in (an RTMPose SimCC export decodes two 1-D distributions instead of
// heatmaps); HeatmapPoseEstimator runs any heatmap model that OpenCV DNN
// reads: the shared Ultralight-Nano-SimplePose by default, or an HRNet /
// SimpleBaseline ONNX export with its input size and normalisation given in
// the options.
#pragma once

#include <array>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "touchline/math/box.h"
#include "touchline/pose/heatmap.h"
#include "touchline/pose/keypoints.h"
#include "touchline/util/status.h"

namespace touchline {

struct PoseOptions {
  // ONNX heatmap model; empty = the shared Ultralight-Nano-SimplePose
  // (ModelDir()/ultralight-simplepose/ultralight-nano-simplepose.onnx). Its
  // licence is unstated: fine for evaluation and research use, not for
  // redistribution with the product (doc/dependencies.md).
  std::string model_path;
  // Network input (width x height); the shared model takes 192x256.
  int input_width_px = 192;
  int input_height_px = 256;
  // Input normalisation: RGB in [0, 1], minus mean, divided by std (the
  // ImageNet statistics the SimplePose family is trained with).
  std::array<double, 3> mean_rgb = {0.485, 0.456, 0.406};
  std::array<double, 3> std_rgb = {0.229, 0.224, 0.225};
  // The crop is the person box scaled by this factor about its centre, then
  // widened or heightened to the input's aspect ratio (1.25 is the
  // SimpleBaseline/HRNet test-time padding: limbs reach outside tight boxes).
  double box_padding = 1.25;
  // Boxes shorter than this are not estimated at all: the crop would be
  // upsampled from a handful of pixels and the heatmaps are noise.
  double min_box_height_px = 24;
  // Boxes at least this tall give reliable poses; shorter ones are estimated
  // but marked unreliable (the chapter: "a minimum of approximately 100
  // pixels is needed for reasonable pose estimation").
  double reliable_min_height_px = 100;
  // Keypoints scoring below this do not count towards the pose score and are
  // treated as not found by the biomechanics (0.2 is the usual COCO
  // top-down rescoring threshold).
  double keypoint_threshold = 0.2;
  HeatmapDecoding decoding = HeatmapDecoding::kDark;
  // Also run the mirrored crop and average the heatmaps (left and right
  // swapped back): ~+1-2 AP for twice the time.
  bool flip_test = false;
  // Crops per forward pass (OpenCV DNN takes a batch when the model's input
  // allows it; the estimator falls back to 1 otherwise).
  int batch_size = 8;
  // OpenCV 4.6 fuses BatchNorm into grouped ConvTranspose layers wrongly
  // (the shared model's heatmaps are garbage with fusion on; see its
  // SOURCES.md), so fusion is off by default.
  bool enable_fusion = false;

  Status Validate() const;
};

// Where the time of the last Estimate call went (wall milliseconds).
struct PoseTiming {
  double crop_ms = 0;
  double forward_ms = 0;
  double decode_ms = 0;
  int persons = 0;  // Boxes estimated (not counting those too small).
  int passes = 0;   // Forward passes.
};

class PoseEstimator {
 public:
  virtual ~PoseEstimator() = default;
  // Loads the model and checks its output (17 heatmaps). Errors: missing or
  // unreadable model (kNotFound), an output that is not 17 heatmaps
  // (kUnsupported), bad options (kInvalidArgument).
  static Result<std::unique_ptr<PoseEstimator>> Create(const PoseOptions& options);
  // One pose per box, in box order, for a BGR 8-bit frame; keypoints in frame
  // pixels. A box shorter than min_box_height_px, empty or outside the frame
  // gives nullopt in its slot. An empty frame is an error.
  virtual Result<std::vector<std::optional<PoseKeypoints>>> Estimate(
      const cv::Mat& frame_bgr, const std::vector<Box>& boxes) = 0;
  virtual const PoseOptions& Options() const = 0;
  virtual const PoseTiming& LastTiming() const = 0;
};

// The crop of a box: the affine map from frame pixels to network-input
// pixels (both in OpenCV's pixel-index coordinates) for the padded,
// aspect-corrected box. Exposed for tests and drawing.
cv::Matx23d CropFromImage(const Box& box, double padding, cv::Size input_size);

}  // namespace touchline
