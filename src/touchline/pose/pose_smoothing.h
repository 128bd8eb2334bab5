// Temporal smoothing of one track's keypoints with the One Euro filter
// (Casiez, Roussel and Vogel, CHI 2012: a first-order low-pass whose cutoff
// rises with speed, so slow drift is smoothed hard and fast limbs lag
// little). Post-match runs it forwards and backwards and averages the two
// passes, which cancels most of the lag; real time uses the forward pass.
#pragma once

#include <vector>

#include "touchline/pose/keypoints.h"
#include "touchline/util/status.h"

namespace touchline {

struct PoseSmoothingOptions {
  // Cutoff at rest, Hz. 1.5 Hz keeps a 1.5 Hz stride (running) at ~70 % of
  // its amplitude with one pass and the zero-phase pair, and removes the
  // frame-to-frame jitter (>5 Hz) of the heatmap peaks.
  double min_cutoff_hz = 1.5;
  // Cutoff growth with speed, per (body height / s): a kicking foot at ~10
  // body heights/s gets a cutoff near 1.5 + 10 x 1.0 Hz and is not blunted.
  double beta = 1.0;
  // Cutoff of the speed estimate itself, Hz (the One Euro paper's default).
  double d_cutoff_hz = 1.0;
  // Keypoints scoring below this are gaps: they do not feed the filter and
  // are written unsmoothed with their (low) score.
  double min_score = 0.3;
  // A gap longer than this restarts the filter, so a keypoint that reappears
  // is not pulled towards where it was long ago.
  double max_gap_ms = 250;
  // Forward-backward average (post-match) instead of the causal pass.
  bool zero_phase = true;

  Status Validate() const;
};

// Smooths the poses of one track in place. `poses` must be sorted by time
// (strictly increasing); scores, boxes and reliability flags are kept.
Status SmoothPoseTrack(std::vector<PoseKeypoints>& poses, const PoseSmoothingOptions& options);

}  // namespace touchline
