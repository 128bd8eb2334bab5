#include "touchline/detect/detector.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include <fmt/format.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include "touchline/detect/letterbox.h"
#include "touchline/detect/yolo_decode.h"
#include "touchline/util/file.h"
#include "touchline/util/log.h"
#include "touchline/util/paths.h"
#include "touchline/util/strings.h"

namespace touchline {
namespace {

namespace fs = std::filesystem;

double NowMs() { return MonotonicSeconds() * 1000.0; }

Status CheckReadable(const fs::path& path, std::string_view what) {
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    return NotFound(fmt::format("{} {}: no such file", what, path.string()));
  }
  if (!fs::is_regular_file(path, ec)) {
    return InvalidArgument(fmt::format("{} {}: not a regular file", what, path.string()));
  }
  return OkStatus();
}

// The base of both OpenCV DNN back ends: everything after loading (layout
// detection, preprocessing, decoding, NMS, tiling, pitch mask) is shared.
class DnnDetector : public Detector {
 public:
  Result<std::vector<Detection>> Detect(const cv::Mat& frame_bgr) override;
  const ModelCard& Card() const override { return card_; }
  ModelLayout Layout() const override { return layout_; }
  cv::Size InputSize() const override { return input_size_; }
  const DetectorTiming& LastTiming() const override { return timing_; }

 protected:
  explicit DnnDetector(const DetectorOptions& options) : options_(options) {}

  // Called by the back ends once net_ is loaded. `card` is the card read from
  // options.card_path (nullopt = build one), `default_size` the back end's
  // preferred input size (0x0 = none).
  Status Initialize(std::optional<ModelCard> card, cv::Size default_size, bool darknet);

  cv::dnn::Net net_;
  DetectorOptions options_;

 private:
  // Runs the network on one region of the frame; boxes in frame pixels.
  Result<std::vector<Detection>> RunPass(const cv::Mat& frame, const cv::Rect& region);

