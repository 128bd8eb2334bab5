#include "touchline/track/byte_tracker.h"

#include <algorithm>

namespace touchline {
namespace {

using track_internal::IouMatrix;
using track_internal::Track;

// Gated assignment on IoU distance (1 - IoU, optionally fused with the
// detection score as 1 - IoU * score), ByteTrack's linear_assignment(thresh).
std::vector<std::pair<int, int>> Associate(const std::vector<Box>& tracks, const std::vector<Box>& dets,
                                           const std::vector<float>& scores, bool fuse, double max_distance) {
  const CostMatrix iou = IouMatrix(tracks, dets);
  CostMatrix cost(iou.rows, iou.cols);
  for (int r = 0; r < iou.rows; ++r) {
    for (int c = 0; c < iou.cols; ++c) {
      cost.at(r, c) = 1.0 - iou.at(r, c) * (fuse ? static_cast<double>(scores[c]) : 1.0);
    }
  }
  return SolveLinearAssignment(cost, max_distance).Pairs();
}

}  // namespace

ByteTracker::ByteTracker(const ByteTrackOptions& options, const KalmanFilterOptions& kalman)
    : options_(options), kalman_(kalman) {}

void ByteTracker::Reset() {
  tracks_.clear();
  first_frame_ = true;
  last_time_ms_.reset();
}

Result<std::vector<TrackState>> ByteTracker::Update(const std::vector<Detection>& detections, time_ms_t t,
                                                    const std::optional<cv::Matx23d>& image_from_previous) {
  TL_RETURN_IF_ERROR(track_internal::CheckTime(t, last_time_ms_));
  TL_ASSIGN_OR_RETURN(std::vector<int> usable, track_internal::UsableDetections(detections));
  last_time_ms_ = t;
  std::vector<int> high, low;
  for (int i : usable) {
    const double s = detections[i].score;
    if (s > options_.high_score_threshold) {
      high.push_back(i);
    } else if (s > options_.low_score_threshold) {
      low.push_back(i);
    }
  }

  // Pool: confirmed tracked plus lost tracks; unconfirmed ones are kept apart
  // and, as in ByteTrack, not predicted (they are one frame old).
  std::vector<int> pool, unconfirmed;
  for (int k = 0; k < static_cast<int>(tracks_.size()); ++k) {
    ByteTrack& tr = tracks_[k];
    tr.core.detection_index = -1;
    if (tr.state == State::kTracked && !tr.activated) {
      unconfirmed.push_back(k);
      continue;
    }
    // A lost track keeps its position but stops growing (ByteTrack zeroes vh).
    if (tr.state != State::kTracked) tr.core.kf.mean[7] = 0;
    tr.core.PredictTo(t, kalman_);
    pool.push_back(k);
  }
  if (image_from_previous) {
    for (int k : pool) track_internal::ApplyMotion(tracks_[k].core, *image_from_previous);
    for (int k : unconfirmed) track_internal::ApplyMotion(tracks_[k].core, *image_from_previous);
  }
  auto boxes_of_tracks = [&](const std::vector<int>& ks) {
    std::vector<Box> b;
    for (int k : ks) b.push_back(tracks_[k].core.kf.ToBox());
    return b;
  };
  auto boxes_of_dets = [&](const std::vector<int>& ds, std::vector<float>* scores) {
    std::vector<Box> b;
    for (int d : ds) {
      b.push_back(detections[d].box);
      scores->push_back(detections[d].score);
    }
    return b;
  };
  auto match = [&](int k, int d) {
    ByteTrack& tr = tracks_[k];
    tr.core.Match(detections[d], d, t, kalman_);
    tr.state = State::kTracked;
    tr.activated = true;
  };

  // First association: pool with high-score detections.
  std::vector<float> high_scores;
  const std::vector<Box> high_boxes = boxes_of_dets(high, &high_scores);
  std::vector<char> pool_matched(pool.size(), 0), high_used(high.size(), 0);
  for (auto [r, c] : Associate(boxes_of_tracks(pool), high_boxes, high_scores, options_.fuse_score,
                               options_.first_match_distance)) {
    match(pool[r], high[c]);
    pool_matched[r] = 1;
    high_used[c] = 1;
  }

  // Second association: still-unmatched tracked (not lost) tracks with low detections.
  std::vector<int> remaining_tracked;
  for (size_t r = 0; r < pool.size(); ++r) {
    if (!pool_matched[r] && tracks_[pool[r]].state == State::kTracked) remaining_tracked.push_back(pool[r]);
  }
  std::vector<float> low_scores;
  const std::vector<Box> low_boxes = boxes_of_dets(low, &low_scores);
  std::vector<char> remaining_matched(remaining_tracked.size(), 0);
  for (auto [r, c] : Associate(boxes_of_tracks(remaining_tracked), low_boxes, low_scores, false,
                               options_.second_match_distance)) {
    match(remaining_tracked[r], low[c]);
    remaining_matched[r] = 1;
  }
  for (size_t r = 0; r < remaining_tracked.size(); ++r) {
    if (!remaining_matched[r]) tracks_[remaining_tracked[r]].state = State::kLost;
  }

  // Unconfirmed tracks with the high detections left over.
  std::vector<int> high_left;
  std::vector<float> left_scores;
  for (size_t c = 0; c < high.size(); ++c) {
    if (!high_used[c]) high_left.push_back(high[c]);
  }
  const std::vector<Box> left_boxes = boxes_of_dets(high_left, &left_scores);
  std::vector<char> unconfirmed_matched(unconfirmed.size(), 0), left_used(high_left.size(), 0);
  for (auto [r, c] : Associate(boxes_of_tracks(unconfirmed), left_boxes, left_scores, options_.fuse_score,
                               options_.unconfirmed_match_distance)) {
    match(unconfirmed[r], high_left[c]);
    unconfirmed_matched[r] = 1;
    left_used[c] = 1;
  }
  std::vector<char> removed(tracks_.size(), 0);
  for (size_t r = 0; r < unconfirmed.size(); ++r) {
    if (!unconfirmed_matched[r]) removed[unconfirmed[r]] = 1;
  }
  // Lost tracks past their age.
  for (size_t k = 0; k < tracks_.size(); ++k) {
    const ByteTrack& tr = tracks_[k];
    if (tr.state == State::kLost && t - tr.core.last_matched_ms > options_.max_lost_ms) removed[k] = 1;
  }

  // New tracks from confident unmatched high detections; on the very first
  // frame they are confirmed at once (ByteTrack activates frame 1 tracks).
  for (size_t c = 0; c < high_left.size(); ++c) {
    if (left_used[c]) continue;
    const Detection& d = detections[high_left[c]];
    if (d.score < options_.new_track_threshold) continue;
    ByteTrack tr;
    tr.core = Track::Start(next_id_++, d, high_left[c], t, kalman_);
    tr.state = State::kTracked;
    tr.activated = first_frame_;
    tracks_.push_back(std::move(tr));
  }
  removed.resize(tracks_.size(), 0);
  first_frame_ = false;

  // Duplicates between tracked and lost tracks: keep the older one.
  std::vector<int> tracked_ids, lost_ids;
  for (size_t k = 0; k < tracks_.size(); ++k) {
    if (removed[k]) continue;
    // Every tracked track left here is confirmed or new (unmatched
    // unconfirmed ones were removed above), as in ByteTrack's tracked list.
    (tracks_[k].state == State::kTracked ? tracked_ids : lost_ids).push_back(static_cast<int>(k));
  }
  {
    const CostMatrix iou = IouMatrix(boxes_of_tracks(tracked_ids), boxes_of_tracks(lost_ids));
    for (int r = 0; r < iou.rows; ++r) {
      for (int c = 0; c < iou.cols; ++c) {
        if (1.0 - iou.at(r, c) >= options_.duplicate_distance) continue;
        const Track& p = tracks_[tracked_ids[r]].core;
        const Track& q = tracks_[lost_ids[c]].core;
        // ByteTrack compares frame_id - start_frame: first to last match.
        if (p.last_matched_ms - p.first_seen_ms > q.last_matched_ms - q.first_seen_ms) {
          removed[lost_ids[c]] = 1;
        } else {
          removed[tracked_ids[r]] = 1;
        }
      }
    }
  }

  std::vector<TrackState> out;
  std::vector<ByteTrack> kept;
  for (size_t k = 0; k < tracks_.size(); ++k) {
    ByteTrack& tr = tracks_[k];
    if (removed[k]) {
      out.push_back(tr.core.Snapshot(TrackStatus::kRemoved, t));
      continue;
    }
    TrackStatus status = TrackStatus::kLost;
    if (tr.state == State::kTracked) status = tr.activated ? TrackStatus::kConfirmed : TrackStatus::kTentative;
    out.push_back(tr.core.Snapshot(status, t));
    kept.push_back(std::move(tr));
  }
  tracks_ = std::move(kept);
  return out;
}

void ByteTracker::SaveState(StateWriter& out) const {
  out.Section("byte_tracker");
  out.Pod(static_cast<uint64_t>(tracks_.size()));
  for (const auto& t : tracks_) {
    t.core.Save(out);
    out.Pod(t.state);
    out.Pod(t.activated);
  }
  out.Pod(next_id_);
  out.Pod(first_frame_);
  out.Pod(last_time_ms_);
}

Status ByteTracker::LoadState(StateReader& in) {
  in.Section("byte_tracker");
  uint64_t n = 0;
  in.Pod(&n);
  tracks_.clear();
  for (uint64_t i = 0; i < n && in.ok(); ++i) {
    ByteTrack t;
    t.core.Load(in);
    in.Pod(&t.state);
    in.Pod(&t.activated);
    tracks_.push_back(t);
  }
  in.Pod(&next_id_);
  in.Pod(&first_frame_);
  in.Pod(&last_time_ms_);
  return in.status();
}

}  // namespace touchline
