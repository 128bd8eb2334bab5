// `touchline analyze` (video in, tracking data, videos and summary out) and
// `touchline eval pitch-tracking` (calibration kept through camera motion).
#include <fmt/format.h>

#include <csignal>
#include <iostream>

#include "touchline/detect/detector.h"
#include "touchline/exe/command.h"
#include "touchline/pipeline/analyze.h"
#include "touchline/pipeline/pitch_tracking_eval.h"
#include "touchline/util/file.h"
#include "touchline/util/strings.h"

namespace touchline::exe {
namespace {

int RunEvalPitchTracking(const std::vector<std::string>& args) {
  PitchTrackingEvalOptions options;
  std::string video, anchor, frames_csv;
  std::vector<std::string> checks;
  bool json = false, no_refine = false;
  FlagParser parser(
      "touchline eval pitch-tracking --video V --anchor-label L --anchor-frame N [--check LABEL "
      "...] [--json]",
      "Calibrates one frame from its keypoint label, propagates the calibration through the "
      "clip and reports alignment, forward-backward drift and error at other labelled frames.");
  parser.AddString("video", &video, "the clip", true);
  parser.AddString("anchor-label", &anchor, "pitch-keypoints label file of the anchor frame", true);
  parser.AddInt("anchor-frame", &options.anchor_frame, "0-based video frame the anchor label shows",
                true);
  parser.AddStringList("check", &checks, "another label of the same clip to score (repeatable)");
  parser.AddBool("no-refine", &no_refine, "frame-to-frame motion only, no line re-anchoring");
  parser.AddString("frames-csv", &frames_csv, "also write per-frame alignment to this CSV");
  std::string save_calibration;
  parser.AddString("save-calibration", &save_calibration,
                   "write the propagated calibration of --save-frame to this calib.json");
  parser.AddInt("save-frame", &options.save_frame,
                "frame whose calibration --save-calibration writes (default 0)");
  parser.AddBool("json", &json, "print the report as JSON on stdout");
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  options.video = video;
  options.anchor_label = anchor;
  for (const auto& c : checks) options.check_labels.push_back(c);
  options.tracker.refine_with_lines = !no_refine;
  options.save_calibration = save_calibration;
  auto report = EvaluatePitchTracking(options);
  if (!report) return ReportError(report.error());
  if (!frames_csv.empty()) {
    std::string text = "frame,alignment,valid,refined,flow_inliers\n";
    for (const auto& f : report->per_frame) {
      text += std::to_string(f.frame) + "," + (f.alignment ? std::to_string(*f.alignment) : "") +
              "," + (f.valid ? "1" : "0") + "," + (f.refined ? "1" : "0") + "," +
              std::to_string(f.flow_inliers) + "\n";
    }
    if (auto s = WriteFileAtomic(frames_csv, text); !s) return ReportError(s.error());
  }
  std::cout << report->ToJson(false).dump(json ? 2 : -1) << "\n";
  return kExitOk;
}

// "START:END" in seconds, 0 <= START < END.
Result<std::pair<double, double>> ParseSecondsWindow(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos)
    return InvalidArgument(fmt::format("expected START:END in seconds, got '{}'", text));
  const auto a = ParseDouble(text.substr(0, colon)), b = ParseDouble(text.substr(colon + 1));
  if (!a || !b || !(*a >= 0) || !(*b > *a)) {
    return InvalidArgument(
        fmt::format("expected START:END in seconds with 0 <= START < END, got '{}'", text));
  }
  return std::pair{*a, *b};
}

// SIGINT/SIGTERM during analyze: the handler only records the signal; the
// run reads it once per frame and finishes what it has (RunAnalyze). Each
// handler fires once (SA_RESETHAND): a second Ctrl-C ends the process at
// once, leaving the staging folder in --out.
StopFlag g_analyze_stop{0};

extern "C" void RequestAnalyzeStop(int signal_number) {
  g_analyze_stop.store(signal_number, std::memory_order_relaxed);
}

void InstallAnalyzeStopHandlers() {
  struct sigaction action = {};
  action.sa_handler = RequestAnalyzeStop;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND | SA_RESTART;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int RunAnalyzeCommand(const std::vector<std::string>& args) {
  std::string video, out;
  std::optional<std::string> mode, calibration, model, config, size;
  long long max_frames = -1;
  bool no_videos = false, json = false, no_auto_calibration = false;
  FlagParser parser(
      "touchline analyze VIDEO --out DIR [--mode postmatch|realtime] [--calibration calib.json] "
      "[--no-auto-calibration] [--model M] [--detections FILE] [--config FILE] [--max-frames N] "
      "[--size WxH] [--detection-hz HZ] [--live] [--no-threads] [--no-videos] [--pose] "
      "[--overwrite] "
      "[--checkpoint-every SECONDS] [--resume] [--json]",
      "Video in, tracking data in pitch metres out: tracks.csv, MOTChallenge results, "
      "SoccerNet game-state JSON, annotated.mp4, radar.mp4 and summary.json in DIR.");
  parser.AddPositional("VIDEO", &video, "video file, image folder or stream URL");
  parser.AddString("out", &out, "output folder (created)", true);
  parser.AddOptionalString("mode", &mode,
                           "postmatch (default: all passes) or realtime (online only)");
  parser.AddOptionalString(
      "calibration", &calibration,
      "calib.json of the first frame (touchline calibrate); default: found from the pitch lines");
  parser.AddBool("no-auto-calibration", &no_auto_calibration,
                 "never calibrate from the pitch lines (frames without a calibration get no pitch "
                 "coordinates)");
  parser.AddOptionalString("model", &model,
                           "detector model (default: models/yolox-nano-soccer)");
  std::optional<std::string> detections;
  parser.AddOptionalString(
      "detections", &detections,
      "detections.jsonl (touchline detect) to use instead of running the detector");
  parser.AddOptionalString("config", &config,
                           "JSON file of options (doc/formats.md); flags override it");
  parser.AddOptionalString(
      "size", &size, "detector input WxH, multiples of 32 (default 960x544, realtime 640x352)");
  parser.AddInt64("max-frames", &max_frames, "stop after N frames (default: all)");
  std::optional<double> detection_hz;
  parser.AddOptionalDouble("detection-hz", &detection_hz,
                           "detector runs per video second, boxes carried by optical flow in "
                           "between (default 10; 0 = every frame)");
  bool live = false, no_threads = false;
  parser.AddBool("live", &live,
                 "realtime: read the video at its own frame rate like a live feed, dropping the "
                 "frames that arrive while busy (summary.json dropped_frames)");
  parser.AddBool("no-threads", &no_threads,
                 "decode and detect on the main thread (same outputs, slower on several cores)");
  parser.AddBool("no-videos", &no_videos, "do not write annotated.mp4 and radar.mp4");
  parser.AddBool("json", &json, "print summary.json on stdout");
  bool overwrite = false;
  parser.AddBool("overwrite", &overwrite,
                 "replace the outputs of an earlier run in DIR (only those files)");
  std::optional<double> checkpoint_every;
  parser.AddOptionalDouble("checkpoint-every", &checkpoint_every,
                           "post-match: write a checkpoint every SECONDS of video (default 300; "
                           "0 = none), for --resume");
  bool resume = false;
  parser.AddBool("resume", &resume,
                 "continue the killed, failed or interrupted run in DIR from its last checkpoint "
                 "(same video, model and options; same rows as an uninterrupted run)");
  bool pose = false, pose_flip = false;
  std::optional<std::string> pose_model, fatigue_early, fatigue_late;
  parser.AddBool("pose", &pose,
                 "post-match pose pass: pose.csv, biomechanics.csv, skeletons on annotated.mp4 "
                 "(~20 ms per person)");
  parser.AddOptionalString(
      "pose-model", &pose_model,
      "heatmap pose model ONNX (default: ultralight-simplepose from the model dir)");
  parser.AddBool("pose-flip", &pose_flip,
                 "pose flip test: also run the mirrored crop (twice the time)");
  parser.AddOptionalString(
      "fatigue-early-s", &fatigue_early,
      "early window START:END (s of video) of the fatigue index (default: first sixth)");
  parser.AddOptionalString(
      "fatigue-late-s", &fatigue_late,
      "late window START:END (s of video) of the fatigue index (default: last sixth)");
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  AnalyzeOptions options;
  if (config) {
    if (auto s = LoadAnalyzeConfig(*config, &options); !s) return ReportError(s.error());
  }
  options.video = video;
  options.out_dir = out;
  if (mode) {
    auto m = AnalyzeModeFromString(*mode);
    if (!m) {
      std::cerr << "error: --mode: expected postmatch or realtime, got '" << *mode << "'\n";
      return kExitUsage;
    }
    options.mode = *m;
  }
  if (calibration) options.calibration = *calibration;
  if (model) options.model = *model;
  if (detections) options.detections = *detections;
  if (size) {
    auto s = ParseInputSize(*size);
    if (!s) {
      std::cerr << "error: --size: " << s.error().message << "\n";
      return kExitUsage;
    }
    options.input_width_px = s->width;
    options.input_height_px = s->height;
  }
  if (max_frames >= 0) options.max_frames = max_frames;
  if (no_videos) options.write_videos = false;
  if (detection_hz) options.detection_hz = *detection_hz;
  if (live) options.live = true;
  if (no_threads) options.threads = false;
  if (no_auto_calibration) options.auto_calibration = false;
  if (pose) options.pose = true;
  if (pose_model) options.pose_stage.pose.model_path = *pose_model;
  if (pose_flip) options.pose_stage.pose.flip_test = true;
  for (auto [text, window, name] :
       {std::tuple{&fatigue_early, &options.pose_stage.biomechanics.fatigue.early_s,
                   "--fatigue-early-s"},
        std::tuple{&fatigue_late, &options.pose_stage.biomechanics.fatigue.late_s,
                   "--fatigue-late-s"}}) {
    if (!*text) continue;
    auto w = ParseSecondsWindow(**text);
    if (!w) {
      std::cerr << "error: " << name << ": " << w.error().message << "\n";
      return kExitUsage;
    }
    *window = *w;
  }
  options.overwrite = overwrite;
  options.resume = resume;
  if (checkpoint_every) options.checkpoint_every_s = *checkpoint_every;
  if (config) options.config_file = *config;
  InstallAnalyzeStopHandlers();
  auto summary = RunAnalyze(options, &g_analyze_stop);
  if (!summary) return ReportError(summary.error());
  if (json) std::cout << summary->json.dump(2) << "\n";
  if (summary->outcome.status == RunStatus::kInterrupted) {
    std::cerr << "touchline analyze: " << summary->outcome.reason << " at frame "
              << summary->outcome.frame.value_or(summary->frames) << "; the outputs so far are in "
              << out << " (summary.json says \"interrupted\")\n";
    // The shell convention for a process ended by a signal: 128 + its number.
    const int signal_number = g_analyze_stop.load();
    return signal_number > 0 && signal_number < 64 ? 128 + signal_number : kExitError;
  }
  return kExitOk;
}

TL_REGISTER_COMMAND("analyze", "video to tracking data, annotated and radar videos, summary",
                    RunAnalyzeCommand);

TL_REGISTER_SUBCOMMAND("eval", "pitch-tracking",
                       "propagate a keypoint calibration through a clip and measure drift",
                       RunEvalPitchTracking);

}  // namespace
}  // namespace touchline::exe
