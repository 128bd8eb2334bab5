#include "touchline/track/sort_tracker.h"

#include <algorithm>
#include <cmath>

namespace touchline {

using track_internal::IouMatrix;
using track_internal::Track;

SortTracker::SortTracker(const SortOptions& options, const KalmanFilterOptions& kalman)
    : options_(options), kalman_(kalman) {}

void SortTracker::Reset() {
  tracks_.clear();
  frame_count_ = 0;
  last_time_ms_.reset();
}

Result<std::vector<TrackState>> SortTracker::Update(const std::vector<Detection>& detections, time_ms_t t,
                                                    const std::optional<cv::Matx23d>& image_from_previous) {
  TL_RETURN_IF_ERROR(track_internal::CheckTime(t, last_time_ms_));
  TL_ASSIGN_OR_RETURN(std::vector<int> usable, track_internal::UsableDetections(detections));
  std::vector<int> dets;
  for (int i : usable) {
    if (detections[i].score >= options_.min_score) dets.push_back(i);
  }
  last_time_ms_ = t;
  ++frame_count_;
  std::vector<TrackState> out;

  // Predict; drop tracks whose prediction degenerated (sort.py drops NaN boxes).
  std::vector<SortTrack> live;
  for (SortTrack& tr : tracks_) {
    tr.core.PredictTo(t, kalman_);
    if (image_from_previous) track_internal::ApplyMotion(tr.core, *image_from_previous);
    tr.core.detection_index = -1;
    if (!tr.matched_previous_frame) tr.hit_streak = 0;
    const Box b = tr.core.kf.ToBox();
    if (!std::isfinite(b.x_px) || !std::isfinite(b.y_px) || !(b.w_px > 0) || !(b.h_px > 0)) {
      out.push_back(tr.core.Snapshot(TrackStatus::kRemoved, t));
      continue;
    }
    live.push_back(std::move(tr));
  }
  tracks_ = std::move(live);

  std::vector<Box> track_boxes, det_boxes;
  for (const SortTrack& tr : tracks_) track_boxes.push_back(tr.core.kf.ToBox());
  for (int i : dets) det_boxes.push_back(detections[i].box);
  const CostMatrix iou = IouMatrix(track_boxes, det_boxes);
  std::vector<int> track_to_det(tracks_.size(), -1);
  std::vector<char> det_used(dets.size(), 0);
  if (!iou.empty()) {
    // sort.py: when every track and detection has at most one candidate above
    // the threshold, take those pairs directly; otherwise solve the assignment.
    std::vector<int> row_count(iou.rows, 0), col_count(iou.cols, 0);
    for (int r = 0; r < iou.rows; ++r) {
      for (int c = 0; c < iou.cols; ++c) {
        if (iou.at(r, c) > options_.iou_threshold) {
          ++row_count[r];
          ++col_count[c];
        }
      }
    }
    const bool unique = *std::max_element(row_count.begin(), row_count.end()) == 1 &&
                        *std::max_element(col_count.begin(), col_count.end()) == 1;
    std::vector<std::pair<int, int>> pairs;
    if (unique) {
      for (int r = 0; r < iou.rows; ++r) {
        for (int c = 0; c < iou.cols; ++c) {
          if (iou.at(r, c) > options_.iou_threshold) pairs.emplace_back(r, c);
        }
      }
    } else {
      CostMatrix cost(iou.rows, iou.cols);
      for (size_t k = 0; k < cost.values.size(); ++k) cost.values[k] = -iou.values[k];
      pairs = SolveLinearAssignment(cost).Pairs();
    }
    for (auto [r, c] : pairs) {
      if (iou.at(r, c) < options_.iou_threshold) continue;
      track_to_det[r] = c;
      det_used[c] = 1;
    }
  }

  for (size_t k = 0; k < tracks_.size(); ++k) {
    SortTrack& tr = tracks_[k];
    tr.matched_previous_frame = track_to_det[k] >= 0;
    if (track_to_det[k] >= 0) {
      const int d = dets[track_to_det[k]];
      tr.core.Match(detections[d], d, t, kalman_);
      ++tr.hit_streak;
    }
  }
  for (size_t c = 0; c < dets.size(); ++c) {
    if (det_used[c]) continue;
    SortTrack tr;
    tr.core = Track::Start(next_id_++, detections[dets[c]], dets[c], t, kalman_);
    tr.hit_streak = 0;  // sort.py counts the first detection as no hit.
    tr.matched_previous_frame = true;
    tracks_.push_back(std::move(tr));
  }

  std::vector<SortTrack> kept;
  for (SortTrack& tr : tracks_) {
    const bool matched = tr.core.detection_index >= 0;
    if (!matched && t - tr.core.last_matched_ms > options_.max_age_ms) {
      out.push_back(tr.core.Snapshot(TrackStatus::kRemoved, t));
      continue;
    }
    TrackStatus status = TrackStatus::kLost;
    if (matched) {
      status = (tr.hit_streak >= options_.min_hits || frame_count_ <= options_.min_hits)
                   ? TrackStatus::kConfirmed
                   : TrackStatus::kTentative;
    }
    out.push_back(tr.core.Snapshot(status, t));
    kept.push_back(std::move(tr));
  }
  tracks_ = std::move(kept);
  return out;
}

void SortTracker::SaveState(StateWriter& out) const {
  out.Section("sort_tracker");
  out.Pod(static_cast<uint64_t>(tracks_.size()));
  for (const auto& t : tracks_) {
    t.core.Save(out);
    out.Pod(t.hit_streak);
    out.Pod(t.matched_previous_frame);
  }
  out.Pod(next_id_);
  out.Pod(frame_count_);
  out.Pod(last_time_ms_);
}

Status SortTracker::LoadState(StateReader& in) {
  in.Section("sort_tracker");
  uint64_t n = 0;
  in.Pod(&n);
  tracks_.clear();
  for (uint64_t i = 0; i < n && in.ok(); ++i) {
    SortTrack t;
    t.core.Load(in);
    in.Pod(&t.hit_streak);
    in.Pod(&t.matched_previous_frame);
    tracks_.push_back(t);
  }
  in.Pod(&next_id_);
  in.Pod(&frame_count_);
  in.Pod(&last_time_ms_);
  return in.status();
}

}  // namespace touchline
