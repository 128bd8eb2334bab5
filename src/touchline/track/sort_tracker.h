// SORT: Bewley, Ge, Ott, Ramos, Upcroft, "Simple Online and Realtime
// Tracking", ICIP 2016. Kalman prediction plus one IoU assignment per frame;
// a track is reported after min_hits consecutive matches and deleted when it
// has not been matched for max_age_ms. Differences from sort.py: the motion
// model is the (cx, cy, a, h) filter of math/kalman_filter.h rather than
// SORT's (cx, cy, area, ratio) filter, and ages are times, not frame counts.
#pragma once

#include <optional>
#include <vector>

#include "touchline/track/internal/track_core.h"
#include "touchline/track/tracker.h"

namespace touchline {

class SortTracker : public Tracker {
 public:
  // Options must be valid (Tracker::Create validates them).
  SortTracker(const SortOptions& options, const KalmanFilterOptions& kalman);

  Result<std::vector<TrackState>> Update(const std::vector<Detection>& detections, time_ms_t time_ms,
                                         const std::optional<cv::Matx23d>& image_from_previous) override;
  using Tracker::Update;
  void Reset() override;
  void SaveState(StateWriter& out) const override;
  Status LoadState(StateReader& in) override;

 private:
  struct SortTrack {
    track_internal::Track core;
    int hit_streak = 0;                // Consecutive matched frames (sort.py hit_streak).
    bool matched_previous_frame = true;  // A new track counts as just matched.
  };

  SortOptions options_;
  KalmanFilterOptions kalman_;
  std::vector<SortTrack> tracks_;
  track_id_t next_id_ = 1;
  int frame_count_ = 0;
  std::optional<time_ms_t> last_time_ms_;
};

}  // namespace touchline
