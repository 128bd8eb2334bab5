// `touchline pose` (poses of people in one image or video frame) and
// `touchline eval pose` (COCO OKS keypoint AP on a labelled dataset).
#include <fmt/format.h>

#include <iostream>
#include <opencv2/imgcodecs.hpp>

#include "touchline/detect/detections_file.h"
#include "touchline/detect/detector.h"
#include "touchline/exe/command.h"
#include "touchline/pipeline/pose_eval.h"
#include "touchline/pose/biomechanics.h"
#include "touchline/pose/pose_estimator.h"
#include "touchline/render/render.h"
#include "touchline/util/json.h"
#include "touchline/util/paths.h"
#include "touchline/util/strings.h"
#include "touchline/video/frame_source.h"

namespace touchline::exe {
namespace {

// Flags shared by both commands: the pose model and how it runs.
struct PoseFlags {
  std::string model, decoding = std::string(ToString(PoseOptions{}.decoding));
  bool flip = false;
  double padding = PoseOptions{}.box_padding;

  void Add(FlagParser& parser) {
    parser.AddString("pose-model", &model,
                     "heatmap pose model ONNX (default: ultralight-simplepose from the model dir)");
    parser.AddBool("flip", &flip,
                   "flip test: also run the mirrored crop and average (twice the time)");
    parser.AddString("decoding", &decoding,
                     "heatmap peak refinement: dark (default), quarter or argmax");
    parser.AddDouble("padding", &padding, "crop = person box scaled by this (default 1.25)");
  }
  Status Apply(PoseOptions& o) const {
    o.model_path = model;
    o.flip_test = flip;
    o.box_padding = padding;
    TL_ASSIGN_OR_RETURN(o.decoding, HeatmapDecodingFromString(decoding));
    return o.Validate();
  }
};

// "x,y,w,h" in pixels.
Result<Box> ParseBox(const std::string& text) {
  const auto parts = Split(text, ',');
  if (parts.size() != 4)
    return InvalidArgument(fmt::format("--box: expected x,y,w,h, got '{}'", text));
  std::array<double, 4> v{};
  for (size_t i = 0; i < 4; ++i) {
    const auto d = ParseDouble(parts[i]);
    if (!d)
      return InvalidArgument(fmt::format("--box: '{}' is not a number in '{}'", parts[i], text));
    v[i] = *d;
  }
  if (!(v[2] > 0 && v[3] > 0))
    return InvalidArgument(fmt::format("--box: width and height must be > 0 in '{}'", text));
  return Box{v[0], v[1], v[2], v[3]};
}

OrderedJson PoseJson(const PoseKeypoints& p) {
  OrderedJson j;
  j["box"] = {p.box.x_px, p.box.y_px, p.box.w_px, p.box.h_px};
  j["score"] = p.score;
  j["reliable"] = p.reliable;
  OrderedJson kps = OrderedJson::object();
  for (int k = 0; k < kNumCocoKeypoints; ++k) {
    const Keypoint& kp = p.keypoints[static_cast<size_t>(k)];
    kps[std::string(ToString(static_cast<CocoKeypoint>(k)))] = {kp.x_px, kp.y_px, kp.score};
  }
  j["keypoints"] = kps;
  const PoseAngles a = ComputePoseAngles(p);
  auto m = [](const std::optional<Measure>& v) { return v ? Json(v->value) : Json(); };
  j["angles_deg"] = {{"knee_flexion_left", m(a.knee_flexion_left_deg)},
                     {"knee_flexion_right", m(a.knee_flexion_right_deg)},
                     {"trunk_lean", m(a.trunk_lean_deg)},
                     {"arm_left", m(a.arm_angle_left_deg)},
                     {"arm_right", m(a.arm_angle_right_deg)},
                     {"shoulder_line", m(a.shoulder_line_deg)}};
  return j;
}

int RunPose(const std::vector<std::string>& args) {
  PoseFlags pose_flags;
  std::string input, boxes_file, draw, detector_model;
  std::vector<std::string> box_texts;
  long long frame_index = 0;
  bool detect = false;
  FlagParser parser(
      "touchline pose IMAGE|VIDEO [--frame N] (--box x,y,w,h ... | --boxes detections.jsonl | "
      "--detect) "
      "[--draw OUT.png] [--pose-model M] [--flip]",
      "Estimates the COCO-17 pose of each person box in one image or video frame and prints JSON "
      "(keypoints in image pixels, score, reliability, angles; doc/biomechanics.md).");
  parser.AddPositional("INPUT", &input, "image or video file");
  parser.AddInt64("frame", &frame_index, "0-based frame of a video (default 0)");
  parser.AddStringList("box", &box_texts, "a person box x,y,w,h in pixels (repeatable)");
  parser.AddString("boxes", &boxes_file,
                   "detections.jsonl (touchline detect): the boxes of --frame");
  parser.AddBool("detect", &detect, "find the people with the detector");
  parser.AddString("detector-model", &detector_model,
                   "detector for --detect (default: yolox-nano-coco)");
  parser.AddString("draw", &draw, "also write the image with the skeletons drawn");
  pose_flags.Add(parser);
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  const int sources =
      (!box_texts.empty() ? 1 : 0) + (!boxes_file.empty() ? 1 : 0) + (detect ? 1 : 0);
  if (sources != 1) {
    std::cerr << "error: give exactly one of --box, --boxes or --detect\n";
    return kExitUsage;
  }
  PoseOptions pose_options;
  if (auto s = pose_flags.Apply(pose_options); !s) return ReportError(s.error());
  // The frame: an image, or frame N of a video.
  cv::Mat image = cv::imread(input, cv::IMREAD_COLOR);
  if (image.empty()) {
    FrameSourceOptions so;
    so.uri = input;
    auto source = FrameSource::Create(so);
    if (!source) return ReportError(source.error());
    for (long long i = 0;; ++i) {
      auto next = (*source)->Next();
      if (!next) return ReportError(next.error());
      if (!*next) {
        return ReportError(
            Error{ErrorCode::kInvalidArgument,
                  fmt::format("'{}' has no frame {} (it ended after {})", input, frame_index, i)});
      }
      if ((*next)->index == frame_index) {
        image = (*next)->image;
        break;
      }
    }
  }
  std::vector<Box> boxes;
  for (const auto& t : box_texts) {
    auto b = ParseBox(t);
    if (!b) {
      std::cerr << "error: " << b.error().message << "\n";
      return kExitUsage;
    }
    boxes.push_back(*b);
  }
  if (!boxes_file.empty()) {
    auto frames = ReadDetectionsFile(boxes_file);
    if (!frames) return ReportError(frames.error());
    bool found = false;
    for (const auto& f : *frames) {
      if (f.frame != frame_index) continue;
      found = true;
      for (const auto& d : f.detections) {
        if (d.role != Role::kBall) boxes.push_back(d.box);
      }
    }
    if (!found) {
      return ReportError(Error{ErrorCode::kNotFound, fmt::format("{}: no detections of frame {}",
                                                                 boxes_file, frame_index)});
    }
  }
  if (detect) {
    DetectorOptions dopt;
    dopt.model_path = detector_model.empty() ? ModelPath("yolox-nano-coco/yolox_nano.onnx").string()
                                             : detector_model;
    auto detector = Detector::Create(dopt);
    if (!detector) return ReportError(detector.error());
    auto dets = (*detector)->Detect(image);
    if (!dets) return ReportError(dets.error());
    for (const auto& d : *dets) {
      if (d.role != Role::kBall && d.role != Role::kUnknown) boxes.push_back(d.box);
    }
  }
  auto estimator = PoseEstimator::Create(pose_options);
  if (!estimator) return ReportError(estimator.error());
  auto poses = (*estimator)->Estimate(image, boxes);
  if (!poses) return ReportError(poses.error());
  OrderedJson out;
  out["input"] = input;
  out["frame"] = frame_index;
  out["image_size_px"] = {image.cols, image.rows};
  out["model"] = (*estimator)->Options().model_path;
  OrderedJson list = OrderedJson::array();
  cv::Mat drawn = image.clone();
  for (size_t i = 0; i < poses->size(); ++i) {
    if (!(*poses)[i]) {
      list.push_back({{"box", {boxes[i].x_px, boxes[i].y_px, boxes[i].w_px, boxes[i].h_px}},
                      {"skipped", "box too small or outside the image"}});
      continue;
    }
    list.push_back(PoseJson(*(*poses)[i]));
    DrawSkeleton(drawn, *(*poses)[i], cv::Scalar(0, 200, 255));
  }
  out["poses"] = list;
  if (!draw.empty() && !cv::imwrite(draw, drawn)) {
    return ReportError(Error{ErrorCode::kIo, fmt::format("cannot write '{}'", draw)});
  }
  std::cout << out.dump(2) << "\n";
  return kExitOk;
}

int RunEvalPose(const std::vector<std::string>& args) {
  PoseFlags pose_flags;
  std::string dataset, annotations, images, boxes = "gt", detector_model, detector_size, results;
  bool json = false;
  FlagParser parser(
      "touchline eval pose --dataset DIR [--boxes gt|detected] [--json] [--flip] [--pose-model M]",
      "Scores the pose estimator with COCO's OKS keypoint AP on a COCO person keypoints dataset "
      "(DIR/person_keypoints.json and DIR/images/), on ground-truth or detected person boxes.");
  parser.AddString("dataset", &dataset, "folder with person_keypoints.json and images/", true);
  parser.AddString("annotations", &annotations,
                   "COCO keypoints JSON (default DIR/person_keypoints.json)");
  parser.AddString("images", &images, "image folder (default DIR/images)");
  parser.AddString("boxes", &boxes,
                   "gt: the labelled person boxes; detected: Touchline's detector");
  parser.AddString("detector-model", &detector_model,
                   "detector for --boxes detected (default: yolox-nano-coco)");
  parser.AddString("detector-size", &detector_size, "detector input WxH (default 640x640)");
  parser.AddString("results", &results, "also write the predictions as a COCO results JSON");
  parser.AddBool("json", &json, "print the report as JSON (default: also JSON, one line)");
  pose_flags.Add(parser);
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  PoseEvalOptions o;
  o.dataset_dir = dataset;
  o.annotations = annotations;
  o.images_dir = images;
  o.results_path = results;
  auto b = PoseEvalBoxesFromString(boxes);
  if (!b) {
    std::cerr << "error: " << b.error().message << "\n";
    return kExitUsage;
  }
  o.boxes = *b;
  if (auto s = pose_flags.Apply(o.pose); !s) return ReportError(s.error());
  o.detector.model_path = detector_model.empty()
                              ? ModelPath("yolox-nano-coco/yolox_nano.onnx").string()
                              : detector_model;
  auto size = ParseInputSize(detector_size.empty() ? "640x640" : detector_size);
  if (!size) {
    std::cerr << "error: --detector-size: " << size.error().message << "\n";
    return kExitUsage;
  }
  o.detector.input_width_px = size->width;
  o.detector.input_height_px = size->height;
  auto report = EvaluatePose(o);
  if (!report) return ReportError(report.error());
  std::cout << report->ToJson().dump(json ? 2 : -1) << "\n";
  return kExitOk;
}

TL_REGISTER_COMMAND("pose", "COCO-17 poses of person boxes in an image or video frame", RunPose);
TL_REGISTER_SUBCOMMAND("eval", "pose",
                       "COCO OKS keypoint AP of the pose estimator on a labelled dataset",
                       RunEvalPose);

}  // namespace
}  // namespace touchline::exe
