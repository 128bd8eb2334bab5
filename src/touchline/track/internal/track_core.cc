#include "touchline/track/internal/track_core.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace touchline::track_internal {

Track Track::Start(track_id_t id, const Detection& d, int index, time_ms_t t, const KalmanFilterOptions& o) {
  Track tr;
  tr.id = id;
  tr.kf = KalmanInitiate(d.box, o);
  tr.state_time_ms = t;
  tr.first_seen_ms = t;
  tr.last_matched_ms = t;
  tr.score = d.score;
  tr.hits = 1;
  tr.class_id = d.class_id;
  tr.role_votes[static_cast<int>(d.role)] += 1;
  tr.detection_index = index;
  return tr;
}

void Track::PredictTo(time_ms_t t, const KalmanFilterOptions& o) {
  if (t > state_time_ms) KalmanPredict(kf, t - state_time_ms, o);
  state_time_ms = t;
}

void Track::Match(const Detection& d, int index, time_ms_t t, const KalmanFilterOptions& o) {
  PredictTo(t, o);
  KalmanUpdate(kf, d.box, o);
  last_matched_ms = t;
  score = d.score;
  hits += 1;
  class_id = d.class_id;
  role_votes[static_cast<int>(d.role)] += 1;
  detection_index = index;
}

Role Track::MajorityRole() const {
  int best = static_cast<int>(Role::kUnknown);
  for (int r = 0; r < kNumRoles; ++r) {
    if (role_votes[r] > role_votes[best]) best = r;
  }
  return static_cast<Role>(best);
}

TrackState Track::Snapshot(TrackStatus status, time_ms_t now) const {
  TrackState s;
  s.id = id;
  s.box = kf.ToBox();
  s.score = score;
  s.status = status;
  s.role = MajorityRole();
  s.class_id = class_id;
  s.first_seen_ms = first_seen_ms;
  s.last_matched_ms = last_matched_ms;
  s.age_ms = now - first_seen_ms;
  s.hits = hits;
  s.velocity_pxps = {kf.mean[4], kf.mean[5]};
  s.detection_index = detection_index;
  return s;
}

Result<std::vector<int>> UsableDetections(const std::vector<Detection>& detections) {
  std::vector<int> usable;
  for (size_t i = 0; i < detections.size(); ++i) {
    const Detection& d = detections[i];
    const Box& b = d.box;
    if (!std::isfinite(b.x_px) || !std::isfinite(b.y_px) || !std::isfinite(b.w_px) || !std::isfinite(b.h_px) ||
        !std::isfinite(d.score)) {
      return InvalidArgument(fmt::format("detection {}: non-finite box or score", i));
    }
    if (static_cast<int>(d.role) < 0 || static_cast<int>(d.role) >= kNumRoles) {
      return InvalidArgument(fmt::format("detection {}: invalid role", i));
    }
    if (b.w_px > 0 && b.h_px > 0) usable.push_back(static_cast<int>(i));
  }
  return usable;
}

Status CheckTime(time_ms_t t, const std::optional<time_ms_t>& previous) {
  if (!std::isfinite(t)) return InvalidArgument(fmt::format("frame time {} ms is not finite", t));
  if (previous && !(t > *previous)) {
    return InvalidArgument(
        fmt::format("frame time {} ms is not after the previous frame's {} ms; timestamps must increase", t,
                    *previous));
  }
  return OkStatus();
}

CostMatrix IouMatrix(const std::vector<Box>& tracks, const std::vector<Box>& detections) {
  CostMatrix m(static_cast<int>(tracks.size()), static_cast<int>(detections.size()));
  for (int i = 0; i < m.rows; ++i) {
    for (int j = 0; j < m.cols; ++j) m.at(i, j) = IoU(tracks[i], detections[j]);
  }
  return m;
}

void ApplyMotion(Track& track, const cv::Matx23d& image_from_previous) {
  KalmanApplyAffine(track.kf, image_from_previous);
}

void Track::Save(StateWriter& out) const {
  out.Pod(id);
  out.Pod(kf.mean.val);
  out.Pod(kf.covariance);
  out.Pod(state_time_ms);
  out.Pod(first_seen_ms);
  out.Pod(last_matched_ms);
  out.Pod(score);
  out.Pod(hits);
  out.Pod(class_id);
  out.Pod(role_votes);
  out.Pod(detection_index);
}

void Track::Load(StateReader& in) {
  in.Pod(&id);
  in.Pod(&kf.mean.val);
  in.Pod(&kf.covariance);
  in.Pod(&state_time_ms);
  in.Pod(&first_seen_ms);
  in.Pod(&last_matched_ms);
  in.Pod(&score);
  in.Pod(&hits);
  in.Pod(&class_id);
  in.Pod(&role_votes);
  in.Pod(&detection_index);
}

}  // namespace touchline::track_internal
