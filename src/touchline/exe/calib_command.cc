// `touchline calibrate`, `touchline draw pitch` and `touchline eval
// calibration`: flag parsing only; the work is in calib/ and metrics/.
#include <fmt/format.h>

#include <iostream>

#include "touchline/calib/calibration.h"
#include "touchline/calib/calibration_file.h"
#include "touchline/calib/calibration_overlay.h"
#include "touchline/calib/image_calibration.h"
#include "touchline/calib/line_calibration.h"
#include "touchline/exe/command.h"
#include "touchline/io/calibration_labels.h"
#include "touchline/metrics/calibration_eval.h"
#include "touchline/metrics/image_calibration_eval.h"
#include "touchline/metrics/line_calibration_eval.h"
#include "touchline/metrics/position_eval.h"
#include "touchline/util/file.h"
#include "touchline/util/log.h"
#include "touchline/util/strings.h"
#include "touchline/video/frame_source.h"

namespace touchline::exe {
namespace {

// "1920x1080" -> cv::Size.
Result<cv::Size> ParseSize(std::string_view flag, std::string_view text) {
  const auto parts = Split(ToLower(text), 'x');
  if (parts.size() == 2) {
    auto w = ParseInt(parts[0]);
    auto h = ParseInt(parts[1]);
    if (w && h && *w > 0 && *h > 0 && *w < 1000000 && *h < 1000000) {
      return cv::Size(static_cast<int>(*w), static_cast<int>(*h));
    }
  }
  return InvalidArgument(
      fmt::format("--{} '{}': expected WIDTHxHEIGHT, e.g. 1920x1080", flag, text));
}

int UsageError(const Error& e) {
  std::cerr << "error: " << e.message << "\n";
  return kExitUsage;
}

// Frame `frame_index` of an image or video.
Result<Frame> ReadOneFrame(const std::string& path, int frame_index) {
  if (frame_index < 0) return InvalidArgument("--frame must be >= 0");
  FrameSourceOptions fo;
  fo.uri = path;
  TL_ASSIGN_OR_RETURN(auto source, FrameSource::Create(fo));
  std::optional<Frame> frame;
  for (int i = 0; i <= frame_index; ++i) {
    TL_ASSIGN_OR_RETURN(auto next, source->Next());
    // The file is shorter than asked: a failed command (exit 1), not a bad
    // command line.
    if (!next)
      return NotFound(
          fmt::format("{}: --frame {} is past the end ({} frames)", path, frame_index, i));
    frame = std::move(*next);
  }
  return std::move(*frame);
}

// `calibrate --from-image`: one frame, no labels, by the landmark model
// and/or the line search (calib/image_calibration.h).
int CalibrateFromImageCommand(const std::string& path, int frame_index, const std::string& out_path,
                              bool json, const ImageCalibrationOptions& options) {
  auto frame = ReadOneFrame(path, frame_index);
  if (!frame) {
    return frame.error().code == ErrorCode::kInvalidArgument ? UsageError(frame.error())
                                                             : ReportError(frame.error());
  }
  auto calibrator = ImageCalibrator::Create(options);
  if (!calibrator) return ReportError(calibrator.error());
  auto found = (*calibrator)->Calibrate(frame->image, DefaultPitchModel());
  if (!found) return ReportError(found.error().WithContext(path));
  Calibration calib;
  calib.image_size_px = frame->image.size();
  calib.homography = found->homography;
  if (auto camera = CameraFromHomography(found->homography, calib.image_size_px))
    calib.camera = *camera;
  if (auto s = SaveCalibration(calib, out_path); !s) return ReportError(s.error());
  if (json) {
    OrderedJson j;
    j["out"] = out_path;
    j["method"] = std::string(ToString(options.method));
    j["source"] = std::string(ToString(found->source));
    j["landmarks"] = found->landmarks;
    j["landmark_inliers"] = found->landmark_inliers;
    j["landmark_rms_px"] = found->landmark_rms_px;
    j["polished"] = found->polished;
    j["precision"] = found->precision;
    j["supported_markings"] = found->supported_markings;
    j["quality"] = found->quality;
    if (!found->model_refusal.empty()) j["model_refusal"] = found->model_refusal;
    OrderedJson pts = OrderedJson::array();
    for (const auto& l : found->detected) {
      OrderedJson p;
      p["index"] = l.index;
      p["x_px"] = l.image_px.x;
      p["y_px"] = l.image_px.y;
      p["confidence"] = l.confidence;
      pts.push_back(std::move(p));
    }
    j["detected"] = std::move(pts);
    j["focal_length_px"] =
        calib.camera ? OrderedJson(calib.camera->focal_length_px) : OrderedJson();
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << fmt::format(
        "{}: from the {} ({} landmarks, {} inliers, rms {:.1f} px; line precision {:.2f} on {} "
        "markings; quality {:.2f})\n",
        out_path,
        found->source == ImageCalibrationMethod::kLines ? "pitch lines" : "landmark model",
        found->landmarks, found->landmark_inliers, found->landmark_rms_px, found->precision,
        found->supported_markings, found->quality);
  }
  return kExitOk;
}

// `calibrate --from-lines`: one frame of an image or video, no labels.
int CalibrateFromLinesCommand(const std::string& path, int frame_index, const std::string& out_path,
                              bool json) {
  auto frame = ReadOneFrame(path, frame_index);
  if (!frame) {
    return frame.error().code == ErrorCode::kInvalidArgument ? UsageError(frame.error())
                                                             : ReportError(frame.error());
  }
  auto lines = CalibrateFromLines(frame->image, DefaultPitchModel());
  if (!lines) return ReportError(lines.error().WithContext(path));
  Calibration calib;
  calib.image_size_px = frame->image.size();
  calib.homography = lines->homography;
  if (auto camera = CameraFromHomography(lines->homography, calib.image_size_px))
    calib.camera = *camera;
  if (auto s = SaveCalibration(calib, out_path); !s) return ReportError(s.error());
  if (json) {
    OrderedJson j;
    j["out"] = out_path;
    j["line_pixels"] = lines->line_pixels;
    j["precision"] = lines->precision;
    j["recall"] = lines->recall;
    j["poses_scored"] = lines->poses_scored;
    j["supported_markings"] = lines->supported_markings;
    j["focal_length_px"] =
        calib.camera ? OrderedJson(calib.camera->focal_length_px) : OrderedJson();
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << fmt::format(
        "{}: from {} line pixels, precision {:.2f}, recall {:.2f}{}\n", out_path,
        lines->line_pixels, lines->precision, lines->recall,
        calib.camera ? fmt::format(", camera f = {:.0f} px at height {:.1f} m",
                                   calib.camera->focal_length_px, -calib.camera->Position()[2])
                     : std::string(", no camera"));
  }
  return kExitOk;
}

int RunCalibrate(const std::vector<std::string>& args) {
  std::string points_path, label_path, cvat_path, lines_path, image_path, out_path, image_size,
      original_size = "1920x1080", landmark_model;
  std::optional<std::string> method;
  int frame_index = 0;
  bool distortion = false, json = false;
  CalibrateOptions options;
  FlagParser parser(
      "touchline calibrate (--points FILE.json | --label FILE.txt | --cvat FILE.xml | --from-image "
      "IMAGE|VIDEO "
      "[--frame N] [--method lines|model|both] | --from-lines IMAGE|VIDEO [--frame N]) --out "
      "calib.json "
      "[--distortion] [--method ls|ransac|magsac] [--image-size WxH]",
      "Fits the image <-> pitch homography to labelled points (pixel + pitch metres or pixel + "
      "keypoint "
      "name, doc/formats.md), or finds it from one frame alone (--from-image: the pitch-landmark "
      "model, "
      "falling back to the line search; --from-lines: the line search), recovers the camera, "
      "optionally "
      "radial distortion, and writes calib.json.");
  parser.AddString("points", &points_path, "correspondences file (doc/formats.md)");
  parser.AddString(
      "label", &label_path,
      "instead of --points: a pitch-keypoints YOLOv8-pose label (32 keypoints, doc/formats.md)");
  parser.AddString("cvat", &cvat_path,
                   "instead of --points: CVAT 1.1 XML whose <points> labels are pitch positions "
                   "\"(x,y)\" in metres");
  parser.AddString("from-lines", &lines_path,
                   "instead of --points: calibrate this image (or --frame of this video) from its "
                   "pitch lines alone, "
                   "no labels (main broadcast camera)");
  parser.AddString(
      "from-image", &image_path,
      "instead of --points: calibrate this image (or --frame of this video) from its pixels alone, "
      "no "
      "labels, any camera (pitch-landmark model, then the line search; --method lines|model|both)");
  parser.AddInt("frame", &frame_index,
                "with --from-image/--from-lines on a video: the frame to calibrate (default 0)");
  parser.AddString(
      "landmark-model", &landmark_model,
      "with --from-image: the pitch-landmark ONNX model (default models/pitch-landmarks/)");
  parser.AddString("original-size", &original_size,
                   "with --label: the frame size the label's 640x640 image was stretched from "
                   "(default 1920x1080)");
  parser.AddString("out", &out_path, "calibration file to write", true);
  parser.AddBool("distortion", &distortion,
                 "also estimate radial distortion k1, k2 (needs >= 10 points)");
  parser.AddOptionalString(
      "method", &method,
      "estimator: ls (all points), ransac or magsac (default ls); with --from-image: lines, "
      "model or both (default both)");
  parser.AddDouble("threshold-px", &options.homography.reprojection_threshold_px,
                   "RANSAC/MAGSAC inlier threshold in pixels (default 3)");
  parser.AddInt("seed", &options.homography.seed, "MAGSAC random seed (default 0)");
  parser.AddString("image-size", &image_size,
                   "frame size WxH (required when the points file has none)");
  parser.AddBool("json", &json, "print the estimation summary as JSON on stdout");
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  if (points_path.empty() + label_path.empty() + cvat_path.empty() + lines_path.empty() +
          image_path.empty() !=
      4) {
    return UsageError(
        Error{ErrorCode::kInvalidArgument,
              "give exactly one of --points, --label, --cvat, --from-image and --from-lines"});
  }
  if (!image_path.empty()) {
    ImageCalibrationOptions io;
    auto im = ImageCalibrationMethodFromString(method.value_or("both"));
    if (!im) return UsageError(im.error());
    io.method = *im;
    io.landmarks.model_path = landmark_model;
    return CalibrateFromImageCommand(image_path, frame_index, out_path, json, io);
  }
  auto m = HomographyMethodFromString(method.value_or("ls"));
  if (!m) return UsageError(m.error());
  options.homography.method = *m;
  options.estimate_distortion = distortion;

  if (!lines_path.empty())
    return CalibrateFromLinesCommand(lines_path, frame_index, out_path, json);
  Result<CorrespondenceFile> file = CorrespondenceFile{};
  if (!points_path.empty()) {
    file = LoadCorrespondences(points_path);
  } else if (!cvat_path.empty()) {
    auto cvat = ReadCvatPoints(cvat_path);
    if (!cvat) return ReportError(cvat.error());
    for (const auto& d : cvat->duplicates)
      LogWarning("{}: label {} appears more than once; dropped", cvat_path, d);
    file->points = cvat->points;
    file->image_size_px = cvat->image_size_px;
    points_path = cvat_path;
  } else {
    auto s = ParseSize("original-size", original_size);
    if (!s) return UsageError(s.error());
    auto text = ReadFileToString(label_path);
    if (!text) return ReportError(text.error());
    auto label = ParseKeypointLabel(*text, label_path, *s);
    if (!label) return ReportError(label.error());
    file->points = label->points;
    file->image_size_px = *s;
    points_path = label_path;
  }
  if (!file) return ReportError(file.error());
  std::optional<cv::Size> size = file->image_size_px;
  if (!image_size.empty()) {
    auto s = ParseSize("image-size", image_size);
    if (!s) return UsageError(s.error());
    size = *s;
  }
  if (!size) {
    return ReportError(
        Error{ErrorCode::kInvalidArgument,
              fmt::format("{} has no 'image_size'; pass --image-size WxH", points_path)});
  }
  auto calib = Calibrate(file->points, *size, file->pitch, options);
  if (!calib) return ReportError(calib.error().WithContext(points_path));
  if (auto s = SaveCalibration(*calib, out_path); !s) return ReportError(s.error());
  if (json) {
    OrderedJson j = CalibrationToJson(*calib);
    j.erase("residuals");
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << fmt::format(
        "{}: {} points, {} inliers, rms {:.2f} px / {:.3f} m{}\n", out_path, calib->num_points,
        calib->num_inliers, calib->rms_px, calib->rms_m,
        calib->camera ? fmt::format(", camera f = {:.0f} px at height {:.1f} m",
                                    calib->camera->focal_length_px, -calib->camera->Position()[2])
                      : std::string(", no camera"));
  }
  return kExitOk;
}

int RunDrawPitch(const std::vector<std::string>& args) {
  std::string image, calib, out;
  bool no_residuals = false, no_goals = false, no_validity = false;
  OverlayOptions options;
  FlagParser parser("touchline draw pitch --image I --calib C --out O.png",
                    "Draws the pitch markings, goals, labelled points and validity region of a "
                    "calibration onto its frame.");
  parser.AddString("image", &image, "the frame (PNG/JPEG) the calibration belongs to", true);
  parser.AddString("calib", &calib, "calib.json from `touchline calibrate`", true);
  parser.AddString("out", &out, "image to write (format from the extension)", true);
  parser.AddInt("thickness", &options.line_thickness_px, "marking line width in px (default 2)");
  parser.AddBool("no-residuals", &no_residuals, "do not draw the labelled points");
  parser.AddBool("no-goals", &no_goals, "do not draw the goal frames");
  parser.AddBool("no-validity", &no_validity, "do not draw the validity region");
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  options.draw_residuals = !no_residuals;
  options.draw_goals = !no_goals;
  options.draw_validity = !no_validity;
  if (auto s = options.Validate(); !s) return UsageError(s.error());
  if (auto s = DrawPitchOnImage(image, calib, out, options); !s) return ReportError(s.error());
  return kExitOk;
}

// `eval calibration --from-image`: calibrate every labelled image from its
// pixels alone, by each method asked for, and score against the labels.
int EvalCalibrationFromImage(const std::string& dataset, const std::string& split,
                             const std::string& methods, const std::string& original_size,
                             int max_images, const std::string& landmark_model, bool per_image,
                             bool json, const std::string& out) {
  ImageCalibrationEvalOptions options;
  options.split = split;
  options.max_images = max_images;
  options.methods.clear();
  for (const auto& name : Split(methods, ',')) {
    auto m = ImageCalibrationMethodFromString(Trim(name));
    if (!m) return UsageError(m.error());
    options.methods.push_back(*m);
  }
  if (!original_size.empty()) {
    auto s = ParseSize("original-size", original_size);
    if (!s) return UsageError(s.error());
    options.original_size_px = *s;
  }
  options.calibration.landmarks.model_path = landmark_model;
  if (auto s = options.Validate(); !s) return UsageError(s.error());
  auto report = EvaluateImageCalibration(dataset, options);
  if (!report) return ReportError(report.error());
  if (!out.empty()) {
    if (auto s = WriteFileAtomic(out, report->ToJson(true).dump(2) + "\n"); !s)
      return ReportError(s.error());
  }
  if (json) {
    std::cout << report->ToJson(per_image).dump(2) << "\n";
  } else {
    for (const auto& m : report->methods) {
      std::cout << fmt::format(
          "{} ({}) {}: {} images, {} accepted, {} correct (<= {:.0f} px); reprojection median "
          "{:.1f} px, p90 {:.1f} px; pitch median {:.2f} m, p90 {:.2f} m; {:.0f} ms per image\n",
          report->dataset, report->split, ToString(m.method), m.images, m.accepted, m.correct,
          report->correct_px, m.reprojection_px.median, m.reprojection_px.p90,
          m.pitch_error_m.median, m.pitch_error_m.p90, m.ms_per_image);
    }
  }
  return kExitOk;
}

int RunEvalCalibration(const std::vector<std::string>& args) {
  std::string dataset, method = "ls", original_size, out, landmark_model;
  bool json = false, from_image = false, per_image = false;
  CalibrationEvalOptions options;
  FlagParser parser(
      "touchline eval calibration --dataset DIR [--split valid|test|train] [--json] [--noise-px 1 "
      "--seed N] | "
      "--from-image --dataset DIR [--split valid] [--method lines|model|both[,...]] [--json] "
      "[--per-image]",
      "Scores homography estimation on a pitch-keypoints, worldcup2014 or cvat-points dataset "
      "folder; with "
      "--from-image, calibration from the pixels alone on a pitch-keypoints split (doc/cli.md).");
  parser.AddBool(
      "from-image", &from_image,
      "calibrate every image from its pixels alone (no labels) and score against the labels; "
      "--method lines, model, both or a comma list of them, compared on the same images");
  parser.AddBool("per-image", &per_image,
                 "with --from-image: include every image's result in the JSON");
  parser.AddString(
      "landmark-model", &landmark_model,
      "with --from-image: the pitch-landmark ONNX model (default models/pitch-landmarks/)");
  parser.AddString("dataset", &dataset, "dataset folder", true);
  parser.AddString("split", &options.split,
                   "split: pitch-keypoints folder (valid, train) or worldcup2014 file "
                   "(test, train_val) (default valid)");
  parser.AddBool("json", &json, "print the report as JSON on stdout");
  parser.AddString("out", &out, "also write the JSON report to this file");
  parser.AddString(
      "method", &method,
      "estimator: ls, ransac or magsac (default ls); with --from-image: lines, model, both or a "
      "comma list (default both)");
  parser.AddDouble("threshold-px", &options.homography.reprojection_threshold_px,
                   "RANSAC/MAGSAC inlier threshold in pixels (default 3)");
  parser.AddDouble("noise-px", &options.noise_px,
                   "worldcup2014: pixel noise sigma on generated points (default 1)");
  parser.AddInt("seed", &options.seed,
                "worldcup2014: noise seed; also the MAGSAC seed (default 0)");
  parser.AddInt("max-images", &options.max_images,
                "evaluate at most N images, spread over the set (default all)");
  parser.AddInt("min-points", &options.min_points,
                "pitch-keypoints: visible points an image needs (default 6)");
  parser.AddString("original-size", &original_size,
                   "pitch-keypoints: size the labels were stretched from "
                   "(default 1920x1080)");
  parser.AddDouble(
      "flag-min-px", &options.flag_min_px,
      "pitch-keypoints: never flag an image below this in-sample mean residual (default 10)");
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  if (from_image) {
    return EvalCalibrationFromImage(dataset, options.split, method == "ls" ? "both" : method,
                                    original_size, options.max_images, landmark_model, per_image,
                                    json, out);
  }
  auto m = HomographyMethodFromString(method);
  if (!m) return UsageError(m.error());
  options.homography.method = *m;
  options.homography.seed = options.seed;
  if (!original_size.empty()) {
    auto s = ParseSize("original-size", original_size);
    if (!s) return UsageError(s.error());
    options.original_size_px = *s;
  }
  if (auto s = options.Validate(); !s) return UsageError(s.error());
  auto report = EvaluateCalibration(dataset, options);
  if (!report) return ReportError(report.error());
  const OrderedJson j = CalibrationEvalReportToJson(*report);
  if (!out.empty()) {
    if (auto s = WriteFileAtomic(out, j.dump(2) + "\n"); !s) return ReportError(s.error());
  }
  if (json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << fmt::format(
        "{} ({}): {} images, {} points; reprojection median {:.2f} px, p90 {:.2f} px; pitch "
        "error median {:.3f} m, p90 {:.3f} m",
        report->dataset, ToString(report->layout), report->images, report->points,
        report->reprojection_px.median, report->reprojection_px.p90, report->pitch_error_m.median,
        report->pitch_error_m.p90);
    if (report->iou_whole)
      std::cout << fmt::format("; iou_whole median {:.4f}", report->iou_whole->median);
    std::cout << fmt::format("; {} flagged\n", report->flagged.size());
  }
  return kExitOk;
}

int RunEvalLineCalibration(const std::vector<std::string>& args) {
  std::string dataset, out, original_size, working_size;
  bool json = false, per_image = false;
  LineCalibrationEvalOptions options;
  FlagParser parser(
      "touchline eval line-calibration --dataset DIR [--split valid] [--max-images N] [--json] "
      "[--per-image]",
      "Calibrates every image of a pitch-keypoints split from its pitch lines alone and scores the "
      "result "
      "against the labelled keypoints (doc/cli.md).");
  parser.AddString("dataset", &dataset, "pitch-keypoints dataset folder", true);
  parser.AddString("split", &options.split, "split folder (default valid)");
  parser.AddInt("max-images", &options.max_images,
                "evaluate at most N images, spread over the set (default all)");
  parser.AddInt("min-points", &options.min_points,
                "labelled keypoints an image needs to be scored (default 4)");
  parser.AddDouble(
      "correct-px", &options.correct_px,
      "an image is correct when its mean keypoint error is at most this (original px, default 20)");
  parser.AddDouble("min-precision", &options.calibration.min_precision,
                   "accept a calibration only with at least this precision (default 0.6)");
  parser.AddDouble("min-recall", &options.calibration.min_recall,
                   "accept a calibration only with at least this recall (default 0.45)");
  parser.AddString("original-size", &original_size,
                   "size the labels were stretched from (default 1920x1080)");
  parser.AddString("working-size", &working_size,
                   "size images are resized to before calibration (default 960x540)");
  parser.AddBool("json", &json, "print the report as JSON on stdout");
  parser.AddBool("per-image", &per_image, "include every image's result in the JSON");
  parser.AddString("out", &out, "also write the JSON report (with per-image results) to this file");
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  if (!original_size.empty()) {
    auto s = ParseSize("original-size", original_size);
    if (!s) return UsageError(s.error());
    options.original_size_px = *s;
  }
  if (!working_size.empty()) {
    auto s = ParseSize("working-size", working_size);
    if (!s) return UsageError(s.error());
    options.working_size_px = *s;
  }
  if (auto s = options.Validate(); !s) return UsageError(s.error());
  auto report = EvaluateLineCalibration(dataset, options);
  if (!report) return ReportError(report.error());
  if (!out.empty()) {
    if (auto s = WriteFileAtomic(out, report->ToJson(true).dump(2) + "\n"); !s)
      return ReportError(s.error());
  }
  if (json) {
    std::cout << report->ToJson(per_image).dump(2) << "\n";
  } else {
    std::cout << fmt::format(
        "{} ({}): {} images, {} calibrated, {} within {:.0f} px; mean keypoint error median "
        "{:.1f} px, p90 {:.1f} px; pitch median {:.2f} m; {:.0f} ms per image\n",
        report->dataset, report->split, report->images, report->calibrated, report->correct,
        report->correct_px, report->image_mean_px.median, report->image_mean_px.p90,
        report->image_mean_m.median, report->ms_mean);
  }
  return kExitOk;
}

int RunEvalPositions(const std::vector<std::string>& args) {
  std::string dataset, method = "both", landmark_model, detector_model, out;
  bool json = false, per_frame = false;
  PositionEvalOptions options;
  FlagParser parser(
      "touchline eval positions --dataset DIR [--gate-m 2] [--method lines|model|both] [--json] "
      "[--per-frame]",
      "Calibrates each labelled frame of a players-on-pitch folder from its pixels alone, detects "
      "people, "
      "projects their foot points onto the pitch and matches them one-to-one to the labelled "
      "players within "
      "the gate; frames whose labelled homography misses the painted lines (label audit) are "
      "also reported apart, as 'audited' (doc/cli.md).");
  parser.AddString("dataset", &dataset, "players-on-pitch folder (players_on_pitch.json)", true);
  parser.AddDouble("gate-m", &options.gate_m, "matching gate on the pitch in metres (default 2)");
  parser.AddString("method", &method, "calibration: lines, model or both (default both)");
  parser.AddString("landmark-model", &landmark_model,
                   "pitch-landmark ONNX model (default models/pitch-landmarks/)");
  parser.AddString(
      "model", &detector_model,
      "detector model (default: DefaultDetectorModel(), models/yolox-nano-soccer, at 960x544)");
  parser.AddInt("max-frames", &options.max_frames,
                "evaluate at most the first N frames (default all)");
  parser.AddBool("json", &json, "print the report as JSON on stdout");
  parser.AddBool("per-frame", &per_frame, "include every frame's result in the JSON");
  parser.AddString("out", &out, "also write the JSON report (with per-frame results) to this file");
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  auto m = ImageCalibrationMethodFromString(method);
  if (!m) return UsageError(m.error());
  options.calibration.method = *m;
  options.calibration.landmarks.model_path = landmark_model;
  options.detector.model_path = detector_model;
  if (auto s = options.Validate(); !s) return UsageError(s.error());
  auto report = EvaluatePositions(dataset, options);
  if (!report) return ReportError(report.error());
  if (!out.empty()) {
    if (auto s = WriteFileAtomic(out, report->ToJson(true).dump(2) + "\n"); !s)
      return ReportError(s.error());
  }
  if (json) {
    std::cout << report->ToJson(per_frame).dump(2) << "\n";
  } else {
    const auto& a = report->all;
    std::cout << fmt::format(
        "{}: {} frames, {} calibrated ({} wrong); {} of {} players positioned within {:.1f} m; "
        "error median {:.2f} m; calibration error median {:.2f} m, p90 {:.2f} m\n",
        report->dataset, a.frames, a.calibrated, a.wrong_calibrations, a.positioned, a.gt_players,
        report->gate_m, a.error_m.median, a.calibration_error_m.median, a.calibration_error_m.p90);
  }
  return kExitOk;
}

TL_REGISTER_COMMAND("calibrate", "fit the image <-> pitch homography and camera to labelled points",
                    RunCalibrate);
TL_REGISTER_SUBCOMMAND("draw", "pitch", "draw a calibration's pitch lines onto its frame",
                       RunDrawPitch);
TL_REGISTER_SUBCOMMAND("eval", "calibration", "score homography estimation on a labelled dataset",
                       RunEvalCalibration);
TL_REGISTER_SUBCOMMAND("eval", "positions",
                       "score pitch positions of detected players (calibration from the image "
                       "alone) on labelled frames",
                       RunEvalPositions);
TL_REGISTER_SUBCOMMAND("eval", "line-calibration",
                       "score calibration from pitch lines alone on labelled frames",
                       RunEvalLineCalibration);

}  // namespace
}  // namespace touchline::exe
