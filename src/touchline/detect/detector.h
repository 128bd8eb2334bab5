// Object detectors: players, goalkeepers, referees and the ball from YOLO-
// family models run by OpenCV DNN. Detector::Create picks the back end from
// the model file (.onnx: YOLOX / YOLOv5 / YOLOv8 / YOLO11 exports; .weights +
// .cfg: Darknet), reads or builds the model card, detects the output layout
// and returns a detector that maps each frame to Detections in frame pixels:
// letterbox -> forward -> decode -> per-class thresholds -> class-aware NMS,
// optionally with full-resolution tiles for the ball and a pitch mask.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "touchline/detect/detection.h"
#include "touchline/detect/model_card.h"
#include "touchline/detect/nms.h"
#include "touchline/detect/pitch_mask.h"
#include "touchline/detect/tiling.h"
#include "touchline/util/status.h"

namespace touchline {

struct DetectorOptions {
  // .onnx file, or Darknet .weights (its .cfg beside it or in config_path).
  std::string model_path;
  // Darknet .cfg; empty = model_path with the extension replaced by .cfg.
  std::string config_path;
  // Model card JSON (doc/formats.md); empty = the card beside the model
  // (<model without extension>.card.json) if there is one, else built in:
  // COCO-80 or one-class person, chosen from the number of classes.
  std::string card_path;
  // Network input size; 0 = the card's, else the Darknet cfg's, else 640x640
  // (Ultralytics' default). Multiples of 32.
  int input_width_px = 0;
  int input_height_px = 0;
  // Default minimum score of a detection (objectness x class probability).
  // 0.25 is the Ultralytics/YOLOX demo default; evaluation uses ~0.01.
  float confidence_threshold = 0.25f;
  // Per-role minimum scores overriding the card and the default (e.g. a
  // lower one for the ball, whose scores run low).
  std::map<Role, float> role_min_score;
  NmsOptions nms;
  // OpenCV worker threads (cv::setNumThreads, process-wide); 0 = OpenCV's default.
  int threads = 0;
  TilingOptions tiling;
  PitchMaskOptions pitch_mask;

  Status Validate() const;
};

// Where the time of the last Detect call went (milliseconds of wall time).
struct DetectorTiming {
  double pre_ms = 0;      // Letterbox and blob conversion.
  double forward_ms = 0;  // Network forward passes.
  double post_ms = 0;     // Decoding, NMS, tiling merge and pitch mask.
  int passes = 0;         // Forward passes (1 + number of tiles).
};

class Detector {
 public:
  virtual ~Detector() = default;

  // Loads the model. Errors: missing or unreadable model/cfg/card (kNotFound,
  // kParse), an output that matches no known layout or class count
  // (kUnsupported), bad options (kInvalidArgument).
  static Result<std::unique_ptr<Detector>> Create(const DetectorOptions& options);

  // Detections of one BGR 8-bit frame in frame pixels, best first. An empty
  // image is an error; a frame without objects gives an empty list.
  virtual Result<std::vector<Detection>> Detect(const cv::Mat& frame_bgr) = 0;

  virtual const ModelCard& Card() const = 0;
  virtual ModelLayout Layout() const = 0;
  virtual cv::Size InputSize() const = 0;
  virtual const DetectorTiming& LastTiming() const = 0;
};

// The default detector of detect, analyze and eval detection: YOLOX-nano
// fine-tuned on football-players-detection (ball, goalkeeper, player,
// referee; models/yolox-nano-soccer/MODEL_CARD.md), with its card beside it.
std::string DefaultDetectorModel();

// The model card beside a model: <model without extension>.card.json, or
// empty when there is none.
std::string CardBesideModel(const std::string& model_path);

// Parses "960x544" into a size; both sides positive multiples of 32.
Result<cv::Size> ParseInputSize(std::string_view text);

}  // namespace touchline
