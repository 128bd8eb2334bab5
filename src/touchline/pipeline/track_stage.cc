#include "touchline/pipeline/track_stage.h"

#include <cmath>

namespace touchline {

Status TrackStageOptions::Validate() const {
  TL_RETURN_IF_ERROR(tracker.Validate());
  TL_RETURN_IF_ERROR(camera_motion.Validate());
  if (!(max_player_speed_mps > 0))
    return InvalidArgument("analyze: max_player_speed_mps must be > 0");
  if (!(speed_smoothing_ms >= 0))
    return InvalidArgument("analyze: smoothing_window_ms must be >= 0");
  return OkStatus();
}

Result<std::unique_ptr<TrackStage>> TrackStage::Create(const TrackStageOptions& options) {
  TL_RETURN_IF_ERROR(options.Validate());
  std::unique_ptr<TrackStage> stage(new TrackStage(options));
  TL_ASSIGN_OR_RETURN(stage->tracker_, Tracker::Create(options.tracker));
  return stage;
}

Status TrackStage::WarmUp(cv::Size frame_size) const {
  if (frame_size.width < 64 || frame_size.height < 64) return OkStatus();
  const cv::Mat a = WarmUpGray(frame_size), b = WarmUpGray(frame_size, 2);
  CameraMotionTracker motion(options_.camera_motion);
  for (const cv::Mat* frame : {&a, &b}) {
    auto estimate = motion.Process(*frame, {});
    if (!estimate) return std::unexpected(estimate.error());
  }
  return OkStatus();
}

void TrackStage::OnCut() {
  tracker_->Reset();
  motion_.Reset();
  speeds_.clear();
}

Status TrackStage::Process(FrameWork& work) {
  const Frame& frame = work.frame;
  if (work.camera_motion) {
    // Given by the calibrate stage (the pitch tracker's flow). The own
    // estimator forgets its frame: after a stretch of given motion it starts
    // again from the next frame it sees (one frame without compensation).
    motion_.Reset();
  } else {
    // The grey frame is shared with the carry stage (made once per frame).
    auto m = motion_.Process(work.Gray(), work.PeopleBoxes());
    if (m && m->valid) work.camera_motion = m->image_from_previous;
  }
  TL_ASSIGN_OR_RETURN(auto states,
                      tracker_->Update(work.people, frame.time_ms, work.camera_motion));
  work.rows.clear();
  work.row_person.clear();
  work.removed_tracks.clear();
  for (const auto& s : states) {
    if (s.status == TrackStatus::kRemoved) {
      work.removed_tracks.push_back(s.id);
      speeds_.erase(s.id);
      continue;
    }
    if (s.status != TrackStatus::kConfirmed || s.detection_index < 0) continue;
    TrackingRow row;
    row.frame = frame.index;
    row.time_ms = frame.time_ms;
    row.track_id = s.id;
    row.box = work.people[static_cast<size_t>(s.detection_index)].box;
    row.foot_px = row.box.FootPoint();
    row.confidence = s.score;
    if (work.homography) {
      if (auto p = ProjectToPitch(*work.homography, {row.foot_px.x, row.foot_px.y});
          p && work.region && Contains(*work.region, *p)) {
        const cv::Point2d now(p->x, p->y);
        Speed& t = speeds_[s.id];
        bool accept = true;
        if (t.last_m && frame.time_ms > t.last_ms) {
          const double dt_s = (frame.time_ms - t.last_ms) / 1000.0;
          const double v = cv::norm(now - *t.last_m) / dt_s;
          if (v > options_.max_player_speed_mps && dt_s < 1.0) {
            // A jump no player can make: an identity switch or a bad foot
            // point. Keep the box, drop the position for this frame.
            accept = false;
            row.confidence *= 0.5;
          } else {
            const double alpha =
                1.0 - std::exp(-dt_s * 1000.0 / std::max(options_.speed_smoothing_ms, 1.0));
            t.speed_mps = t.speed_mps ? *t.speed_mps + alpha * (v - *t.speed_mps) : v;
          }
        }
        if (accept) {
          row.x_m = now.x;
          row.y_m = now.y;
          row.speed_mps = t.speed_mps;
          t.last_m = now;
          t.last_ms = frame.time_ms;
        }
      }
    }
    work.rows.push_back(std::move(row));
    work.row_person.push_back(s.detection_index);
  }
  return OkStatus();
}

void TrackStage::SaveState(StateWriter& out) const {
  out.Section("track");
  tracker_->SaveState(out);
  motion_.SaveState(out);
  out.PodMap(speeds_);
}

Status TrackStage::LoadState(StateReader& in) {
  in.Section("track");
  TL_RETURN_IF_ERROR(tracker_->LoadState(in));
  TL_RETURN_IF_ERROR(motion_.LoadState(in));
  in.PodMap(&speeds_);
  return in.status();
}

}  // namespace touchline
