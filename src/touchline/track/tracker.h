// Online multi-object trackers over per-frame detections: SORT (Bewley et al.
// 2016) and ByteTrack (Zhang et al. 2022), both on the constant-velocity box
// Kalman filter of math/kalman_filter.h, with optional camera-motion
// compensation (BoT-SORT, Aharon et al. 2022) and an explicit reset for camera
// cuts. A tracker returns value snapshots of its tracks after each frame.
#pragma once

#include <memory>
#include <opencv2/core/matx.hpp>
#include <optional>
#include <string_view>
#include <vector>

#include "touchline/detect/detection.h"
#include "touchline/math/box.h"
#include "touchline/math/kalman_filter.h"
#include "touchline/math/state_io.h"
#include "touchline/util/ids.h"
#include "touchline/util/status.h"

namespace touchline {

// Life cycle of a track in the snapshot of one frame.
enum class TrackStatus {
  kTentative,  // Matched this frame but not (or no longer) confirmed: not reported as output.
  kConfirmed,  // Matched this frame and confirmed: the tracker's output for this frame.
  kLost,       // Not matched this frame; kept (predicted) until its max age passes.
  kRemoved,    // Deleted in this frame; it appears once with this status, then never again.
};
std::string_view ToString(TrackStatus status);
// Accepts "tentative", "confirmed", "lost", "removed".
std::optional<TrackStatus> TrackStatusFromString(std::string_view name);

// Snapshot of one track after a frame.
struct TrackState {
  track_id_t id = kInvalidTrackId;  // Unique over the tracker's lifetime, never reused (even across Reset).
  Box box;                          // Kalman estimate (image pixels) after this frame.
  float score = 0;                  // Score of the last matched detection.
  TrackStatus status = TrackStatus::kTentative;
  Role role = Role::kUnknown;       // Most frequent role among matched detections.
  int class_id = -1;                // Class id of the last matched detection.
  time_ms_t first_seen_ms = 0;      // Timestamp of the detection that started the track.
  time_ms_t last_matched_ms = 0;    // Timestamp of the last matched detection.
  double age_ms = 0;                // Time since the track started.
  int hits = 0;                     // Number of matched detections.
  Point2 velocity_pxps;             // Estimated box-centre velocity, pixels per second.
  int detection_index = -1;         // Index of the detection matched this frame in the input, -1 if none.
};

enum class TrackerKind { kSort, kByteTrack };
std::string_view ToString(TrackerKind kind);
// Accepts "sort" and "bytetrack".
std::optional<TrackerKind> TrackerKindFromString(std::string_view name);

// SORT (Bewley et al. 2016, reference implementation abewley/sort defaults).
struct SortOptions {
  // Minimum IoU for a detection-track match (sort.py iou_threshold 0.3).
  double iou_threshold = 0.3;
  // Consecutive matches before a track is reported (sort.py min_hits 3); all
  // tracks are reported during the first min_hits frames, as in sort.py.
  int min_hits = 3;
  // A track not matched for longer than this is deleted. sort.py's max_age is
  // 1 frame: 50 ms keeps a track through one missed frame at 20..30 fps.
  double max_age_ms = 50.0;
  // Detections below this score are ignored (sort.py uses every detection).
  double min_score = 0.0;
  Status Validate() const;
};

// ByteTrack (Zhang et al. 2022, reference implementation ifzhang/ByteTrack defaults).
struct ByteTrackOptions {
  // Detections above this score are "high" and used first (track_thresh 0.5).
  double high_score_threshold = 0.5;
  // Detections above this score and below the high threshold are used in the
  // second association only (ByteTrack's fixed 0.1).
  double low_score_threshold = 0.1;
  // A new track starts only from a high detection at least this score
  // (det_thresh = track_thresh + 0.1).
  double new_track_threshold = 0.6;
  // Maximum IoU distance (1 - IoU, score-fused) in the first association (match_thresh 0.8).
  double first_match_distance = 0.8;
  // Maximum IoU distance for low-score detections (ByteTrack: 0.5).
  double second_match_distance = 0.5;
  // Maximum IoU distance for tracks seen in one frame only (ByteTrack: 0.7).
  double unconfirmed_match_distance = 0.7;
  // Multiply IoU by the detection score in the first and unconfirmed
  // associations (ByteTrack does this except on MOT20).
  bool fuse_score = true;
  // A lost track is deleted after this long (track_buffer 30 frames at 30 fps = 1 s).
  double max_lost_ms = 1000.0;
  // Tracked and lost tracks closer than this IoU distance are duplicates; the
  // younger one is removed (ByteTrack: 0.15).
  double duplicate_distance = 0.15;
  Status Validate() const;
};

struct TrackerOptions {
  TrackerKind kind = TrackerKind::kByteTrack;  // Which tracker Create builds.
  SortOptions sort;                            // Used when kind == kSort.
  ByteTrackOptions bytetrack;                  // Used when kind == kByteTrack.
  KalmanFilterOptions kalman;                  // Motion model of both.
  Status Validate() const;
};

class Tracker {
 public:
  virtual ~Tracker() = default;

  // Builds the tracker `options.kind` names; error naming the bad option.
  static Result<std::unique_ptr<Tracker>> Create(const TrackerOptions& options);

  // Processes one frame: predicts every track to `time_ms`, moves the
  // predictions by `image_from_previous` (the camera motion since the previous
  // frame, see camera_motion.h) when given, associates the detections and
  // returns snapshots of every track alive after the frame plus those removed
  // in it. Timestamps must increase; detections with zero width or height are
  // ignored; a non-finite box or score is an error naming its index.
  virtual Result<std::vector<TrackState>> Update(const std::vector<Detection>& detections, time_ms_t time_ms,
                                                 const std::optional<cv::Matx23d>& image_from_previous) = 0;
  Result<std::vector<TrackState>> Update(const std::vector<Detection>& detections, time_ms_t time_ms) {
    return Update(detections, time_ms, std::nullopt);
  }

  // Forgets every track (after a camera cut); the next frame starts fresh.
  // Ids keep counting, so no id is ever reused.
  virtual void Reset() = 0;

  // The whole state (tracks, Kalman states, id counter) for a checkpoint
  // (math/state_io.h); LoadState into a tracker made with the same options
  // continues exactly as the saved one would have.
  virtual void SaveState(StateWriter& out) const = 0;
  virtual Status LoadState(StateReader& in) = 0;
};

}  // namespace touchline