  ModelCard card_;
  ModelLayout layout_ = ModelLayout::kAuto;
  cv::Size input_size_;
  std::vector<std::string> output_names_;
  DecodeParams decode_;
  // The ball head's output among the network's (ModelCard::ball_head_stride);
  // -1: none.
  int ball_output_ = -1;
  int ball_class_ = -1;
  DetectorTiming timing_;
  cv::Mat scratch_;
  cv::Mat blob_;
};

Status DnnDetector::Initialize(std::optional<ModelCard> card, cv::Size default_size,
                               bool darknet) {
  if (options_.threads > 0) cv::setNumThreads(options_.threads);
  net_.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net_.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  output_names_ = net_.getUnconnectedOutLayersNames();

  if (options_.input_width_px > 0) {
    input_size_ = cv::Size(options_.input_width_px, options_.input_height_px);
  } else if (card && card->input_width_px > 0) {
    input_size_ = cv::Size(card->input_width_px, card->input_height_px);
  } else if (default_size.width > 0) {
    input_size_ = default_size;
  } else {
    input_size_ = cv::Size(640, 640);
  }
  if (input_size_.width % 32 != 0 || input_size_.height % 32 != 0) {
    return InvalidArgument(fmt::format("{}: input size {}x{} is not a multiple of 32",
                                       options_.model_path, input_size_.width, input_size_.height));
  }

  // One pass on a grey frame tells the output shapes, hence the layout, and
  // proves the model runs at this input size.
  std::vector<cv::Mat> outputs;
  try {
    const int dims[] = {1, 3, input_size_.height, input_size_.width};
    cv::Mat probe(4, dims, CV_32F, cv::Scalar(0.5));
    net_.setInput(probe);
    net_.forward(outputs, output_names_);
  } catch (const cv::Exception& e) {
    return Unsupported(fmt::format("{}: the model does not run at input {}x{}: {}",
                                   options_.model_path, input_size_.width, input_size_.height,
                                   e.what()));
  }
  const std::vector<int> strides = card ? card->strides : std::vector<int>{8, 16, 32};
  ball_output_ = -1;
  if (card && card->ball_head_stride > 0) {
    for (size_t i = 0; i < outputs.size(); ++i) {
      if (IsBallHeadOutput(outputs[i], card->ball_head_stride, input_size_)) {
        ball_output_ = static_cast<int>(i);
      }
    }
    if (ball_output_ < 0) {
      return Unsupported(fmt::format(
          "{}: the model card gives a ball head at stride {} but no output is [1,5,{},{}]",
          options_.model_path, card->ball_head_stride, input_size_.height / card->ball_head_stride,
          input_size_.width / card->ball_head_stride));
    }
    outputs.erase(outputs.begin() + ball_output_);
  }
  auto guess = DetectLayout(outputs, input_size_, strides,
                            card ? card->layout : ModelLayout::kAuto, darknet);
  if (!guess) return std::unexpected(guess.error().WithContext(options_.model_path));
  layout_ = guess->layout;

  if (!card) {
    if (guess->num_classes == 80) {
      card = CocoCard();
    } else if (guess->num_classes == 1) {
      card = PersonCard();
    } else {
      return Unsupported(fmt::format(
          "{}: the model has {} classes; give a model card (--card) naming them and their roles",
          options_.model_path, guess->num_classes));
    }
    // Built-in preprocessing follows the layout's reference implementation.
    if (layout_ == ModelLayout::kYolox) {
      card->resize = ResizeMode::kLetterbox;
      card->scale = 1.0;
      card->swap_rb = false;
    } else if (layout_ == ModelLayout::kDarknet) {
      card->resize = ResizeMode::kStretch;
    }
    card->name = fs::path(options_.model_path).filename().string();
  }
  if (card->NumClasses() != guess->num_classes) {
    return Unsupported(fmt::format("{}: the output has {} classes but the model card lists {}",
                                   options_.model_path, guess->num_classes, card->NumClasses()));
  }
  card->layout = layout_;
  card_ = std::move(*card);
  ball_class_ = -1;
  for (size_t k = 0; k < card_.class_roles.size() && ball_output_ >= 0; ++k) {
    if (card_.class_roles[k] == Role::kBall) {
      ball_class_ = static_cast<int>(k);
      break;
    }
  }

  decode_.layout = layout_;
  decode_.input_size_px = input_size_;
  decode_.strides = card_.strides;
  decode_.class_roles = card_.class_roles;
  decode_.class_min_score.assign(card_.class_names.size(), options_.confidence_threshold);
  for (size_t k = 0; k < card_.class_names.size(); ++k) {
    if (!card_.class_min_score.empty() && !std::isnan(card_.class_min_score[k])) {
      decode_.class_min_score[k] = card_.class_min_score[k];
    }
    auto it = options_.role_min_score.find(card_.class_roles[k]);
    if (it != options_.role_min_score.end()) decode_.class_min_score[k] = it->second;
  }
  LogDebug("{}: layout {}, input {}x{}, {} classes", options_.model_path, ToString(layout_),
           input_size_.width, input_size_.height, card_.NumClasses());
  return OkStatus();
}

Result<std::vector<Detection>> DnnDetector::RunPass(const cv::Mat& frame, const cv::Rect& region) {
  const cv::Mat view = frame(region);
  const double t0 = NowMs();
  const LetterboxTransform transform = ComputeLetterbox(view.size(), input_size_, card_.resize);
  MakeInputBlob(view, transform, card_, scratch_, blob_);
  const double t1 = NowMs();
  std::vector<cv::Mat> outputs;
  try {
    net_.setInput(blob_);
    net_.forward(outputs, output_names_);
  } catch (const cv::Exception& e) {
    return InternalError(fmt::format("{}: forward pass failed: {}", options_.model_path, e.what()));
  }
  const double t2 = NowMs();
  std::vector<Detection> balls;
  if (ball_output_ >= 0) {
    // The ball head's balls replace the main output's (model_card.h).
    TL_ASSIGN_OR_RETURN(balls, DecodeBallHead(outputs[static_cast<size_t>(ball_output_)],
                                              card_.ball_head_stride, input_size_, ball_class_,
                                              decode_.class_min_score[static_cast<size_t>(ball_class_)]));
    outputs.erase(outputs.begin() + ball_output_);
  }
  TL_ASSIGN_OR_RETURN(std::vector<Detection> detections, DecodeYoloOutputs(outputs, decode_));
  if (ball_output_ >= 0) {
    std::erase_if(detections, [](const Detection& d) { return d.role == Role::kBall; });
    detections.insert(detections.end(), balls.begin(), balls.end());
  }
  for (Detection& d : detections) {
    d.box = transform.FrameFromInput(d.box);
    d.box.x_px += region.x;
    d.box.y_px += region.y;
  }
  const double t3 = NowMs();
  timing_.pre_ms += t1 - t0;
  timing_.forward_ms += t2 - t1;
  timing_.post_ms += t3 - t2;
  ++timing_.passes;
  return detections;
}

Result<std::vector<Detection>> DnnDetector::Detect(const cv::Mat& frame_in) {
  timing_ = {};
  if (frame_in.empty()) return InvalidArgument("detector: empty image");
  cv::Mat frame = frame_in;
  if (frame.depth() != CV_8U) {
    return InvalidArgument(fmt::format("detector: image depth {} (expected 8-bit)", frame.depth()));
  }
  if (frame.channels() == 1) {
    cv::cvtColor(frame_in, frame, cv::COLOR_GRAY2BGR);
  } else if (frame.channels() == 4) {
    cv::cvtColor(frame_in, frame, cv::COLOR_BGRA2BGR);
  } else if (frame.channels() != 3) {
    return InvalidArgument(fmt::format("detector: {} channels (expected 3)", frame.channels()));
  }
  const cv::Rect whole(0, 0, frame.cols, frame.rows);
  TL_ASSIGN_OR_RETURN(std::vector<Detection> candidates, RunPass(frame, whole));

  const TilingOptions& tiling = options_.tiling;
  if (tiling.enabled) {
    const cv::Size tile(tiling.tile_width_px > 0 ? tiling.tile_width_px : input_size_.width,
                        tiling.tile_height_px > 0 ? tiling.tile_height_px : input_size_.height);
    if (frame.cols > tile.width || frame.rows > tile.height) {
      const int overlap = std::min({tiling.overlap_px, tile.width - 1, tile.height - 1});
      for (const cv::Rect& r : TileGrid(frame.size(), tile, overlap)) {
        TL_ASSIGN_OR_RETURN(std::vector<Detection> part, RunPass(frame, r));
        for (const Detection& d : part) {
          if (!tiling.ball_only || d.role == Role::kBall) candidates.push_back(d);
        }
      }
    }
  }

  const double t0 = NowMs();
  std::vector<Detection> kept;
  for (Detection& d : candidates) {
    const double x1 = std::clamp(d.box.x_px, 0.0, static_cast<double>(frame.cols));
    const double y1 = std::clamp(d.box.y_px, 0.0, static_cast<double>(frame.rows));
    const double x2 = std::clamp(d.box.Right(), 0.0, static_cast<double>(frame.cols));
    const double y2 = std::clamp(d.box.Bottom(), 0.0, static_cast<double>(frame.rows));
    if (x2 - x1 < 1.0 || y2 - y1 < 1.0) continue;
    d.box = Box::FromCorners(x1, y1, x2, y2);
    kept.push_back(d);
  }
  kept = ApplyNms(kept, options_.nms);
  if (options_.pitch_mask.enabled) {
    kept = FilterByPitchMask(kept, ComputePitchMask(frame, options_.pitch_mask),
                             options_.pitch_mask);
  }
  timing_.post_ms += NowMs() - t0;
  return kept;
}

class OnnxDetector final : public DnnDetector {
 public:
  static Result<std::unique_ptr<Detector>> Load(const DetectorOptions& options,
                                                std::optional<ModelCard> card) {
    TL_RETURN_IF_ERROR(CheckReadable(options.model_path, "ONNX model"));
    auto detector = std::unique_ptr<OnnxDetector>(new OnnxDetector(options));
    try {
      detector->net_ = cv::dnn::readNetFromONNX(options.model_path);
    } catch (const cv::Exception& e) {
      return ParseError(fmt::format("ONNX model {}: cannot load (corrupt or unsupported): {}",
                                    options.model_path, e.what()));
    }
    if (detector->net_.empty()) {
      return ParseError(fmt::format("ONNX model {}: cannot load", options.model_path));
    }
    TL_RETURN_IF_ERROR(detector->Initialize(std::move(card), cv::Size(), false));
    return std::unique_ptr<Detector>(std::move(detector));
  }

