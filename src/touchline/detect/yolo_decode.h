// Decoding raw YOLO-family output tensors into candidate boxes, and telling
// the layouts apart by their shape. Pure functions on cv::Mat so they can be
// tested on hand-built tensors without a network.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "touchline/detect/detection.h"
#include "touchline/detect/model_card.h"
#include "touchline/util/status.h"

namespace touchline {

// What the shape of a network's outputs says.
struct LayoutGuess {
  ModelLayout layout = ModelLayout::kAuto;
  int num_classes = 0;
};

// Decides the layout from output shapes for an input of `input_size_px`:
//  - one [1, N, 5+C] output with N = sum over strides s of (W/s)(H/s)  -> YOLOX
//  - one [1, N, 5+C] output with N = 3 x that sum (three anchors)      -> YOLOv5
//  - one [1, 4+C, N] output with N = the sum                          -> YOLOv8/11
// `darknet` (the model came as cfg+weights) gives kDarknet with C = cols - 5.
// A card's layout other than kAuto is checked against the shape instead.
// Errors say which shape matched nothing ("output matches no known layout").
Result<LayoutGuess> DetectLayout(const std::vector<cv::Mat>& outputs, cv::Size input_size_px,
                                 const std::vector<int>& strides, ModelLayout card_layout,
                                 bool darknet);

// Per-class decoding settings, resolved from the card and the detector options.
struct DecodeParams {
  ModelLayout layout = ModelLayout::kAuto;  // Must not be kAuto.
  cv::Size input_size_px;
  std::vector<int> strides = {8, 16, 32};   // YOLOX grid strides.
  std::vector<Role> class_roles;            // Role per model class; kUnknown = ignored.
  std::vector<float> class_min_score;       // Minimum score per model class.
};

// Decodes every output row into candidates in network-input pixels. A row
// yields at most one candidate: its best-scoring class among the classes with
// a role (so a COCO "car" score never hides a "person" score on the same
// box), kept when that score reaches the class's minimum. Score is
// objectness x class probability (YOLOX, YOLOv5, Darknet) or the class
// probability (YOLOv8, which has no objectness).
Result<std::vector<Detection>> DecodeYoloOutputs(const std::vector<cv::Mat>& outputs,
                                                 const DecodeParams& params);

// A ball head's output (ModelCard::ball_head_stride): `output` is
// 1 x 5 x H x W with H x W the input size over `stride`; channel 0 the
// sigmoid centre score, 1-2 the sigmoid sub-cell offsets (x, y), 3-4 the log
// box width and height in cells. One candidate per cell whose score reaches
// min_score and is the largest of its 3x3 neighbourhood (CenterNet's peak
// extraction: no NMS needed between neighbouring cells), box in
// network-input pixels, role ball, class `class_id`; at most the
// kMaxBallHeadCandidates best (a frame holds one ball and a few look-alikes).
// Errors name a shape that does not fit.
inline constexpr int kMaxBallHeadCandidates = 16;
Result<std::vector<Detection>> DecodeBallHead(const cv::Mat& output, int stride,
                                              cv::Size input_size_px, int class_id,
                                              float min_score);

// Whether `output` has the shape of a ball head's output for this input.
bool IsBallHeadOutput(const cv::Mat& output, int stride, cv::Size input_size_px);

}  // namespace touchline
