// ByteTrack: Zhang et al., "ByteTrack: Multi-Object Tracking by Associating
// Every Detection Box", ECCV 2022. Tracks are first matched to high-score
// detections (IoU fused with score), the remaining tracked ones to low-score
// detections, and one-frame-old tracks to what high detections are left; lost
// tracks are kept for max_lost_ms and can be re-found under their old id.
// Ages are times (ms), not frame counts.
#pragma once

#include <optional>
#include <vector>

#include "touchline/track/internal/track_core.h"
#include "touchline/track/tracker.h"

namespace touchline {

class ByteTracker : public Tracker {
 public:
  // Options must be valid (Tracker::Create validates them).
  ByteTracker(const ByteTrackOptions& options, const KalmanFilterOptions& kalman);

  Result<std::vector<TrackState>> Update(const std::vector<Detection>& detections, time_ms_t time_ms,
                                         const std::optional<cv::Matx23d>& image_from_previous) override;
  using Tracker::Update;
  void Reset() override;
  void SaveState(StateWriter& out) const override;
  Status LoadState(StateReader& in) override;

 private:
  enum class State { kTracked, kLost };
  struct ByteTrack {
    track_internal::Track core;
    State state = State::kTracked;
    bool activated = false;  // Confirmed (ByteTrack is_activated).
  };

  ByteTrackOptions options_;
  KalmanFilterOptions kalman_;
  std::vector<ByteTrack> tracks_;  // Tracked (confirmed or not) and lost.
  track_id_t next_id_ = 1;
  bool first_frame_ = true;
  std::optional<time_ms_t> last_time_ms_;
};

}  // namespace touchline
