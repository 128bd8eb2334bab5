// Model cards: what a detector model expects and what its classes mean. A
// card names the output layout, the input size and normalisation, and maps
// the model's classes onto Touchline roles (player, goalkeeper, referee,
// ball, person). It is read from a small JSON file (doc/formats.md, "Model
// card"), or built in for COCO-80 and one-class person models.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "touchline/detect/detection.h"
#include "touchline/util/json.h"
#include "touchline/util/status.h"

namespace touchline {

// How the network's output tensor is laid out.
enum class ModelLayout {
  kAuto,     // Decided from the output shape (detect/yolo_decode.h, DetectLayout).
  kYolox,    // [1, N, 5+C], N = one row per grid cell over strides 8/16/32; raw
             // grid offsets and log sizes (Ge et al. 2021, YOLOX), scores sigmoided.
  kYoloV5,   // [1, N, 5+C]: cx, cy, w, h in input pixels, objectness, class scores
             // (Ultralytics YOLOv5 export; also decoded YOLOX exports).
  kYoloV8,   // [1, 4+C, N]: cx, cy, w, h in input pixels, class scores, no objectness
             // (Ultralytics YOLOv8/YOLO11 export).
  kDarknet,  // One [N, 5+C] matrix per YOLO layer: cx, cy, w, h in 0..1 of the input,
             // objectness, class scores already multiplied by objectness (OpenCV's
             // region layer; Redmon & Farhadi 2018, YOLOv3).
};
std::string_view ToString(ModelLayout layout);
Result<ModelLayout> ModelLayoutFromString(std::string_view name);

// How a frame is brought to the network's input size.
enum class ResizeMode {
  kLetterbox,          // Keep aspect, scale to fit, pad right and bottom (YOLOX).
  kLetterboxCentered,  // Keep aspect, pad equally on both sides (Ultralytics).
  kStretch,            // Resize each axis independently (Darknet).
};
std::string_view ToString(ResizeMode mode);
Result<ResizeMode> ResizeModeFromString(std::string_view name);

struct ModelCard {
  std::string name;                       // For messages and logs.
  ModelLayout layout = ModelLayout::kAuto;
  int input_width_px = 0;                 // Default network input; 0 = take from the model or options.
  int input_height_px = 0;
  ResizeMode resize = ResizeMode::kLetterboxCentered;
  double pad_value = 114;                 // Letterbox border grey level (0..255), Ultralytics/YOLOX use 114.
  // Network input = (pixel * scale - mean[c]) / std[c], channels in the
  // order after swap_rb (RGB when swap_rb is true).
  double scale = 1.0 / 255.0;
  std::array<double, 3> mean = {0, 0, 0};
  std::array<double, 3> std = {1, 1, 1};
  bool swap_rb = true;                    // Feed RGB (frames are BGR).
  std::vector<int> strides = {8, 16, 32};  // Grid strides of YOLOX/YOLOv8 heads.
  std::vector<std::string> class_names;   // Index = the model's class id.
  // Role of each class (same length as class_names); kUnknown classes are
  // dropped (e.g. COCO "car").
  std::vector<Role> class_roles;
  // Minimum score per class (same length, or empty); NaN = no class-specific value.
  std::vector<float> class_min_score;
  // A centre-heatmap ball head beside the YOLOX output (train/detector/
  // ball_head.py): a second output 1 x 5 x H/s x W/s at this stride s (the
  // sigmoid centre score, the sigmoid sub-cell offsets x and y, the log box
  // width and height in cells). Its balls replace the main output's; 0 = no
  // ball head.
  int ball_head_stride = 0;

  int NumClasses() const { return static_cast<int>(class_names.size()); }
  // Field names in errors: "model card x.json: field 'classes'".
  Status Validate() const;
};

// Built-in cards for models that come without one.
// COCO 80 classes (Darknet coco.names order: 0 person, 32 sports ball):
// person -> person, sports ball -> ball, everything else dropped.
ModelCard CocoCard();
// One class, "person".
ModelCard PersonCard();
// The 80 COCO class names in Darknet order.
const std::vector<std::string>& CocoClassNames();

// Role for a class name used by soccer datasets and models: "ball",
// "football", "sports ball" -> ball; "player"; "goalkeeper"/"goalie";
// "referee"; "person"/"body"/"pedestrian" -> person; others nullopt.
std::optional<Role> RoleFromClassName(std::string_view name);

// Parses a card (doc/formats.md). Errors name the source and the field.
Result<ModelCard> ParseModelCard(const Json& json, std::string_view source);
Result<ModelCard> ReadModelCard(const std::filesystem::path& path);

}  // namespace touchline