 private:
  explicit OnnxDetector(const DetectorOptions& options) : DnnDetector(options) {}
};

// Darknet cfg: [net] width/height; the [yolo] layers' `thresh` is where
// OpenCV's region layer zeroes class scores, so it is lowered to our own
// minimum score (a duplicate key later in the section would be ignored,
// OpenCV keeps the first).
struct DarknetConfig {
  std::string text;
  cv::Size input_size;
};

DarknetConfig PrepareDarknetConfig(const std::string& cfg, float min_score) {
  DarknetConfig out;
  std::istringstream in(cfg);
  std::string line;
  std::string section;
  while (std::getline(in, line)) {
    const std::string trimmed(Trim(line));
    out.text += line + "\n";
    if (StartsWith(trimmed, "[")) {
      section = ToLower(trimmed);
      if (section == "[yolo]" || section == "[region]") {
        out.text += fmt::format("thresh={}\n", min_score);
      }
      continue;
    }
    if (section == "[net]" || section == "[network]") {
      const auto eq = trimmed.find('=');
      if (eq == std::string::npos) continue;
      const std::string key(Trim(std::string_view(trimmed).substr(0, eq)));
      const auto value = ParseInt(std::string_view(trimmed).substr(eq + 1));
      if (key == "width" && value) out.input_size.width = static_cast<int>(*value);
      if (key == "height" && value) out.input_size.height = static_cast<int>(*value);
    }
  }
  return out;
}

class DarknetDetector final : public DnnDetector {
 public:
  static Result<std::unique_ptr<Detector>> Load(const DetectorOptions& options,
                                                std::optional<ModelCard> card) {
    fs::path cfg_path = options.config_path;
    if (cfg_path.empty()) cfg_path = fs::path(options.model_path).replace_extension(".cfg");
    TL_RETURN_IF_ERROR(CheckReadable(options.model_path, "Darknet weights"));
    TL_RETURN_IF_ERROR(CheckReadable(cfg_path, "Darknet cfg"));
    TL_ASSIGN_OR_RETURN(std::string cfg, ReadFileToString(cfg_path));
    TL_ASSIGN_OR_RETURN(std::string weights, ReadFileToString(options.model_path));
    float min_score = options.confidence_threshold;
    for (const auto& [role, score] : options.role_min_score) min_score = std::min(min_score, score);
    if (card) {
      for (float s : card->class_min_score) {
        if (!std::isnan(s)) min_score = std::min(min_score, s);
      }
    }
    const DarknetConfig config = PrepareDarknetConfig(cfg, min_score);
    auto detector = std::unique_ptr<DarknetDetector>(new DarknetDetector(options));
    try {
      detector->net_ = cv::dnn::readNetFromDarknet(config.text.data(), config.text.size(),
                                                   weights.data(), weights.size());
    } catch (const cv::Exception& e) {
      return ParseError(fmt::format("Darknet model {} + {}: cannot load (corrupt or mismatched): {}",
                                    cfg_path.string(), options.model_path, e.what()));
    }
    if (detector->net_.empty()) {
      return ParseError(fmt::format("Darknet model {}: cannot load", options.model_path));
    }
    TL_RETURN_IF_ERROR(detector->Initialize(std::move(card), config.input_size, true));
    return std::unique_ptr<Detector>(std::move(detector));
  }

