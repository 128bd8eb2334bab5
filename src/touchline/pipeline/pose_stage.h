// The pose pass of post-match analysis: decode the video again, estimate the
// pose of every detected (not predicted) person row of the refined
// tracks.csv, smooth each track's keypoints in time, and compute the
// biomechanics; writes pose.csv and biomechanics.csv (doc/formats.md) and
// returns what summary.json and the annotated video need. The poses of the
// whole video are held in memory (~0.5 KB each; a 90-minute wide-shot match
// has ~2 million person-frames), so the pass is meant for clips and
// segments; see doc/cli.md.
#pragma once

#include <filesystem>
#include <string>
#include <unordered_map>
#include <vector>

#include "touchline/pipeline/run_status.h"
#include "touchline/pose/player_biomechanics.h"
#include "touchline/pose/pose_estimator.h"
#include "touchline/pose/pose_smoothing.h"
#include "touchline/util/json.h"
#include "touchline/util/status.h"

namespace touchline {

struct PoseStageOptions {
  PoseOptions pose;
  PoseSmoothingOptions smoothing;
  BiomechanicsRunOptions biomechanics;
  // Officials are estimated too (their posture is not needed, but leaving
  // them out would make the skeleton toggle look broken); the ball never.
  bool include_referees = true;

  Status Validate() const;
};

struct PoseStageResult {
  std::vector<PoseKeypoints> poses;  // Smoothed, sorted by frame then track.
  // Players and kicks; the samples are in biomechanics.csv (cleared here).
  BiomechanicsReport biomechanics;
  long long frames = 0;              // Frames decoded.
  long long frames_with_people = 0;  // Frames with at least one person row.
  long long persons = 0;             // Poses estimated.
  long long reliable = 0;            // ... of which tall enough to trust.
  long long skipped_small = 0;       // Person rows too small to estimate.
  double estimate_ms = 0;            // Wall time in the estimator.
  std::string model_path;

  // Poses of one frame (indices into `poses`).
  std::unordered_map<frame_index_t, std::vector<size_t>> by_frame;
};

// Runs the pass over `video` with the outputs already in `dir` (frames.csv,
// tracks.csv), writes dir/pose.csv and dir/biomechanics.csv.
// `stop` (may be null) is read once per frame: when set, the pass ends there,
// records the interruption in *outcome and writes the poses of the frames
// done.
Result<PoseStageResult> RunPoseStage(const std::string& video, const std::filesystem::path& dir,
                                     const PoseStageOptions& options,
                                     const StopFlag* stop = nullptr, RunOutcome* outcome = nullptr);

// The "pose" object of summary.json: model, counts, cost per person and per
// frame, per-player biomechanics and kicks.
OrderedJson PoseSummaryJson(const PoseStageResult& result);

}  // namespace touchline
