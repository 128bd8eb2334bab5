#include "touchline/detect/model_card.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "touchline/util/strings.h"

namespace touchline {

std::string_view ToString(ModelLayout layout) {
  switch (layout) {
    case ModelLayout::kAuto: return "auto";
    case ModelLayout::kYolox: return "yolox";
    case ModelLayout::kYoloV5: return "yolov5";
    case ModelLayout::kYoloV8: return "yolov8";
    case ModelLayout::kDarknet: return "darknet";
  }
  return "auto";
}

Result<ModelLayout> ModelLayoutFromString(std::string_view name) {
  for (ModelLayout l : {ModelLayout::kAuto, ModelLayout::kYolox, ModelLayout::kYoloV5,
                        ModelLayout::kYoloV8, ModelLayout::kDarknet}) {
    if (ToString(l) == name) return l;
  }
  // YOLO11 exports share YOLOv8's head.
  if (name == "yolo11" || name == "yolov11") return ModelLayout::kYoloV8;
  return InvalidArgument(fmt::format(
      "unknown model layout '{}' (expected auto, yolox, yolov5, yolov8, yolo11 or darknet)", name));
}

std::string_view ToString(ResizeMode mode) {
  switch (mode) {
    case ResizeMode::kLetterbox: return "letterbox";
    case ResizeMode::kLetterboxCentered: return "letterbox_centered";
    case ResizeMode::kStretch: return "stretch";
  }
  return "letterbox";
}

Result<ResizeMode> ResizeModeFromString(std::string_view name) {
  for (ResizeMode m : {ResizeMode::kLetterbox, ResizeMode::kLetterboxCentered, ResizeMode::kStretch}) {
    if (ToString(m) == name) return m;
  }
  return InvalidArgument(fmt::format(
      "unknown resize mode '{}' (expected letterbox, letterbox_centered or stretch)", name));
}

const std::vector<std::string>& CocoClassNames() {
  static const std::vector<std::string> kNames = {
      "person",        "bicycle",      "car",          "motorbike",     "aeroplane",
      "bus",           "train",        "truck",        "boat",          "traffic light",
      "fire hydrant",  "stop sign",    "parking meter", "bench",        "bird",
      "cat",           "dog",          "horse",        "sheep",         "cow",
      "elephant",      "bear",         "zebra",        "giraffe",       "backpack",
      "umbrella",      "handbag",      "tie",          "suitcase",      "frisbee",
      "skis",          "snowboard",    "sports ball",  "kite",          "baseball bat",
      "baseball glove", "skateboard",  "surfboard",    "tennis racket", "bottle",
      "wine glass",    "cup",          "fork",         "knife",         "spoon",
      "bowl",          "banana",       "apple",        "sandwich",      "orange",
      "broccoli",      "carrot",       "hot dog",      "pizza",         "donut",
      "cake",          "chair",        "sofa",         "pottedplant",   "bed",
      "diningtable",   "toilet",       "tvmonitor",    "laptop",        "mouse",
      "remote",        "keyboard",     "cell phone",   "microwave",     "oven",
      "toaster",       "sink",         "refrigerator", "book",          "clock",
      "vase",          "scissors",     "teddy bear",   "hair drier",    "toothbrush"};
  return kNames;
}

std::optional<Role> RoleFromClassName(std::string_view name) {
  const std::string n = ToLower(Trim(name));
  if (n == "ball" || n == "football" || n == "sports ball" || n == "soccer ball") return Role::kBall;
  if (n == "player" || n == "players") return Role::kPlayer;
  if (n == "goalkeeper" || n == "goalie" || n == "keeper") return Role::kGoalkeeper;
  if (n == "referee" || n == "referees") return Role::kReferee;
  if (n == "person" || n == "body" || n == "pedestrian" || n == "people") return Role::kPerson;
  return std::nullopt;
}

namespace {

void FillRolesFromNames(ModelCard& card) {
  card.class_roles.clear();
  for (const auto& name : card.class_names) {
    card.class_roles.push_back(RoleFromClassName(name).value_or(Role::kUnknown));
  }
}

Result<std::array<double, 3>> Triple(const Json& value, std::string_view field,
                                     std::string_view where) {
  if (!value.is_array() || value.size() != 3) {
    return ParseError(fmt::format("{}: field '{}': expected an array of 3 numbers", where, field));
  }
  std::array<double, 3> out{};
  for (size_t i = 0; i < 3; ++i) {
    if (!value[i].is_number()) {
      return ParseError(fmt::format("{}: field '{}[{}]': expected a number", where, field, i));
    }
    out[i] = value[i].get<double>();
  }
  return out;
}

}  // namespace

ModelCard CocoCard() {
  ModelCard card;
  card.name = "coco80";
  card.class_names = CocoClassNames();
  card.class_roles.assign(card.class_names.size(), Role::kUnknown);
  card.class_roles[0] = Role::kPerson;
  card.class_roles[32] = Role::kBall;
  return card;
}

ModelCard PersonCard() {
  ModelCard card;
  card.name = "person";
  card.class_names = {"person"};
  card.class_roles = {Role::kPerson};
  return card;
}

Status ModelCard::Validate() const {
  const std::string where = fmt::format("model card '{}'", name);
  if (class_names.empty()) return InvalidArgument(where + ": field 'classes': empty");
  if (class_roles.size() != class_names.size()) {
    return InvalidArgument(where + ": class_roles and classes differ in length");
  }
  if (!class_min_score.empty() && class_min_score.size() != class_names.size()) {
    return InvalidArgument(where + ": class_min_score and classes differ in length");
  }
  if (input_width_px < 0 || input_height_px < 0 || input_width_px % 32 != 0 ||
      input_height_px % 32 != 0) {
    return InvalidArgument(fmt::format(
        "{}: field 'input_size': {}x{} (each side must be a positive multiple of 32, or 0)", where,
        input_width_px, input_height_px));
  }
  if (!(scale > 0) || !std::isfinite(scale)) {
    return InvalidArgument(fmt::format("{}: field 'scale': {} (must be > 0)", where, scale));
  }
  for (double s : std) {
    if (!(s > 0)) return InvalidArgument(where + ": field 'std': entries must be > 0");
  }
  if (strides.empty()) return InvalidArgument(where + ": field 'strides': empty");
  for (int s : strides) {
    if (s <= 0) return InvalidArgument(where + ": field 'strides': entries must be > 0");
  }
  if (pad_value < 0 || pad_value > 255) {
    return InvalidArgument(fmt::format("{}: field 'pad_value': {} (must be in 0..255)", where,
                                       pad_value));
  }
  if (ball_head_stride < 0) {
    return InvalidArgument(fmt::format("{}: field 'ball_head_stride': {} (must be > 0, or 0: none)",
                                       where, ball_head_stride));
  }
  if (ball_head_stride > 0 &&
      std::find(class_roles.begin(), class_roles.end(), Role::kBall) == class_roles.end()) {
    return InvalidArgument(where + ": field 'ball_head_stride': no class has the ball role");
  }
  return OkStatus();
}

Result<ModelCard> ParseModelCard(const Json& json, std::string_view source) {
  const std::string where = fmt::format("model card {}", source);
  if (!json.is_object()) return ParseError(where + ": expected a JSON object");
  ModelCard card;
  card.name = std::string(source);
  if (json.contains("name")) { TL_ASSIGN_OR_RETURN(card.name, JsonString(json, "name", where)); }
  if (json.contains("layout")) {
    TL_ASSIGN_OR_RETURN(std::string layout, JsonString(json, "layout", where));
    auto parsed = ModelLayoutFromString(layout);
    if (!parsed) return ParseError(where + ": field 'layout': " + parsed.error().message);
    card.layout = *parsed;
  }
  if (card.layout == ModelLayout::kDarknet) {
    card.resize = ResizeMode::kStretch;
  } else if (card.layout == ModelLayout::kYolox) {
    card.resize = ResizeMode::kLetterbox;
    card.scale = 1.0;
    card.swap_rb = false;
  }
  if (json.contains("input_size")) {
    const Json& size = json["input_size"];
    if (!size.is_array() || size.size() != 2 || !size[0].is_number_integer() ||
        !size[1].is_number_integer()) {
      return ParseError(where + ": field 'input_size': expected [width, height] integers");
    }
    card.input_width_px = size[0].get<int>();
    card.input_height_px = size[1].get<int>();
  }
  if (json.contains("resize")) {
    TL_ASSIGN_OR_RETURN(std::string resize, JsonString(json, "resize", where));
    auto parsed = ResizeModeFromString(resize);
    if (!parsed) return ParseError(where + ": field 'resize': " + parsed.error().message);
    card.resize = *parsed;
  }
  if (json.contains("pad_value")) {
    TL_ASSIGN_OR_RETURN(card.pad_value, JsonNumber(json, "pad_value", where));
  }
  if (json.contains("scale")) { TL_ASSIGN_OR_RETURN(card.scale, JsonNumber(json, "scale", where)); }
  if (json.contains("mean")) { TL_ASSIGN_OR_RETURN(card.mean, Triple(json["mean"], "mean", where)); }
  if (json.contains("std")) { TL_ASSIGN_OR_RETURN(card.std, Triple(json["std"], "std", where)); }
  if (json.contains("swap_rb")) {
    if (!json["swap_rb"].is_boolean()) {
      return ParseError(where + ": field 'swap_rb': expected true or false");
    }
    card.swap_rb = json["swap_rb"].get<bool>();
  }
  if (json.contains("strides")) {
    const Json& strides = json["strides"];
    if (!strides.is_array()) return ParseError(where + ": field 'strides': expected an array");
    card.strides.clear();
    for (const auto& s : strides) {
      if (!s.is_number_integer()) {
        return ParseError(where + ": field 'strides': expected integers");
      }
      card.strides.push_back(s.get<int>());
    }
  }
  if (json.contains("ball_head_stride")) {
    if (!json["ball_head_stride"].is_number_integer()) {
      return ParseError(where + ": field 'ball_head_stride': expected an integer");
    }
    card.ball_head_stride = json["ball_head_stride"].get<int>();
  }
  TL_ASSIGN_OR_RETURN(const Json* classes, JsonField(json, "classes", where));
  if (!classes->is_array() || classes->empty()) {
    return ParseError(where + ": field 'classes': expected a non-empty array of class names");
  }
  for (size_t i = 0; i < classes->size(); ++i) {
    if (!(*classes)[i].is_string()) {
      return ParseError(fmt::format("{}: field 'classes[{}]': expected a string", where, i));
    }
    card.class_names.push_back((*classes)[i].get<std::string>());
  }
  FillRolesFromNames(card);
  auto class_index = [&](const std::string& name) -> std::optional<size_t> {
    for (size_t i = 0; i < card.class_names.size(); ++i) {
      if (card.class_names[i] == name) return i;
    }
    return std::nullopt;
  };
  if (json.contains("roles")) {
    const Json& roles = json["roles"];
    if (!roles.is_object()) {
      return ParseError(where + ": field 'roles': expected an object {class name: role}");
    }
    // An explicit mapping replaces the guess from class names: unlisted classes are dropped.
    card.class_roles.assign(card.class_names.size(), Role::kUnknown);
    for (const auto& [name, value] : roles.items()) {
      auto index = class_index(name);
      if (!index) {
        return ParseError(fmt::format("{}: field 'roles': '{}' is not in 'classes'", where, name));
      }
      if (!value.is_string() || !RoleFromString(value.get<std::string>())) {
        return ParseError(fmt::format(
            "{}: field 'roles.{}': expected one of player, goalkeeper, referee, ball, person, "
            "unknown",
            where, name));
      }
      card.class_roles[*index] = *RoleFromString(value.get<std::string>());
    }
  }
  if (json.contains("min_score")) {
    const Json& scores = json["min_score"];
    if (!scores.is_object()) {
      return ParseError(where + ": field 'min_score': expected an object {class name: score}");
    }
    card.class_min_score.assign(card.class_names.size(), std::numeric_limits<float>::quiet_NaN());
    for (const auto& [name, value] : scores.items()) {
      auto index = class_index(name);
      if (!index) {
        return ParseError(
            fmt::format("{}: field 'min_score': '{}' is not in 'classes'", where, name));
      }
      if (!value.is_number() || value.get<double>() < 0 || value.get<double>() > 1) {
        return ParseError(
            fmt::format("{}: field 'min_score.{}': expected a number in 0..1", where, name));
      }
      card.class_min_score[*index] = value.get<float>();
    }
  }
  auto status = card.Validate();
  if (!status) return ParseError(status.error().message);
  return card;
}

Result<ModelCard> ReadModelCard(const std::filesystem::path& path) {
  TL_ASSIGN_OR_RETURN(Json json, ReadJsonFile(path));
  return ParseModelCard(json, path.string());
}

}  // namespace touchline
