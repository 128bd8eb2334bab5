// Pitch landmarks from one frame by a learned heatmap model: the 32 pitch
// keypoints of the pitch-keypoints scheme (geometry/pitch_model.h,
// FindDataset32Keypoint) as sub-pixel image points with confidences.
//
// The model (train/pitch_landmarks/, card in models/pitch-landmarks/) is a
// small encoder-decoder trained from scratch with PyTorch and run here with
// OpenCV DNN. It was trained on 384x224 inputs with zoom augmentation
// (0.7-2.2x) and is fully convolutional; Touchline runs it on the whole
// frame resized to 512x288 (a 1.33x zoom: keypoints are found more
// precisely, chosen on the train split, bench/RESULTS.md). Input RGB, scaled
// to [0, 1], then (x - 0.5) / 0.25; output one sigmoid heatmap per
// keypoint at output stride 4 (128x72), trained on Gaussian targets
// (sigma 1.5 cells) with the CenterNet focal loss, so a cell's value is the
// confidence that the keypoint is there. Decoding takes each heatmap's
// maximum and refines it to sub-cell precision with a parabola through the
// log values of its neighbours on each axis (exact for a Gaussian peak).
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/dnn.hpp>
#include <string>
#include <vector>

#include "touchline/util/status.h"

namespace touchline {

struct PitchLandmarkOptions {
  // ONNX model; empty = the shipped one (DefaultPitchLandmarkModelPath()).
  std::string model_path;
  // Landmarks below this heatmap peak are not reported. Chosen on the
  // train split (doc/calibration in models/pitch-landmarks/README.md).
  double min_confidence = 0.25;

  Status Validate() const;
};

struct PitchLandmark {
  int index = -1;         // 0..31, the pitch-keypoints scheme.
  cv::Point2d image_px;   // Full-frame pixels (continuous: pixel centres at +0.5).
  double confidence = 0;  // Heatmap peak, 0..1.
};

// The heatmaps' geometry: the input size Touchline runs the shipped model
// at (it was trained at 384x224; see the top of this file) and its stride.
inline constexpr int kPitchLandmarkCount = 32;
inline constexpr int kPitchLandmarkInputWidth = 512;
inline constexpr int kPitchLandmarkInputHeight = 288;
inline constexpr int kPitchLandmarkStride = 4;

// models/pitch-landmarks/pitch_landmarks.onnx in the source tree, or
// $TOUCHLINE_PITCH_LANDMARK_MODEL when set.
std::string DefaultPitchLandmarkModelPath();

class PitchLandmarkModel {
 public:
  // Errors: NotFound for a missing file, Unsupported when OpenCV DNN cannot
  // read it or its output is not 32 heatmaps of the expected size.
  static Result<std::unique_ptr<PitchLandmarkModel>> Load(const PitchLandmarkOptions& options = {});

  // Every keypoint whose peak reaches min_confidence, in index order.
  // Errors: InvalidArgument for an empty or non-BGR image.
  Result<std::vector<PitchLandmark>> Detect(const cv::Mat& bgr);
  // The raw output for `bgr`: 32 x 56 x 96 CV_32F (for tests and overlays).
  Result<cv::Mat> Heatmaps(const cv::Mat& bgr);

  const PitchLandmarkOptions& options() const { return options_; }

 private:
  PitchLandmarkModel(PitchLandmarkOptions options, cv::dnn::Net net);
  PitchLandmarkOptions options_;
  cv::dnn::Net net_;
};

// Decodes heatmaps (N x H x W CV_32F, output stride `stride` of an input of
// W*stride x H*stride that was the whole frame resized) into landmarks in
// pixels of a frame of `image_size`. Exposed for tests.
std::vector<PitchLandmark> DecodeLandmarkHeatmaps(const cv::Mat& heatmaps, cv::Size image_size,
                                                  int stride, double min_confidence);

}  // namespace touchline
