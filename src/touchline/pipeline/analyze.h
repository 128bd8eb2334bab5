// `touchline analyze`: match video in, tracking data in pitch metres, an
// annotated video, a radar video and a summary out. Streaming frame by frame
// through the stages of the online pass (pipeline/stage.h: decode with PTS
// -> cut detection -> detection at detection_hz, boxes carried by optical
// flow in between -> calibration tracking -> tracking -> team identification
// -> ball -> rows written as they go; the policy in frame_policy.h); the
// post-match mode adds passes over the rows written in pass one (fragment
// linking, team relabelling from the whole track, gap interpolation,
// smoothing) and renders the videos from the refined rows. Stages and
// outputs are described in doc/pipeline.md, file formats in doc/formats.md.
#pragma once

#include <map>
#include <optional>
#include <string>

#include "touchline/pipeline/analyze_options.h"
#include "touchline/pipeline/run_status.h"
#include "touchline/util/json.h"
#include "touchline/util/status.h"

namespace touchline {

struct AnalyzeSummary {
  long long frames = 0;
  double duration_s = 0;     // Video time covered (last PTS - first PTS + one frame).
  double wall_s = 0;         // Processing time.
  double fps_processed = 0;  // frames / wall_s.
  long long calibrated_frames = 0;
  int cuts = 0;
  int auto_calibration_tries = 0;  // Calibrations from the image tried.
  int auto_calibrations = 0;       // Of which accepted and anchored.
  int model_calibrations = 0;      // Of those, found by the landmark model (the rest: lines).
  long long rows = 0;              // Rows in tracks.csv.
  double realtime_factor = 0;      // duration_s / wall_s: video seconds per wall second.
  long long detector_runs =
      0;  // Frames the detector (or detections file) ran on; the rest carried by flow.
  long long carried_boxes = 0;   // People boxes carried by optical flow between detections.
  long long dropped_frames = 0;  // Live source: frames dropped because the pipeline was behind.
  std::map<std::string, double> stage_ms;  // Total milliseconds per stage.
  std::optional<double> latency_p50_ms;    // Real-time mode: per-frame latency.
  std::optional<double> latency_p99_ms;
  // Complete, or interrupted (by `stop`) with the reason and frame; a failed
  // run returns its error instead (its summary.json says "failed").
  RunOutcome outcome;
  DecodeReport decode;                // Timestamp repairs, decode errors, truncation of the input.
  long long checkpoints_written = 0;  // By this run and the runs it continues.
  double checkpoint_ms = 0;           // Writing them, in this process.
  std::optional<long long> resumed_from_frame;  // --resume: frames of the checkpoint.
  OrderedJson json;                             // The whole summary.json.
};

// Runs the pipeline into options.out_dir through a staging folder
// (run_folder.h). `stop` (may be null) is read once per frame: when set, the
// run finishes what it has (rows so far, post-processing, summary.json with
// "status": "interrupted") and returns that summary. On an error after the
// first frame the outputs so far are still moved into out_dir with a
// summary.json saying "failed"; the error names the file, field or frame.
Result<AnalyzeSummary> RunAnalyze(AnalyzeOptions options, const StopFlag* stop = nullptr);

}  // namespace touchline
