// The runner of the online pass (stage.h): decode -> cut -> policy ->
// detect -> carry -> calibrate -> track -> team -> ball -> write (-> render).
// With `threads`, decoding (with cut detection and the detection plan) and
// detection each run in a thread of their own, with bounded queues of
// queue_frames frames between them and the rest, so the three overlap on a
// multi-core machine; the stages still see every frame in decode order, so
// the outputs are the same as without threads. A live source (decode_stage.h)
// drops the frames that arrive while the queue to detection is full and
// counts them.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "touchline/pipeline/cut_stage.h"
#include "touchline/pipeline/decode_stage.h"
#include "touchline/pipeline/detect_stage.h"
#include "touchline/pipeline/frame_policy.h"
#include "touchline/pipeline/run_status.h"
#include "touchline/pipeline/stage.h"

namespace touchline {

struct OnlinePassOptions {
  bool threads = true;
  // Frames each queue holds (a live source: 1, so a frame waits behind at
  // most one other).
  int queue_frames = 2;
  Status Validate() const;
};

// Per-frame latency histogram: bounded memory whatever the match length.
class LatencyHistogram {
 public:
  void Add(double ms);
  std::optional<double> Percentile(double q) const;
  long long count() const { return count_; }

 private:
  static constexpr double kBinMs = 0.5;
  static constexpr int kBins = 20000;  // Up to 10 s.
  std::vector<long long> bins_ = std::vector<long long>(kBins, 0);
  long long count_ = 0;
};

struct OnlineStages {
  DecodeStage* decode = nullptr;
  CutStage* cut = nullptr;
  FramePolicy* policy = nullptr;
  DetectStage* detect = nullptr;
  // In order, on the calling thread; the last one ends the frame's latency.
  std::vector<Stage*> stages;
  // After the latency is taken (drawing), in order.
  std::vector<Stage*> after;
  // Called after each frame's stages (e.g. to pass the team colours on).
  std::function<void(const FrameWork&)> on_frame;
  // Called after on_frame with the pass so far (a checkpoint: analyze.cc);
  // an error stops the run.
  std::function<Status(const FrameWork&, const struct OnlinePassReport&)> after_frame;
};

struct OnlinePassReport {
  long long frames = 0;          // Frames through every stage.
  long long dropped_frames = 0;  // Live source: frames dropped because the pipeline was busy.
  time_ms_t first_ms = 0, last_ms = 0, last_step_ms = 40;
  std::map<std::string, double> stage_ms;  // Total ms per stage.
  LatencyHistogram latency;
  DecodeReport decode;
};

// A resumed run (analyze --resume): decodes the first `frames` frames again
// and passes them through cut detection, the detection plan and the
// detection stage's Skip, without detecting, so that the decoder (with its
// timestamp repairs), the cut detector and the plan stand where they stood
// after those frames; every later stage is restored from the checkpoint.
// An error when the source ends before.
Status SkipOnlinePass(const OnlineStages& stages, long long frames);

// Runs the pass to the end of the source (or max_frames), a stop request
// (recorded in *outcome) or the first error. *report is filled also when it
// fails, with what got through. A resumed run passes in the report of the
// frames before its checkpoint (frames, first_ms, last_ms, last_step_ms),
// which the pass continues.
Status RunOnlinePass(const OnlineStages& stages, const OnlinePassOptions& options,
                     const StopFlag* stop, RunOutcome* outcome, OnlinePassReport* report);

}  // namespace touchline
