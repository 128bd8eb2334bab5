#include "touchline/pipeline/analyze_options.h"

#include <fmt/format.h>

#include <cmath>
#include <functional>
#include <map>

#include "touchline/util/paths.h"

namespace touchline {

std::string_view ToString(AnalyzeMode mode) {
  return mode == AnalyzeMode::kRealTime ? "realtime" : "postmatch";
}

std::optional<AnalyzeMode> AnalyzeModeFromString(std::string_view name) {
  if (name == "postmatch") return AnalyzeMode::kPostMatch;
  if (name == "realtime") return AnalyzeMode::kRealTime;
  return std::nullopt;
}

void AnalyzeOptions::ApplyModeDefaults() {
  if (model.empty()) model = DefaultDetectorModel();
  if (input_width_px == 0 || input_height_px == 0) {
    input_size_default = true;
    if (mode == AnalyzeMode::kRealTime) {
      input_width_px = 640;
      input_height_px = 352;
    } else {
      input_width_px = 960;
      input_height_px = 544;
    }
  }
  if (detection_hz < 0) detection_hz = 10.0;
  if (line_refine_interval_frames == 0) line_refine_interval_frames = 5;
  // Real time: the landmark model alone. The line search is about a second
  // of both cores' time; in the background thread it still stalls the live
  // frames, because OpenCV runs its parallel loops on a shared worker pool
  // that the thread's lower priority does not reach (bench/RESULTS.md).
  if (auto_calibration_interval_frames == 0)
    auto_calibration_interval_frames = mode == AnalyzeMode::kRealTime ? 25 : 12;
  if (line_search_every_tries == -1) line_search_every_tries = mode == AnalyzeMode::kRealTime ? 0 : 10;
  detector.model_path = model;
  detector.input_width_px = input_width_px;
  detector.input_height_px = input_height_px;
}

Status AnalyzeOptions::Validate() const {
  if (video.empty()) return InvalidArgument("analyze: the input video is required");
  if (out_dir.empty()) return InvalidArgument("analyze: --out is required");
  if (input_width_px < 0 || input_height_px < 0 || input_width_px % 32 || input_height_px % 32) {
    return InvalidArgument(fmt::format("analyze: input size {}x{} must be positive multiples of 32",
                                       input_width_px, input_height_px));
  }
  if (max_frames < 0) return InvalidArgument("analyze: max_frames must be >= 0");
  if (!(checkpoint_every_s >= 0) || !std::isfinite(checkpoint_every_s)) {
    return InvalidArgument("analyze: --checkpoint-every must be a number of seconds >= 0");
  }
  if (resume && mode != AnalyzeMode::kPostMatch) {
    return InvalidArgument(
        "analyze: --resume is for the post-match mode only (real time writes "
        "no checkpoints)");
  }
  if (resume && live) {
    return InvalidArgument("analyze: --resume cannot continue a --live run (its frames are gone)");
  }
  if (team_fit_samples < 5) return InvalidArgument("analyze: team_fit_samples must be >= 5");
  if (team_fit_min_frames < 1) return InvalidArgument("analyze: team_fit_min_frames must be >= 1");
  if (!(max_player_speed_mps > 0))
    return InvalidArgument("analyze: max_player_speed_mps must be > 0");
  if (!(max_ball_speed_mps > 0)) return InvalidArgument("analyze: max_ball_speed_mps must be > 0");
  if (!(max_ball_jump_px > 0)) return InvalidArgument("analyze: max_ball_jump_px must be > 0");
  if (!(ball_max_lost_ms > 0)) return InvalidArgument("analyze: ball_max_lost_ms must be > 0");
  if (!(max_gap_fill_ms >= 0)) return InvalidArgument("analyze: max_gap_fill_ms must be >= 0");
  if (!(link_max_gap_ms >= 0)) return InvalidArgument("analyze: link_max_gap_ms must be >= 0");
  if (!(smoothing_window_ms >= 0))
    return InvalidArgument("analyze: smoothing_window_ms must be >= 0");
  if (!(sprint_speed_mps > 0)) return InvalidArgument("analyze: sprint_speed_mps must be > 0");
  if (!(sprint_min_duration_s >= 0))
    return InvalidArgument("analyze: sprint_min_duration_s must be >= 0");
  if (!(trail_ms >= 0)) return InvalidArgument("analyze: trail_ms must be >= 0");
  if (video_codec.size() != 4)
    return InvalidArgument("analyze: video_codec must be a 4-character FourCC");
  TL_RETURN_IF_ERROR(torso.Validate());
  TL_RETURN_IF_ERROR(team.Validate());
  TL_RETURN_IF_ERROR(voter.Validate());
  TL_RETURN_IF_ERROR(tracker.Validate());
  TL_RETURN_IF_ERROR(camera_motion.Validate());
  TL_RETURN_IF_ERROR(pitch_tracker.Validate());
  TL_RETURN_IF_ERROR(shot_cut.Validate());
  if (pose) {
    if (mode == AnalyzeMode::kRealTime) {
      return InvalidArgument(
          "analyze: --pose runs in post-match mode only (real time has no time budget for it)");
    }
    TL_RETURN_IF_ERROR(pose_stage.Validate());
  }
  if (auto_calibration_interval_frames < 0) {
    return InvalidArgument(
        "analyze: auto_calibration_interval_frames must be >= 1 (0: the mode's default)");
  }
  if (auto_calibration_max_interval_frames < 1) {
    return InvalidArgument("analyze: auto_calibration_max_interval_frames must be >= 1");
  }
  if (line_search_every_tries < -1) {
    return InvalidArgument(
        "analyze: line_search_every_tries must be >= 0 (0: never; -1: the mode's default)");
  }
  TL_RETURN_IF_ERROR(line_calibration.Validate());
  // Negative detection_hz and line_refine_interval_frames 0 mean the mode's
  // default (ApplyModeDefaults).
  if (!std::isfinite(detection_hz))
    return InvalidArgument("analyze: detection_hz must be a finite number >= 0");
  if (line_refine_interval_frames < 0)
    return InvalidArgument("analyze: line_refine_interval_frames must be >= 1");
  TL_RETURN_IF_ERROR(carry.Validate());
  if (live && mode != AnalyzeMode::kRealTime) {
    return InvalidArgument(
        "analyze: --live (read the video at its own frame rate) needs --mode realtime");
  }
  return OkStatus();
}

namespace {

using Setter = std::function<Status(const Json&, const std::string& where)>;

Setter Number(double* out) {
  return [out](const Json& v, const std::string& where) -> Status {
    if (!v.is_number()) return InvalidArgument(where + ": expected a number");
    *out = v.get<double>();
    return OkStatus();
  };
}
Setter Integer(int* out) {
  return [out](const Json& v, const std::string& where) -> Status {
    if (!v.is_number_integer()) return InvalidArgument(where + ": expected an integer");
    *out = v.get<int>();
    return OkStatus();
  };
}
Setter Integer64(long long* out) {
  return [out](const Json& v, const std::string& where) -> Status {
    if (!v.is_number_integer()) return InvalidArgument(where + ": expected an integer");
    *out = v.get<long long>();
    return OkStatus();
  };
}
Setter Boolean(bool* out) {
  return [out](const Json& v, const std::string& where) -> Status {
    if (!v.is_boolean()) return InvalidArgument(where + ": expected true or false");
    *out = v.get<bool>();
    return OkStatus();
  };
}
Setter Text(std::string* out) {
  return [out](const Json& v, const std::string& where) -> Status {
    if (!v.is_string()) return InvalidArgument(where + ": expected a string");
    *out = v.get<std::string>();
    return OkStatus();
  };
}
Setter Float(float* out) {
  return [out](const Json& v, const std::string& where) -> Status {
    if (!v.is_number()) return InvalidArgument(where + ": expected a number");
    *out = v.get<float>();
    return OkStatus();
  };
}

Status ApplyObject(const Json& object, const std::string& where,
                   const std::map<std::string, Setter>& setters) {
  if (!object.is_object()) return InvalidArgument(where + ": expected a JSON object");
  for (const auto& [key, value] : object.items()) {
    const auto it = setters.find(key);
    if (it == setters.end()) {
      std::string known;
      for (const auto& [k, s] : setters) known += (known.empty() ? "" : ", ") + k;
      return InvalidArgument(fmt::format("{}: unknown key '{}' (known: {})", where, key, known));
    }
    TL_RETURN_IF_ERROR(it->second(value, where + "." + key));
  }
  return OkStatus();
}

}  // namespace

Status ApplyAnalyzeConfig(const Json& config, std::string_view source, AnalyzeOptions* o) {
  const std::string root = std::string(source);
  std::map<std::string, Setter> detector = {
      {"confidence_threshold", Float(&o->detector.confidence_threshold)},
      {"threads", Integer(&o->detector.threads)},
      {"pitch_mask", Boolean(&o->detector.pitch_mask.enabled)},
  };
  std::map<std::string, Setter> team = {
      {"grass_distance", Number(&o->torso.grass_distance)},
      {"outlier_sigma", Number(&o->team.outlier_sigma)},
      {"min_member_distance", Number(&o->team.min_member_distance)},
      {"max_member_distance", Number(&o->team.max_member_distance)},
      {"goalkeeper_depth_m", Number(&o->team.goalkeeper_depth_m)},
      {"fit_samples", Integer(&o->team_fit_samples)},
      {"initial_clusters", Integer(&o->team.initial_clusters)},
      {"merge_distance", Number(&o->team.merge_distance)},
      {"lightness_weight", Number(&o->team.lightness_weight)},
      {"vote_min_weight", Number(&o->voter.min_weight)},
      {"vote_switch_ratio", Number(&o->voter.switch_ratio)},
  };
  std::map<std::string, Setter> tracker = {
      {"kind",
       [o](const Json& v, const std::string& where) -> Status {
         if (!v.is_string()) return InvalidArgument(where + ": expected \"sort\" or \"bytetrack\"");
         auto kind = TrackerKindFromString(v.get<std::string>());
         if (!kind)
           return InvalidArgument(where + ": expected \"sort\" or \"bytetrack\", got '" +
                                  v.get<std::string>() + "'");
         o->tracker.kind = *kind;
         return OkStatus();
       }},
      {"max_lost_ms", Number(&o->tracker.bytetrack.max_lost_ms)},
      {"high_score_threshold", Number(&o->tracker.bytetrack.high_score_threshold)},
      {"new_track_threshold", Number(&o->tracker.bytetrack.new_track_threshold)},
  };
  std::map<std::string, Setter> shot_cut = {
      {"high_threshold", Number(&o->shot_cut.high_threshold)},
      {"low_threshold", Number(&o->shot_cut.low_threshold)},
      {"min_shot_frames", Integer(&o->shot_cut.min_shot_frames)},
  };
  std::map<std::string, Setter> pitch = {
      {"refine_with_lines", Boolean(&o->pitch_tracker.refine_with_lines)},
      {"refill_fraction", Number(&o->pitch_tracker.refill_fraction)},
      {"min_valid_alignment", Number(&o->pitch_tracker.min_valid_alignment)},
      {"alignment_band_px", Number(&o->pitch_tracker.alignment_band_px)},
  };
  std::map<std::string, Setter> line_calibration = {
      {"min_precision", Number(&o->line_calibration.min_precision)},
      {"min_recall", Number(&o->line_calibration.min_recall)},
      {"band_px", Number(&o->line_calibration.band_px)},
      {"working_width_px", Integer(&o->line_calibration.working_width_px)},
      {"min_fov_deg", Number(&o->line_calibration.min_fov_deg)},
      {"max_fov_deg", Number(&o->line_calibration.max_fov_deg)},
      {"grid_prefilter_keep", Integer(&o->line_calibration.grid_prefilter_keep)},
  };
  auto window = [](std::optional<std::pair<double, double>>* out) -> Setter {
    return [out](const Json& v, const std::string& where) -> Status {
      if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number()) {
        return InvalidArgument(where + ": expected [start_s, end_s]");
      }
      *out = std::pair{v[0].get<double>(), v[1].get<double>()};
      return OkStatus();
    };
  };
  std::map<std::string, Setter> camera_motion = {
      {"max_corners", Integer(&o->camera_motion.max_corners)},
      {"max_width_px", Integer(&o->camera_motion.max_width_px)},
      {"refill_fraction", Number(&o->camera_motion.refill_fraction)},
  };
  std::map<std::string, Setter> carry = {
      {"max_width_px", Integer(&o->carry.max_width_px)},
      {"points_per_box", Integer(&o->carry.points_per_box)},
  };
  std::map<std::string, Setter> pose = {
      {"model", Text(&o->pose_stage.pose.model_path)},
      {"flip_test", Boolean(&o->pose_stage.pose.flip_test)},
      {"min_box_height_px", Number(&o->pose_stage.pose.min_box_height_px)},
      {"reliable_min_height_px", Number(&o->pose_stage.pose.reliable_min_height_px)},
      {"box_padding", Number(&o->pose_stage.pose.box_padding)},
      {"include_referees", Boolean(&o->pose_stage.include_referees)},
      {"smoothing_min_cutoff_hz", Number(&o->pose_stage.smoothing.min_cutoff_hz)},
      {"smoothing_beta", Number(&o->pose_stage.smoothing.beta)},
      {"min_keypoint_score", Number(&o->pose_stage.biomechanics.angles.min_keypoint_score)},
      {"fatigue_early_s", window(&o->pose_stage.biomechanics.fatigue.early_s)},
      {"fatigue_late_s", window(&o->pose_stage.biomechanics.fatigue.late_s)},
  };
  auto group = [&](std::map<std::string, Setter>* setters) -> Setter {
    return [setters](const Json& v, const std::string& where) {
      return ApplyObject(v, where, *setters);
    };
  };
  std::map<std::string, Setter> top = {
      {"mode",
       [o](const Json& v, const std::string& where) -> Status {
         if (!v.is_string())
           return InvalidArgument(where + ": expected \"postmatch\" or \"realtime\"");
         auto mode = AnalyzeModeFromString(v.get<std::string>());
         if (!mode)
           return InvalidArgument(where + ": expected \"postmatch\" or \"realtime\", got '" +
                                  v.get<std::string>() + "'");
         o->mode = *mode;
         return OkStatus();
       }},
      {"model", Text(&o->model)},
      {"calibration", Text(&o->calibration)},
      {"auto_calibration", Boolean(&o->auto_calibration)},
      {"auto_calibration_interval_frames", Integer(&o->auto_calibration_interval_frames)},
      {"auto_calibration_max_interval_frames",
       Integer(&o->auto_calibration_max_interval_frames)},
      {"line_search_every_tries", Integer(&o->line_search_every_tries)},
      {"detections", Text(&o->detections)},
      {"input_width_px", Integer(&o->input_width_px)},
      {"input_height_px", Integer(&o->input_height_px)},
      {"max_frames", Integer64(&o->max_frames)},
      {"detection_hz", Number(&o->detection_hz)},
      {"line_refine_interval_frames", Integer(&o->line_refine_interval_frames)},
      {"live", Boolean(&o->live)},
      {"threads", Boolean(&o->threads)},
      {"write_videos", Boolean(&o->write_videos)},
      {"video_codec", Text(&o->video_codec)},
      {"max_player_speed_mps", Number(&o->max_player_speed_mps)},
      {"max_ball_speed_mps", Number(&o->max_ball_speed_mps)},
      {"max_ball_jump_px", Number(&o->max_ball_jump_px)},
      {"ball_max_lost_ms", Number(&o->ball_max_lost_ms)},
      {"ball_tracker",
       [o](const Json& v, const std::string& where) -> Status {
         auto kind = v.is_string() ? BallTrackerKindFromString(v.get<std::string>()) : std::nullopt;
         if (!kind) return InvalidArgument(where + ": expected \"kalman\" or \"greedy\"");
         o->ball_tracker = *kind;
         return OkStatus();
       }},
      {"ball_window", Boolean(&o->ball_window)},
      {"max_gap_fill_ms", Number(&o->max_gap_fill_ms)},
      {"link_max_gap_ms", Number(&o->link_max_gap_ms)},
      {"smoothing_window_ms", Number(&o->smoothing_window_ms)},
      {"sprint_speed_mps", Number(&o->sprint_speed_mps)},
      {"sprint_min_duration_s", Number(&o->sprint_min_duration_s)},
      {"trail_ms", Number(&o->trail_ms)},
      {"pose", Boolean(&o->pose)},
      {"pose_options", group(&pose)},
      {"detector", group(&detector)},
      {"team", group(&team)},
      {"tracker", group(&tracker)},
      {"shot_cut", group(&shot_cut)},
      {"pitch_tracker", group(&pitch)},
      {"line_calibration", group(&line_calibration)},
      {"camera_motion", group(&camera_motion)},
      {"carry", group(&carry)},
  };
  return ApplyObject(config, root, top);
}

Status LoadAnalyzeConfig(const std::string& path, AnalyzeOptions* options) {
  TL_ASSIGN_OR_RETURN(Json config, ReadJsonFile(path));
  return ApplyAnalyzeConfig(config, path, options);
}

}  // namespace touchline