 private:
  explicit DarknetDetector(const DetectorOptions& options) : DnnDetector(options) {}
};

}  // namespace

Status DetectorOptions::Validate() const {
  if (model_path.empty()) return InvalidArgument("DetectorOptions.model_path: empty");
  if ((input_width_px == 0) != (input_height_px == 0) || input_width_px < 0 ||
      input_height_px < 0 || input_width_px % 32 != 0 || input_height_px % 32 != 0) {
    return InvalidArgument(fmt::format(
        "DetectorOptions.input_width_px/input_height_px: {}x{} (both 0, or positive multiples of "
        "32)",
        input_width_px, input_height_px));
  }
  if (!(confidence_threshold >= 0 && confidence_threshold <= 1)) {
    return InvalidArgument(fmt::format(
        "DetectorOptions.confidence_threshold: {} (must be in 0..1)", confidence_threshold));
  }
  for (const auto& [role, score] : role_min_score) {
    if (!(score >= 0 && score <= 1)) {
      return InvalidArgument(fmt::format("DetectorOptions.role_min_score[{}]: {} (must be in 0..1)",
                                         ToString(role), score));
    }
  }
  if (threads < 0) {
    return InvalidArgument(fmt::format("DetectorOptions.threads: {} (must be >= 0)", threads));
  }
  TL_RETURN_IF_ERROR(nms.Validate());
  TL_RETURN_IF_ERROR(tiling.Validate());
  TL_RETURN_IF_ERROR(pitch_mask.Validate());
  return OkStatus();
}

