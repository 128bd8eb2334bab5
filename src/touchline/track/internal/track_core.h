// Pieces shared by the SORT and ByteTrack implementations: the per-track
// record, input checks, IoU cost matrices and snapshots.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include <opencv2/core/matx.hpp>

#include "touchline/detect/detection.h"
#include "touchline/math/kalman_filter.h"
#include "touchline/math/linear_assignment.h"
#include "touchline/track/tracker.h"

namespace touchline::track_internal {

inline constexpr int kNumRoles = 6;  // Role enumerators.

struct Track {
  track_id_t id = kInvalidTrackId;
  KalmanBoxState kf;
  time_ms_t state_time_ms = 0;  // Time the Kalman state refers to.
  time_ms_t first_seen_ms = 0;
  time_ms_t last_matched_ms = 0;
  float score = 0;
  int hits = 0;
  int class_id = -1;
  std::array<int, kNumRoles> role_votes{};
  int detection_index = -1;  // Matched detection in the current frame.

  // Starts a track from a detection.
  static Track Start(track_id_t id, const Detection& d, int index, time_ms_t t, const KalmanFilterOptions& o);
  // Predicts the Kalman state to time t.
  void PredictTo(time_ms_t t, const KalmanFilterOptions& o);
  // Kalman update with a matched detection at time t.
  void Match(const Detection& d, int index, time_ms_t t, const KalmanFilterOptions& o);
  Role MajorityRole() const;
  TrackState Snapshot(TrackStatus status, time_ms_t now) const;

  // Field by field for a checkpoint (cv::Vec is not trivially copyable).
  void Save(StateWriter& out) const;
  void Load(StateReader& in);
};

// Checks detections (finite values) and returns the indices of usable ones
// (positive width and height).
Result<std::vector<int>> UsableDetections(const std::vector<Detection>& detections);

// Error unless t is finite and after the previous frame's time.
Status CheckTime(time_ms_t t, const std::optional<time_ms_t>& previous);

// IoU between track predictions (rows) and detections (columns).
CostMatrix IouMatrix(const std::vector<Box>& tracks, const std::vector<Box>& detections);

// Applies a camera transform to a track's Kalman state.
void ApplyMotion(Track& track, const cv::Matx23d& image_from_previous);

}  // namespace touchline::track_internal
