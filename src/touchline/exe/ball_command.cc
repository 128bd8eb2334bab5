// `touchline eval ball` (doc/cli.md, "eval ball"): ball tracker recall and
// precision per frame on SoccerTrack ground truth through synthetic
// detections (every tracker in the same run), or the ball detection window
// on real broadcast label frames beside the full-frame detector.
#include <fmt/format.h>

#include <iostream>
#include <string>
#include <vector>

#include "touchline/exe/command.h"
#include "touchline/pipeline/analyze_options.h"
#include "touchline/pipeline/ball_tracking_eval.h"
#include "touchline/util/json.h"
#include "touchline/util/paths.h"
#include "touchline/util/strings.h"

namespace touchline::exe {
namespace {

bool ParseSize(const std::string& text, int* w, int* h) {
  const auto x = text.find('x');
  if (x == std::string::npos) return false;
  const auto a = ParseInt(text.substr(0, x)), b = ParseInt(text.substr(x + 1));
  if (!a || !b || *a <= 0 || *b <= 0) return false;
  *w = static_cast<int>(*a);
  *h = static_cast<int>(*b);
  return true;
}

int RunEvalBall(const std::vector<std::string>& args) {
  SoccerTrackBallEvalOptions st;
  st.ball.miss_rate = 0.2;
  st.ball.jitter_px = 1.0;
  st.players.miss_rate = 0.1;
  WindowBallEvalOptions win;
  std::string soccertrack, frames, trackers = "greedy,kalman", model, card, size,
                                   window = "320x320", unstretch;
  long long seed = 1;
  double conf = 0.1;
  int threads = 0;
  bool json = false;
  FlagParser parser(
      "touchline eval ball (--soccertrack bbdf.csv [--frames A-B] [--seed S] [--miss-rate X] "
      "[--jitter-px X] "
      "[--occlusion-miss X] [--clutter X] [--trackers greedy,kalman] | --dataset DIR [--split "
      "valid] "
      "[--unstretch WxH] [--model M] [--card C] [--size WxH] [--window WxH] [--prior-error-px X]) "
      "[--radius-px X] [--json]",
      "Per-frame ball track recall and precision. --soccertrack: the ball trackers on synthetic "
      "detections made "
      "from SoccerTrack ground truth (misses, jitter, occlusion at the feet, false balls at "
      "players), all in the "
      "same run. --dataset: the ball detection window (a full-resolution crop around a prediction "
      "off the true "
      "ball by up to --prior-error-px) on real label frames, beside the full-frame detector.");
  parser.AddString("soccertrack", &soccertrack, "SoccerTrack bbdf CSV (ball = object 300)");
  parser.AddString("frames", &frames, "1-based frame range A-B to score (default all)");
  parser.AddInt64("seed", &seed, "random seed [1]");
  parser.AddDouble("miss-rate", &st.ball.miss_rate, "ball detection miss probability [0.2]");
  parser.AddDouble("jitter-px", &st.ball.jitter_px, "ball box jitter std, px [1]");
  parser.AddDouble("occlusion-miss", &st.occlusion_miss_rate,
                   "extra miss probability while the ball is inside a player's box [0.7]");
  parser.AddDouble("clutter", &st.clutter_per_frame,
                   "false balls per frame at players' feet/heads [0.5]");
  parser.AddString("trackers", &trackers, "comma-separated: greedy, kalman [greedy,kalman]");
  parser.AddString("dataset", &win.dataset_dir, "YOLO-format dataset folder (data.yaml)");
  parser.AddString("split", &win.split, "split [valid]");
  parser.AddString("unstretch", &unstretch, "resize images to WxH first");
  parser.AddString("model", &model, "detector model (default: analyze's default)");
  parser.AddString("card", &card, "model card JSON");
  parser.AddString("size", &size, "frame detector input WxH (default: the card's, else 960x544)");
  parser.AddString("window", &window, "window (= window detector input) WxH [320x320]");
  parser.AddDouble("prior-error-px", &win.prior_error_px,
                   "largest offset of the prediction per axis, px [48]");
  parser.AddDouble("conf", &conf, "--dataset: minimum ball score [0.1]");
  parser.AddInt("threads", &threads, "OpenCV worker threads (0 = OpenCV default)");
  parser.AddInt("max-images", &win.max_images, "--dataset: only the first N images (0 = all)");
  double radius = -1;
  parser.AddDouble(
      "radius-px", &radius,
      "match radius, px (default: --soccertrack 10, --dataset the ball box's larger side + 4)");
  parser.AddBool("json", &json, "print the report as JSON on stdout");
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  if (soccertrack.empty() == win.dataset_dir.empty()) {
    std::cerr << "error: give exactly one of --soccertrack and --dataset\n";
    return kExitUsage;
  }
  if (!soccertrack.empty()) {
    st.bbdf_path = soccertrack;
    st.seed = static_cast<std::uint64_t>(seed);
    st.ball.seed = st.seed * 2 + 1;
    st.players.seed = st.seed * 2 + 2;
    if (radius >= 0) st.match_radius_px = radius;
    if (!frames.empty()) {
      const auto dash = frames.find('-');
      const auto a = dash == std::string::npos ? std::nullopt : ParseInt(frames.substr(0, dash));
      const auto b = dash == std::string::npos ? std::nullopt : ParseInt(frames.substr(dash + 1));
      if (!a || !b || *a < 1 || *b < *a) {
        std::cerr << "error: --frames '" << frames << "': expected A-B with 1 <= A <= B\n";
        return kExitUsage;
      }
      st.first_frame = *a;
      st.last_frame = *b;
    }
    std::vector<std::pair<std::string, BallTrackerOptions>> list;
    for (const auto& name : Split(trackers, ',')) {
      const auto kind = BallTrackerKindFromString(name);
      if (!kind) {
        std::cerr << "error: --trackers: unknown tracker '" << name << "' (greedy, kalman)\n";
        return kExitUsage;
      }
      BallTrackerOptions t;
      t.kind = *kind;
      list.emplace_back(std::string(name), t);
    }
    auto report = EvaluateBallTrackersOnSoccerTrack(st, list);
    if (!report) return ReportError(report.error());
    if (json) {
      std::cout << BallEvalReportToJson(*report).dump(2) << "\n";
      return kExitOk;
    }
    std::cout << fmt::format("ball detections: frame recall {:.3f}, precision {:.3f}\n",
                             report->detection_recall, report->detection_precision);
    for (const auto& s : report->trackers) {
      std::cout << fmt::format(
          "{:<8} recall {:.3f}  precision {:.3f}  outputs {}  predicted {} ({} correct)  "
          "error {:.1f} px  tracks {}\n",
          s.tracker, s.recall, s.precision, s.output_frames, s.predicted_outputs,
          s.predicted_true_positives, s.mean_error_px, s.tracks);
    }
    return kExitOk;
  }
  AnalyzeOptions defaults;
  defaults.ApplyModeDefaults();
  win.frame_detector.model_path = model.empty() ? defaults.model : model;
  win.frame_detector.card_path = card;
  win.frame_detector.confidence_threshold = static_cast<float>(conf);
  win.frame_detector.threads = threads;
  win.min_score = static_cast<float>(conf);
  win.seed = static_cast<std::uint64_t>(seed);
  if (radius >= 0) win.match_radius_px = radius;
  int w = 0, h = 0;
  if (!size.empty()) {
    if (!ParseSize(size, &w, &h)) {
      std::cerr << "error: --size '" << size << "': expected WxH\n";
      return kExitUsage;
    }
    win.frame_detector.input_width_px = w;
    win.frame_detector.input_height_px = h;
  } else if (model.empty()) {
    win.frame_detector.input_width_px = defaults.input_width_px;
    win.frame_detector.input_height_px = defaults.input_height_px;
  }
  win.window_detector = win.frame_detector;
  if (!ParseSize(window, &w, &h)) {
    std::cerr << "error: --window '" << window << "': expected WxH\n";
    return kExitUsage;
  }
  win.window_detector.input_width_px = w;
  win.window_detector.input_height_px = h;
  if (!unstretch.empty() &&
      !ParseSize(unstretch, &win.unstretch_width_px, &win.unstretch_height_px)) {
    std::cerr << "error: --unstretch '" << unstretch << "': expected WxH\n";
    return kExitUsage;
  }
  auto report = EvaluateBallWindow(win);
  if (!report) return ReportError(report.error());
  if (json) {
    OrderedJson j = WindowBallEvalReportToJson(*report);
    j["model"] = win.frame_detector.model_path;
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  std::cout << fmt::format("{} images, {} with a ball\n", report->images, report->images_with_ball);
  std::cout << fmt::format("frame detector: recall {:.3f}  precision {:.3f}  {:.1f} ms/frame\n",
                           report->frame_recall, report->frame_precision, report->frame_ms);
  std::cout << fmt::format("window {}:  recall {:.3f}  precision {:.3f}  {:.1f} ms/window\n",
                           window, report->window_recall, report->window_precision,
                           report->window_ms);
  return kExitOk;
}

}  // namespace

TL_REGISTER_SUBCOMMAND("eval", "ball",
                       "ball tracker recall/precision per frame (SoccerTrack) or the ball window",
                       RunEvalBall);

}  // namespace touchline::exe