std::string DefaultDetectorModel() {
  return ProjectModelPath("yolox-nano-soccer/yolox_nano_soccer.onnx").string();
}

std::string CardBesideModel(const std::string& model_path) {
  if (model_path.empty()) return {};
  fs::path p(model_path);
  p.replace_extension(".card.json");
  std::error_code ec;
  return fs::is_regular_file(p, ec) ? p.string() : std::string();
}

Result<std::unique_ptr<Detector>> Detector::Create(const DetectorOptions& options) {
  TL_RETURN_IF_ERROR(options.Validate());
  std::optional<ModelCard> card;
  const std::string card_path =
      options.card_path.empty() ? CardBesideModel(options.model_path) : options.card_path;
  if (!card_path.empty()) {
    TL_ASSIGN_OR_RETURN(card, ReadModelCard(card_path));
  }
  const std::string ext = ToLower(fs::path(options.model_path).extension().string());
  if (ext == ".onnx") return OnnxDetector::Load(options, std::move(card));
  if (ext == ".weights") return DarknetDetector::Load(options, std::move(card));
  return Unsupported(fmt::format(
      "model {}: unknown format '{}' (expected .onnx, or Darknet .weights with a .cfg)",
      options.model_path, ext));
}

Result<cv::Size> ParseInputSize(std::string_view text) {
  const auto x = text.find('x');
  if (x == std::string_view::npos) {
    return InvalidArgument(fmt::format("size '{}': expected WIDTHxHEIGHT, e.g. 960x544", text));
  }
  const auto w = ParseInt(text.substr(0, x));
  const auto h = ParseInt(text.substr(x + 1));
  if (!w || !h || *w <= 0 || *h <= 0 || *w % 32 != 0 || *h % 32 != 0) {
    return InvalidArgument(fmt::format(
        "size '{}': width and height must be positive multiples of 32 (e.g. 960x544)", text));
  }
  return cv::Size(static_cast<int>(*w), static_cast<int>(*h));
}

}  // namespace touchline
