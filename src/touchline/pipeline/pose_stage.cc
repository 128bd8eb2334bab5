#include "touchline/pipeline/pose_stage.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>

#include "touchline/io/tracking_outputs.h"
#include "touchline/pose/pose_table.h"
#include "touchline/util/file.h"
#include "touchline/util/log.h"
#include "touchline/video/frame_source.h"

namespace touchline {

Status PoseStageOptions::Validate() const {
  TL_RETURN_IF_ERROR(pose.Validate());
  TL_RETURN_IF_ERROR(smoothing.Validate());
  return biomechanics.Validate();
}

Result<PoseStageResult> RunPoseStage(const std::string& video, const std::filesystem::path& dir,
                                     const PoseStageOptions& o, const StopFlag* stop,
                                     RunOutcome* outcome) {
  TL_RETURN_IF_ERROR(o.Validate());
  TL_ASSIGN_OR_RETURN(auto estimator, PoseEstimator::Create(o.pose));
  PoseStageResult result;
  result.model_path = estimator->Options().model_path;
  FrameSourceOptions source_options;
  source_options.uri = video;
  source_options.log_warnings = false;  // The first pass has reported them.
  TL_ASSIGN_OR_RETURN(auto source, FrameSource::Create(source_options));
  TL_ASSIGN_OR_RETURN(auto reader,
                      TrackingStreamReader::Open(dir / "frames.csv", dir / "tracks.csv"));
  std::vector<TrackingRow> all_rows;
  std::map<frame_index_t, Homography> homographies;
  std::map<track_id_t, std::vector<PoseKeypoints>> by_track;
  Progress progress("pose", 0);
  while (true) {
    TL_ASSIGN_OR_RETURN(auto next, reader.Next());
    if (!next) break;
    RunOutcome ignored;
    if (CheckStop(stop, "pose", next->first.frame, outcome ? outcome : &ignored)) break;
    const auto& [record, rows] = *next;
    // frames.csv lists the frames the first pass processed; a second decode
    // of the same file gives the same frames, but they are matched by index
    // so that a mismatch is an error, never poses taken from the wrong frame.
    std::optional<Frame> frame;
    while (true) {
      TL_ASSIGN_OR_RETURN(frame, source->Next());
      if (!frame || frame->index >= record.frame) break;
    }
    if (!frame)
      return IoError(fmt::format("'{}' ended before frame {} of tracks.csv", video, record.frame));
    if (frame->index != record.frame) {
      return IoError(fmt::format("'{}': decoding again gave frame {} where frames.csv has frame {}",
                                 video, frame->index, record.frame));
    }
    ++result.frames;
    if (record.image_from_pitch) {
      if (auto h = Homography::FromImageFromPitch(*record.image_from_pitch))
        homographies[record.frame] = *h;
    }
    std::vector<Box> boxes;
    std::vector<const TrackingRow*> people;
    for (const auto& r : rows) {
      all_rows.push_back(r);
      if (r.role == Role::kBall || !r.visible || r.box.h_px <= 0) continue;
      if (r.role == Role::kReferee && !o.include_referees) continue;
      boxes.push_back(r.box);
      people.push_back(&r);
    }
    if (boxes.empty()) continue;
    ++result.frames_with_people;
    const double t0 = MonotonicSeconds();
    TL_ASSIGN_OR_RETURN(auto poses, estimator->Estimate(frame->image, boxes));
    result.estimate_ms += 1000 * (MonotonicSeconds() - t0);
    for (size_t i = 0; i < poses.size(); ++i) {
      if (!poses[i]) {
        ++result.skipped_small;
        continue;
      }
      PoseKeypoints p = *poses[i];
      p.frame = record.frame;
      p.time_ms = record.time_ms;
      p.track_id = people[i]->track_id;
      ++result.persons;
      if (p.reliable) ++result.reliable;
      by_track[p.track_id].push_back(p);
    }
    progress.Update(result.frames);
  }
  progress.Finish();
  for (auto& [id, poses] : by_track) {
    std::sort(poses.begin(), poses.end(),
              [](const auto& a, const auto& b) { return a.time_ms < b.time_ms; });
    TL_RETURN_IF_ERROR(SmoothPoseTrack(poses, o.smoothing));
    result.poses.insert(result.poses.end(), poses.begin(), poses.end());
  }
  by_track.clear();
  std::sort(result.poses.begin(), result.poses.end(),
            [](const PoseKeypoints& a, const PoseKeypoints& b) {
              return std::tie(a.frame, a.track_id) < std::tie(b.frame, b.track_id);
            });
  for (size_t i = 0; i < result.poses.size(); ++i)
    result.by_frame[result.poses[i].frame].push_back(i);

  std::string pose_text = FormatPoseCsvHeader();
  for (const auto& p : result.poses) pose_text += FormatPoseCsvRow(p);
  TL_RETURN_IF_ERROR(WriteFileAtomic(dir / "pose.csv", pose_text));

  TL_ASSIGN_OR_RETURN(result.biomechanics,
                      AnalyzeBiomechanics(result.poses, all_rows, homographies, o.biomechanics));
  std::string bio_text = FormatBiomechanicsCsvHeader();
  for (const auto& s : result.biomechanics.samples) bio_text += FormatBiomechanicsCsvRow(s);
  TL_RETURN_IF_ERROR(WriteFileAtomic(dir / "biomechanics.csv", bio_text));
  // summary.json needs the players and kicks, not the samples (as large as
  // the poses themselves).
  result.biomechanics.samples.clear();
  result.biomechanics.samples.shrink_to_fit();
  LogInfo("pose: {} poses ({} reliable) on {} frames, {:.1f} ms per person; {} kicks",
          result.persons, result.reliable, result.frames_with_people,
          result.persons > 0 ? result.estimate_ms / result.persons : 0.0,
          result.biomechanics.kicks.size());
  return result;
}

OrderedJson PoseSummaryJson(const PoseStageResult& r) {
  OrderedJson j;
  j["model"] = r.model_path;
  j["poses"] = r.persons;
  j["reliable_poses"] = r.reliable;
  j["skipped_too_small"] = r.skipped_small;
  j["frames_with_people"] = r.frames_with_people;
  j["ms_per_person"] = r.persons > 0 ? JsonOrNull(r.estimate_ms / r.persons) : Json();
  j["ms_per_frame"] = r.frames > 0 ? JsonOrNull(r.estimate_ms / r.frames) : Json();
  OrderedJson players = OrderedJson::array();
  for (const auto& p : r.biomechanics.players) {
    OrderedJson pj;
    pj["track_id"] = p.track_id;
    pj["role"] = std::string(ToString(p.role));
    pj["team"] = p.team.empty() ? Json() : Json(p.team);
    pj["poses"] = p.samples;
    pj["reliable_poses"] = p.reliable_samples;
    pj["trunk_lean_deg"] = JsonOrNull(p.trunk_lean_deg);
    pj["knee_flexion_deg"] = JsonOrNull(p.knee_flexion_deg);
    pj["arm_swing_amplitude_deg"] = JsonOrNull(p.arm_swing_amplitude_deg);
    pj["stride_frequency_hz"] = JsonOrNull(p.stride_frequency_hz);
    if (p.fatigue) {
      pj["fatigue_index"] = {{"value", p.fatigue->value},
                             {"standard_error", p.fatigue->standard_error},
                             {"early_trunk_lean_deg", p.fatigue->early_trunk_lean_deg},
                             {"late_trunk_lean_deg", p.fatigue->late_trunk_lean_deg},
                             {"early_seconds", p.fatigue->early_seconds},
                             {"late_seconds", p.fatigue->late_seconds}};
    } else {
      pj["fatigue_index"] = {{"value", nullptr}, {"note", p.fatigue_note}};
    }
    players.push_back(pj);
  }
  j["players"] = players;
  OrderedJson kicks = OrderedJson::array();
  for (const auto& k : r.biomechanics.kicks) {
    OrderedJson kj;
    kj["frame"] = k.frame;
    kj["time_ms"] = k.time_ms;
    kj["track_id"] = k.track_id;
    kj["kicking_leg"] = k.kicking_leg;
    kj["ball_speed_before_mps"] = JsonOrNull(k.ball_speed_before_mps);
    kj["ball_speed_after_mps"] = JsonOrNull(k.ball_speed_after_mps);
    kj["plant_foot_distance_m"] = JsonOrNull(k.plant_foot_distance_m);
    kj["plant_foot_distance_body_heights"] = JsonOrNull(k.plant_foot_distance_body_heights);
    kj["knee_flexion_deg"] = JsonOrNull(k.knee_flexion_deg);
    kj["knee_velocity_dps"] = JsonOrNull(k.knee_velocity_dps);
    kj["approach_angle_deg"] = JsonOrNull(k.approach_angle_deg);
    kj["towards_goal"] = k.towards_goal;
    if (k.goalkeeper) {
      kj["goalkeeper"] = {{"track_id", k.goalkeeper->track_id},
                          {"poses", k.goalkeeper->frames},
                          {"knee_flexion_deg", JsonOrNull(k.goalkeeper->knee_flexion_deg)},
                          {"hand_height", JsonOrNull(k.goalkeeper->hand_height)}};
    } else {
      kj["goalkeeper"] = nullptr;
    }
    kicks.push_back(kj);
  }
  j["kicks"] = kicks;
  return j;
}

}  // namespace touchline
