// Parts of `touchline analyze` timed alone, for bench/pipeline.sh (which also
// times the whole pipeline and compares strided with every-frame tracks):
//   pipeline_bench decode VIDEO [MAX_FRAMES]
//       decode only (the analyze decode stage), one JSON line;
//   pipeline_bench detect VIDEO WxH HZ [MAX_FRAMES] [MODEL]
//       the detector at input WxH on the frames the analyze policy picks at
//       HZ detector runs per video second (0 = every frame), decode time
//       left out; one JSON line.
// realtime_factor = video seconds / wall seconds of the timed part.
#include <iostream>
#include <string>

#include <fmt/format.h>

#include "touchline/detect/detector.h"
#include "touchline/pipeline/analyze_options.h"
#include "touchline/pipeline/decode_stage.h"
#include "touchline/pipeline/frame_policy.h"
#include "touchline/util/json.h"
#include "touchline/util/log.h"

namespace touchline {
namespace {

int Fail(const Error& e) {
  std::cerr << "pipeline_bench: " << e.ToString() << "\n";
  return 1;
}

int Decode(const std::string& video, long long max_frames) {
  DecodeStageOptions o;
  o.video = video;
  o.max_frames = max_frames;
  auto stage = DecodeStage::Open(o);
  if (!stage) return Fail(stage.error());
  const double t0 = MonotonicSeconds();
  long long n = 0;
  double first_ms = 0, last_ms = 0;
  while (true) {
    auto f = (*stage)->Next();
    if (!f) return Fail(f.error());
    if (!*f) break;
    if (n == 0) first_ms = (*f)->time_ms;
    last_ms = (*f)->time_ms;
    ++n;
  }
  const double wall = MonotonicSeconds() - t0;
  const double video_s = n > 1 ? (last_ms - first_ms) / 1000.0 * n / (n - 1) : 0;
  OrderedJson j;
  j["part"] = "decode";
  j["video"] = video;
  j["size_px"] = {(*stage)->Info().width_px, (*stage)->Info().height_px};
  j["frames"] = n;
  j["video_s"] = video_s;
  j["wall_s"] = wall;
  j["ms_per_frame"] = n ? 1000.0 * wall / n : 0;
  j["realtime_factor"] = wall > 0 ? video_s / wall : 0;
  std::cout << j.dump() << "\n";
  return 0;
}

int Detect(const std::string& video, const std::string& size, double hz, long long max_frames,
           const std::string& model) {
  DecodeStageOptions o;
  o.video = video;
  o.max_frames = max_frames;
  auto stage = DecodeStage::Open(o);
  if (!stage) return Fail(stage.error());
  auto input = ParseInputSize(size);
  if (!input) return Fail(input.error());
  // The detector exactly as analyze builds it (default model and its card,
  // pitch mask on), at the size asked.
  AnalyzeOptions a;
  a.model = model;
  a.input_width_px = input->width;
  a.input_height_px = input->height;
  a.ApplyModeDefaults();
  const DetectorOptions d = a.detector;
  auto detector = Detector::Create(d);
  if (!detector) return Fail(detector.error());
  FramePolicyOptions p;
  p.detection_hz = hz;
  FramePolicy policy(p);
  double detect_s = 0, forward_ms = 0;
  long long n = 0, runs = 0;
  double first_ms = 0, last_ms = 0;
  while (true) {
    auto f = (*stage)->Next();
    if (!f) return Fail(f.error());
    if (!*f) break;
    if (n == 0) first_ms = (*f)->time_ms;
    last_ms = (*f)->time_ms;
    ++n;
    FrameWork w;
    w.frame = std::move(**f);
    policy.PlanDetection(&w);
    if (!w.plan.detect) continue;
    const double t = MonotonicSeconds();
    auto boxes = (*detector)->Detect(w.frame.image);
    if (!boxes) return Fail(boxes.error());
    detect_s += MonotonicSeconds() - t;
    forward_ms += (*detector)->LastTiming().forward_ms;
    ++runs;
  }
  const double video_s = n > 1 ? (last_ms - first_ms) / 1000.0 * n / (n - 1) : 0;
  OrderedJson j;
  j["part"] = "detect";
  j["video"] = video;
  j["model"] = d.model_path;
  j["input_px"] = {input->width, input->height};
  j["hz_asked"] = hz;
  j["frames"] = n;
  j["runs"] = runs;
  j["detection_hz"] = video_s > 0 ? runs / video_s : 0;
  j["ms_per_run"] = runs ? 1000.0 * detect_s / runs : 0;
  j["forward_ms_per_run"] = runs ? forward_ms / runs : 0;
  j["wall_s"] = detect_s;
  j["realtime_factor"] = detect_s > 0 ? video_s / detect_s : 0;
  std::cout << j.dump() << "\n";
  return 0;
}

}  // namespace
}  // namespace touchline

int main(int argc, char** argv) {
  using namespace touchline;
  const std::string usage =
      "usage: pipeline_bench decode VIDEO [MAX_FRAMES] | pipeline_bench detect VIDEO WxH HZ [MAX_FRAMES] [MODEL]\n";
  if (argc < 3) {
    std::cerr << usage;
    return 2;
  }
  const std::string part = argv[1];
  if (part == "decode") return Decode(argv[2], argc > 3 ? std::stoll(argv[3]) : 0);
  if (part == "detect" && argc >= 5) {
    return Detect(argv[2], argv[3], std::stod(argv[4]), argc > 5 ? std::stoll(argv[5]) : 0, argc > 6 ? argv[6] : "");
  }
  std::cerr << usage;
  return 2;
}
