// `touchline detect` (detections per frame of a video, folder or image) and
// `touchline eval detection` (COCO AP of a detector on a YOLO-format dataset).
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "touchline/detect/run_detection.h"
#include "touchline/exe/command.h"
#include "touchline/io/mot.h"
#include "touchline/metrics/detection_eval.h"
#include "touchline/util/json.h"
#include "touchline/util/log.h"
#include "touchline/util/strings.h"

namespace touchline::exe {
namespace {

// Detector flags shared by both commands.
struct DetectorFlags {
  std::string model;
  std::string card;
  std::string size;
  bool tile = false;
  bool tile_all = false;
  bool pitch_mask = false;
  std::optional<double> conf;
  std::optional<double> ball_conf;
  double nms_iou = NmsOptions{}.iou_threshold;
  int threads = 0;

  void Add(FlagParser& parser) {
    parser.AddString("model", &model,
                     ".onnx model, or Darknet .weights (with its .cfg beside it); default: "
                     "models/yolox-nano-soccer (football-players-detection fine-tune)");
    parser.AddString("card", &card, "model card JSON (classes, roles, layout, preprocessing)");
    parser.AddString("size", &size, "network input WxH, multiples of 32 (default: card, cfg or 640x640)");
    parser.AddBool("tile", &tile, "also run overlapping full-resolution tiles (ball detections only)");
    parser.AddBool("tile-all", &tile_all, "with --tile, keep every role from the tiles, not only the ball");
    parser.AddBool("pitch-mask", &pitch_mask, "drop detections whose foot point is off the grass");
    parser.AddOptionalDouble("conf", &conf, "minimum detection score");
    parser.AddOptionalDouble("ball-conf", &ball_conf, "minimum score for the ball (default: --conf)");
    parser.AddDouble("nms-iou", &nms_iou, "NMS IoU threshold (default 0.45)");
    parser.AddInt("threads", &threads, "OpenCV worker threads (0 = OpenCV default)");
  }

  Status Apply(DetectorOptions& options) const {
    options.model_path = model.empty() ? DefaultDetectorModel() : model;
    options.card_path = card;
    if (!size.empty()) {
      TL_ASSIGN_OR_RETURN(cv::Size s, ParseInputSize(size));
      options.input_width_px = s.width;
      options.input_height_px = s.height;
    }
    options.tiling.enabled = tile;
    options.tiling.ball_only = !tile_all;
    options.pitch_mask.enabled = pitch_mask;
    if (conf) options.confidence_threshold = static_cast<float>(*conf);
    if (ball_conf) options.role_min_score[Role::kBall] = static_cast<float>(*ball_conf);
    options.nms.iou_threshold = nms_iou;
    options.threads = threads;
    return options.Validate();
  }
};

int RunDetect(const std::vector<std::string>& args) {
  DetectorFlags detector_flags;
  std::string input, out, mot;
  double folder_fps = FrameSourceOptions{}.folder_fps;
  long long max_frames = 0;
  bool json = false;
  FlagParser parser(
      "touchline detect [--model M] [--card C] --input VIDEO|IMAGE|DIR --out detections.jsonl "
      "[--size WxH] [--tile] [--pitch-mask] [--mot det.txt]",
      "Detects players, goalkeepers, referees and the ball in every frame and writes one JSON "
      "line per frame (doc/formats.md, detections.jsonl).");
  detector_flags.Add(parser);
  parser.AddString("input", &input, "video file, stream URL, image folder or image", true);
  parser.AddString("out", &out, "detections.jsonl to write", true);
  parser.AddString("mot", &mot, "also write MOTChallenge det.txt (1-based frames)");
  parser.AddDouble("folder-fps", &folder_fps, "frame rate giving image-folder frames their timestamps (default 25)");
  parser.AddInt64("max-frames", &max_frames, "stop after N frames (0 = all)");
  parser.AddBool("json", &json, "print a run summary as JSON on stdout");
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;

  RunDetectionOptions options;
  if (auto s = detector_flags.Apply(options.detector); !s) {
    std::cerr << "error: " << s.error().ToString() << "\n";
    return kExitUsage;
  }
  options.source.uri = input;
  options.source.folder_fps = folder_fps;
  options.out_path = out;
  options.max_frames = max_frames;
  std::vector<MotRow> mot_rows;
  FrameDetectionsSink sink;
  if (!mot.empty()) {
    sink = [&mot_rows](const FrameDetections& frame) -> Status {
      for (const Detection& d : frame.detections) {
        MotRow row;
        row.frame = frame.frame + 1;
        row.box = d.box;
        row.conf = d.score;
        mot_rows.push_back(row);
      }
      return OkStatus();
    };
  }
  auto summary = RunDetection(options, sink);
  if (!summary) return ReportError(summary.error());
  if (!mot.empty()) {
    if (auto s = WriteMotFile(mot, std::move(mot_rows), MotFileKind::kDetections); !s) {
      return ReportError(s.error());
    }
  }
  const double n = std::max<long long>(1, summary->frames);
  LogInfo("{} frames, {} detections, {:.1f} s; per frame: pre {:.1f} ms, forward {:.1f} ms, post {:.1f} ms",
          summary->frames, summary->detections, summary->seconds, summary->total.pre_ms / n,
          summary->total.forward_ms / n, summary->total.post_ms / n);
  if (summary->decode_errors > 0) {
    LogWarning("{}: {} frames skipped as undecodable", options.source.uri, summary->decode_errors);
  }
  if (json) {
    OrderedJson j;
    j["frames"] = summary->frames;
    j["detections"] = summary->detections;
    j["decode_errors"] = summary->decode_errors;
    j["seconds"] = summary->seconds;
    j["ms_per_frame"] = {{"pre", summary->total.pre_ms / n},
                         {"forward", summary->total.forward_ms / n},
                         {"post", summary->total.post_ms / n}};
    std::cout << j.dump(2) << "\n";
  }
  return kExitOk;
}

int RunEvalDetection(const std::vector<std::string>& args) {
  DetectorFlags detector_flags;
  DetectionEvalOptions options;
  std::string unstretch;
  bool json = false;
  FlagParser parser(
      "touchline eval detection [--model M] --dataset DIR [--split valid] [--json] [--size WxH] "
      "[--unstretch 1920x1080] [--tile] [--pitch-mask]",
      "Runs a detector over a YOLO-format dataset split and reports COCO AP@0.5 and "
      "AP@[.5:.95] per class and mean, class-agnostic person AP, ball AP, precision/recall at "
      "the best-F1 threshold and milliseconds per image.");
  detector_flags.Add(parser);
  parser.AddString("dataset", &options.dataset_path, "folder with data.yaml", true);
  parser.AddString("split", &options.split, "split to evaluate: train, valid or test (default valid)");
  parser.AddString("unstretch", &unstretch, "resize images to WxH before inference (labels follow)");
  parser.AddInt("max-images", &options.max_images, "evaluate only the first N images (0 = all)");
  parser.AddDouble("operating-score", &options.ap.operating_score,
                   "score cut of the fixed precision/recall operating point (default 0.3)");
  parser.AddBool("json", &json, "print the report as JSON on stdout");
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  if (!detector_flags.conf) detector_flags.conf = options.detector.confidence_threshold;
  if (auto s = detector_flags.Apply(options.detector); !s) {
    std::cerr << "error: " << s.error().ToString() << "\n";
    return kExitUsage;
  }
  if (!unstretch.empty()) {
    const auto x = unstretch.find('x');
    const auto w = x == std::string::npos ? std::nullopt : ParseInt(unstretch.substr(0, x));
    const auto h = x == std::string::npos ? std::nullopt : ParseInt(unstretch.substr(x + 1));
    if (!w || !h || *w <= 0 || *h <= 0) {
      std::cerr << "error: --unstretch '" << unstretch << "': expected WxH, e.g. 1920x1080\n";
      return kExitUsage;
    }
    options.unstretch_size = cv::Size(static_cast<int>(*w), static_cast<int>(*h));
  }
  auto report = EvaluateDetectionOnDataset(options);
  if (!report) return ReportError(report.error());
  const OrderedJson j = report->ToJson();
  if (json) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << fmt::format("images {}  mAP@0.5 {}  mAP@[.5:.95] {}\n", report->images,
                             j["map50"].dump(), j["map"].dump());
    for (const auto& [name, r] : report->classes) {
      std::cout << fmt::format("  {:<10} AP50 {:.3f}  AP {:.3f}  P {:.3f}  R {:.3f}\n", name,
                               r.ap50, r.ap, r.precision, r.recall);
    }
    std::cout << fmt::format("  person(all) AP50 {:.3f}  AP {:.3f}\n  ball        AP50 {:.3f}  AP {:.3f}\n",
                             report->person.ap50, report->person.ap, report->ball.ap50,
                             report->ball.ap);
    std::cout << fmt::format("  ms/image: pre {:.1f}  forward {:.1f}  post {:.1f}\n",
                             report->ms_per_image.pre_ms, report->ms_per_image.forward_ms,
                             report->ms_per_image.post_ms);
  }
  return kExitOk;
}

TL_REGISTER_COMMAND("detect", "detect players, referees and the ball in a video, folder or image",
                    RunDetect);
TL_REGISTER_SUBCOMMAND("eval", "detection", "COCO AP of a detector on a YOLO-format dataset",
                       RunEvalDetection);

}  // namespace
}  // namespace touchline::exe
