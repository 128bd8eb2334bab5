#include "touchline/pipeline/analyze.h"

#include <fmt/format.h>

#include <array>
#include <cmath>

#include "touchline/io/tracking_outputs.h"
#include "touchline/pipeline/ball_stage.h"
#include "touchline/pipeline/calibrate_stage.h"
#include "touchline/pipeline/carry_stage.h"
#include "touchline/pipeline/checkpoint.h"
#include "touchline/pipeline/cut_stage.h"
#include "touchline/pipeline/decode_stage.h"
#include "touchline/pipeline/detect_stage.h"
#include "touchline/pipeline/event_stage.h"
#include "touchline/pipeline/frame_policy.h"
#include "touchline/pipeline/online_pass.h"
#include "touchline/pipeline/player_stats.h"
#include "touchline/pipeline/pose_stage.h"
#include "touchline/pipeline/post_process.h"
#include "touchline/pipeline/render_stage.h"
#include "touchline/pipeline/run_folder.h"
#include "touchline/pipeline/team_stage.h"
#include "touchline/pipeline/track_stage.h"
#include "touchline/pipeline/write_stage.h"
#include "touchline/team/team_classifier.h"
#include "touchline/team/torso_color.h"
#include "touchline/track/ball_tracker.h"
#include "touchline/util/file.h"
#include "touchline/util/log.h"
#include "touchline/video/frame_source.h"

namespace touchline {
namespace {

OrderedJson TeamsJson(const std::optional<TeamModel>& model,
                      const std::map<track_id_t, PlayerStats>& players) {
  OrderedJson teams = OrderedJson::object();
  std::array<int, 2> players_n{0, 0}, keepers_n{0, 0};
  int referees = 0, unknown = 0;
  for (const auto& [id, p] : players) {
    const auto t = TeamIndexFromLetter(p.team);
    if (p.role == Role::kReferee) {
      ++referees;
    } else if (t && p.role == Role::kGoalkeeper) {
      ++keepers_n[*t];
    } else if (t) {
      ++players_n[*t];
    } else {
      ++unknown;
    }
  }
  for (int t = 0; t < 2; ++t) {
    OrderedJson team;
    if (model) {
      const cv::Scalar bgr = LabToBgr(model->team_lab[t]);
      team["color_bgr"] = {static_cast<int>(bgr[0]), static_cast<int>(bgr[1]),
                           static_cast<int>(bgr[2])};
      team["color_lab"] = {model->team_lab[t].l, model->team_lab[t].a, model->team_lab[t].b};
    } else {
      team["color_bgr"] = nullptr;
      team["color_lab"] = nullptr;
    }
    team["player_tracks"] = players_n[t];
    team["goalkeeper_tracks"] = keepers_n[t];
    teams[t == 0 ? "A" : "B"] = team;
  }
  teams["referee_tracks"] = referees;
  teams["unassigned_tracks"] = unknown;
  if (model && model->referee_lab) {
    teams["referee_color_lab"] = {model->referee_lab->l, model->referee_lab->a,
                                  model->referee_lab->b};
  }
  return teams;
}

// Every stage's options from the analyze options (the config file keys of
// doc/formats.md stay where they were).
FramePolicyOptions PolicyOptions(const AnalyzeOptions& o, bool has_given) {
  FramePolicyOptions p;
  p.detection_hz = o.detection_hz;
  p.line_refine_interval_frames = o.line_refine_interval_frames;
  p.auto_calibration = o.auto_calibration;
  p.auto_calibration_interval_frames = o.auto_calibration_interval_frames;
  p.auto_calibration_max_interval_frames = o.auto_calibration_max_interval_frames;
  p.line_search_every_tries = o.line_search_every_tries;
  p.has_given_calibration = has_given;
  return p;
}

TrackStageOptions TrackOptions(const AnalyzeOptions& o) {
  TrackStageOptions t;
  t.tracker = o.tracker;
  t.camera_motion = o.camera_motion;
  t.max_player_speed_mps = o.max_player_speed_mps;
  t.speed_smoothing_ms = o.smoothing_window_ms;
  return t;
}

TeamStageOptions TeamOptions(const AnalyzeOptions& o, const PitchModel& pitch) {
  TeamStageOptions t;
  t.torso = o.torso;
  t.team = o.team;
  t.voter = o.voter;
  t.fit_samples = o.team_fit_samples;
  t.fit_min_frames = o.team_fit_min_frames;
  t.pitch_length_m = pitch.length_m();
  t.pitch_width_m = pitch.width_m();
  return t;
}

BallStageOptions BallOptions(const AnalyzeOptions& o) {
  BallStageOptions b;
  b.tracker.kind = o.ball_tracker;
  b.tracker.greedy.max_speed_mps = o.max_ball_speed_mps;
  b.tracker.greedy.max_jump_px = o.max_ball_jump_px;
  b.tracker.greedy.max_lost_ms = o.ball_max_lost_ms;
  b.tracker.kalman.max_speed_mps = o.max_ball_speed_mps;
  // The window is a post-match feature: real time keeps its latency budget.
  b.window = o.ball_window && o.detections.empty() && o.mode == AnalyzeMode::kPostMatch;
  return b;
}

StatsOptions Stats(const AnalyzeOptions& o) {
  StatsOptions s;
  s.sprint_speed_mps = o.sprint_speed_mps;
  s.sprint_min_duration_s = o.sprint_min_duration_s;
  return s;
}

RenderStageOptions RenderOptions(const AnalyzeOptions& o) {
  RenderStageOptions r;
  r.video_codec = o.video_codec;
  r.trail_ms = o.trail_ms;
  return r;
}

// The options and inputs that shape the rows of pass one, as a flat object
// (a checkpoint keeps it; a resumed run must match it key by key). The
// post-match passes and the videos run after the checkpoint in any case,
// so their options may change on --resume.
OrderedJson RowShapingJson(const AnalyzeOptions& o) {
  OrderedJson j;
  j["video"] = InputFingerprint(o.video);
  j["mode"] = std::string(ToString(o.mode));
  j["model"] = InputFingerprint(o.model);
  const std::filesystem::path card =
      std::filesystem::path(o.model).replace_extension("").string() + ".card.json";
  std::error_code ec;
  j["model_card"] = std::filesystem::exists(card, ec) ? InputFingerprint(card.string()) : nullptr;
  // The default size is fitted to the frame later (FitInputToFrame): the
  // video's fingerprint decides it.
  j["input_size_px"] =
      o.input_size_default ? Json("default") : Json::array({o.input_width_px, o.input_height_px});
  j["detections"] = InputFingerprint(o.detections);
  j["calibration"] = InputFingerprint(o.calibration);
  j["config"] = InputFingerprint(o.config_file);
  j["auto_calibration"] = o.auto_calibration;
  j["auto_calibration_interval_frames"] = o.auto_calibration_interval_frames;
  j["auto_calibration_max_interval_frames"] = o.auto_calibration_max_interval_frames;
  j["line_search_every_tries"] = o.line_search_every_tries;
  j["max_frames"] = o.max_frames;
  j["detection_hz"] = o.detection_hz;
  j["line_refine_interval_frames"] = o.line_refine_interval_frames;
  j["tracker"] = std::string(ToString(o.tracker.kind));
  j["max_player_speed_mps"] = o.max_player_speed_mps;
  j["max_ball_speed_mps"] = o.max_ball_speed_mps;
  j["max_ball_jump_px"] = o.max_ball_jump_px;
  j["ball_max_lost_ms"] = o.ball_max_lost_ms;
  j["ball_tracker"] = std::string(ToString(o.ball_tracker));
  j["ball_window"] = o.ball_window;
  j["smoothing_window_ms"] = o.smoothing_window_ms;
  j["team_fit_samples"] = o.team_fit_samples;
  j["team_fit_min_frames"] = o.team_fit_min_frames;
  return j;
}

// Where a resumed run continues: the folder holding the earlier run's row
// files and checkpoint (its staging folder after a kill, or --out after a
// run that ended failed or interrupted), and the checkpoint.
struct ResumePoint {
  std::filesystem::path dir;
  bool in_staging = true;
  Checkpoint checkpoint;
  long long frames = 0;
  WriteOffsets offsets;
};

// Finds the run to continue in --out and checks that this run may continue
// it; changes nothing on the disk, so a refusal leaves every file as it was.
Result<ResumePoint> FindResumePoint(const AnalyzeOptions& o, const RunFolder& folder) {
  namespace fs = std::filesystem;
  std::error_code ec;
  std::vector<fs::path> candidates;
  for (const auto& dir : folder.left_staging()) {
    if (fs::exists(dir / kCheckpointFile, ec)) candidates.push_back(dir);
  }
  const fs::path out = folder.out_dir();
  if (fs::exists(out / kCheckpointFile, ec)) candidates.push_back(out);
  if (candidates.empty()) {
    std::string why = "no run in it wrote a checkpoint";
    if (auto summary = ReadJsonFile((out / "summary.json").string());
        summary && summary->value("status", std::string()) == "complete") {
      why = "it holds a complete run";
    }
    return FailedPrecondition(fmt::format(
        "--resume: nothing to resume in '{}': {} (a post-match run writes a checkpoint every "
        "--checkpoint-every seconds of video)",
        out.string(), why));
  }
  if (candidates.size() > 1) {
    std::string list;
    for (const auto& c : candidates) {
      auto ck = ReadCheckpoint(c / kCheckpointFile);
      list += fmt::format(
          "\n  '{}' ({})", c.string(),
          ck ? fmt::format("frame {}", ck->manifest.value("frames", 0LL)) : ck.error().message);
    }
    return FailedPrecondition(fmt::format(
        "--resume: '{}' holds checkpoints of {} runs; delete the ones not to continue:{}",
        out.string(), candidates.size(), list));
  }
  ResumePoint r;
  r.dir = candidates.front();
  r.in_staging = r.dir != out;
  TL_ASSIGN_OR_RETURN(r.checkpoint, ReadCheckpoint(r.dir / kCheckpointFile));
  const OrderedJson& m = r.checkpoint.manifest;
  const std::string build = BuildIdentity();
  if (m.value("build", std::string()) != build) {
    return FailedPrecondition(fmt::format(
        "--resume: the checkpoint in '{}' was written by another touchline build ({}; this is {}); "
        "its stage state is read back by the same build only. Run that build, or start again "
        "with --overwrite",
        r.dir.string(), m.value("build", std::string("unknown")), build));
  }
  const auto differences = Differences(m.value("run", OrderedJson::object()), RowShapingJson(o));
  if (!differences.empty()) {
    std::string list;
    for (const auto& d : differences) list += "\n  " + d;
    return FailedPrecondition(fmt::format(
        "--resume: this run differs from the one checkpointed in '{}' (run it with the same "
        "video, model and options, or start again with --overwrite):{}",
        r.dir.string(), list));
  }
  r.frames = m.value("frames", 0LL);
  r.offsets.frames_bytes = m.value("frames_csv_bytes", static_cast<uint64_t>(0));
  r.offsets.raw_bytes = m.value("tracks_pass1_csv_bytes", static_cast<uint64_t>(0));
  if (r.frames <= 0) {
    return ParseError(
        fmt::format("checkpoint '{}' holds no frames", (r.dir / kCheckpointFile).string()));
  }
  for (const auto& [name, bytes] : {std::pair{"frames.csv", r.offsets.frames_bytes},
                                    std::pair{"tracks_pass1.csv", r.offsets.raw_bytes}}) {
    const auto size = fs::file_size(r.dir / name, ec);
    if (ec || size < bytes) {
      return FailedPrecondition(fmt::format(
          "--resume: '{}' is {} ({} bytes at the checkpoint); the run cannot be continued",
          (r.dir / name).string(), ec ? "missing" : fmt::format("{} bytes", size), bytes));
    }
  }
  return r;
}

// What the online pass leaves for the post-match passes and summary.json.
struct OnlineResult {
  PitchModel pitch;
  std::optional<TeamModel> team_model;
  std::map<track_id_t, PlayerStats> players;  // Real time only.
  double fps = 0;
};

// The online pass (stage.h): every frame through the stages, rows written
// as they go.
Status RunOnline(const AnalyzeOptions& o, const StopFlag* stop, const ResumePoint* resume,
                 AnalyzeSummary& summary, OnlineResult* out) {
  const bool realtime = o.mode == AnalyzeMode::kRealTime;
  DecodeStageOptions decode_options;
  decode_options.video = o.video;
  decode_options.max_frames = o.max_frames;
  decode_options.live = o.live;
  TL_ASSIGN_OR_RETURN(auto decode, DecodeStage::Open(decode_options));
  const VideoInfo info = decode->Info();
  out->fps = info.fps;

  PitchModel pitch = DefaultPitchModel();
  std::optional<Homography> given;
  if (!o.calibration.empty()) {
    TL_ASSIGN_OR_RETURN(
        auto g, LoadGivenCalibration(o.calibration, info.width_px, info.height_px, o.video));
    pitch = std::move(g.pitch);
    given = g.homography;
  }
  out->pitch = pitch;

  DetectStageOptions detect_options;
  detect_options.detector = o.detector;
  detect_options.detections_file = o.detections;
  TL_ASSIGN_OR_RETURN(auto detect, DetectStage::Create(detect_options));
  CutStage cut(CutStageOptions{o.shot_cut});
  FramePolicy policy(PolicyOptions(o, given.has_value()));
  TL_RETURN_IF_ERROR(policy.options().Validate());
  CarryStage carry(o.carry);
  CalibrateStageOptions calibrate_options;
  calibrate_options.pitch_tracker = o.pitch_tracker;
  calibrate_options.line_calibration = o.line_calibration;
  // Real time: the image calibration (a second or more) runs in a background
  // thread, never on a frame's path; post-match keeps it on the frame that
  // needs it (calibrate_stage.h).
  calibrate_options.background = realtime;
  CalibrateStage calibrate(pitch, given, calibrate_options);
  TL_ASSIGN_OR_RETURN(auto track, TrackStage::Create(TrackOptions(o)));
  const TeamStageOptions team_options = TeamOptions(o, pitch);
  TL_RETURN_IF_ERROR(team_options.Validate());
  TeamStage team(team_options);
  const BallStageOptions ball_options = BallOptions(o);
  TL_RETURN_IF_ERROR(ball_options.Validate());
  std::unique_ptr<Detector> ball_window;
  if (ball_options.window && ball_options.tracker.kind == BallTrackerKind::kKalman) {
    DetectorOptions w = o.detector;
    w.input_width_px = ball_options.tracker.kalman.window_width_px;
    w.input_height_px = ball_options.tracker.kalman.window_height_px;
    w.tiling.enabled = false;
    w.pitch_mask.enabled = false;  // A crop has too little grass to find the pitch.
    TL_ASSIGN_OR_RETURN(ball_window, Detector::Create(w));
  }
  if (realtime) {
    // Before the first frame arrives: a live feed must not see the
    // detectors' first, slow forward passes as a stall (detect_stage.h).
    const cv::Size frame_size(info.width_px, info.height_px);
    TL_RETURN_IF_ERROR(detect->WarmUp(frame_size));
    team.WarmUp();
    carry.WarmUp(frame_size);
    TL_RETURN_IF_ERROR(track->WarmUp(frame_size));
    if (o.auto_calibration) TL_RETURN_IF_ERROR(calibrate.WarmUp(frame_size));
    if (ball_window) TL_RETURN_IF_ERROR(WarmUpDetector(*ball_window, ball_window->InputSize()));
  }
  TL_ASSIGN_OR_RETURN(auto ball_tracker,
                      CreateBallTracker(ball_options.tracker, ball_window.get()));
  BallStage ball(std::move(ball_tracker));
  WriteStageOptions write_options;
  write_options.dir = o.out_dir;
  write_options.final_outputs = realtime;
  write_options.video_name = std::filesystem::path(o.video).filename().string();
  write_options.pitch_length_m = pitch.length_m();
  write_options.pitch_width_m = pitch.width_m();
  write_options.stats = Stats(o);
  if (resume) write_options.resume_at = resume->offsets;
  TL_ASSIGN_OR_RETURN(auto write, WriteStage::Open(write_options));
  std::optional<RenderStage> render;
  if (realtime && o.write_videos) render.emplace(RenderOptions(o), pitch, o.out_dir, info.fps);

  OnlineStages stages;
  stages.decode = decode.get();
  stages.cut = &cut;
  stages.policy = &policy;
  stages.detect = detect.get();
  stages.stages = {&carry, &calibrate, track.get(), &team, &ball, write.get()};
  if (render) stages.after = {&*render};
  stages.on_frame = [&](const FrameWork&) {
    if (render && team.fitted_now()) render->SetStyle(StyleFor(team.model()));
  };
  OnlinePassReport report;
  // Checkpoints (post-match pass one): every checkpoint_every_s of video.
  const bool checkpoints = !realtime && !o.live && o.checkpoint_every_s > 0;
  const double every_ms = 1000.0 * o.checkpoint_every_s;
  double next_checkpoint_ms = every_ms;  // Video time since the first frame.
  const OrderedJson run_json = checkpoints ? RowShapingJson(o) : OrderedJson();
  const std::string build = checkpoints ? BuildIdentity() : std::string();
  if (resume) {
    // Every stage of the main thread as it was after the checkpoint's
    // frame; decode, cut detection and the detection plan by going over
    // the frames before it again.
    const OrderedJson& m = resume->checkpoint.manifest;
    StateReader in(resume->checkpoint.state, (resume->dir / kCheckpointFile).string());
    TL_RETURN_IF_ERROR(policy.LoadCalibrationState(in));
    TL_RETURN_IF_ERROR(carry.LoadState(in));
    TL_RETURN_IF_ERROR(calibrate.LoadState(in));
    TL_RETURN_IF_ERROR(track->LoadState(in));
    TL_RETURN_IF_ERROR(team.LoadState(in));
    TL_RETURN_IF_ERROR(ball.LoadState(in));
    TL_RETURN_IF_ERROR(write->LoadState(in));
    in.End();
    TL_RETURN_IF_ERROR(in.status());
    report.frames = resume->frames;
    report.first_ms = m.value("first_ms", 0.0);
    report.last_ms = m.value("last_ms", 0.0);
    report.last_step_ms = m.value("last_step_ms", 40.0);
    summary.checkpoints_written = m.value("checkpoints", 0LL);
    summary.resumed_from_frame = resume->frames;
    next_checkpoint_ms =
        every_ms > 0 ? (std::floor((report.last_ms - report.first_ms) / every_ms) + 1) * every_ms
                     : 0;
    LogInfo("resume: continuing after frame {} ({:.1f} s of video) from '{}'", resume->frames,
            (report.last_ms - report.first_ms) / 1000.0, resume->dir.string());
    const double t_skip = MonotonicSeconds();
    TL_RETURN_IF_ERROR(SkipOnlinePass(stages, resume->frames));
    summary.stage_ms["resume_skip"] += 1000.0 * (MonotonicSeconds() - t_skip);
  }
  if (checkpoints) {
    stages.after_frame = [&](const FrameWork& work, const OnlinePassReport& so_far) -> Status {
      if (work.frame.time_ms - so_far.first_ms < next_checkpoint_ms) return OkStatus();
      const double t = MonotonicSeconds();
      TL_ASSIGN_OR_RETURN(WriteOffsets offsets, write->Sync());
      StateWriter state;
      policy.SaveCalibrationState(state);
      carry.SaveState(state);
      calibrate.SaveState(state);
      track->SaveState(state);
      team.SaveState(state);
      ball.SaveState(state);
      write->SaveState(state);
      Checkpoint c;
      c.manifest["build"] = build;
      c.manifest["frames"] = so_far.frames;
      c.manifest["last_frame"] = work.frame.index;
      c.manifest["video_s"] = (work.frame.time_ms - so_far.first_ms) / 1000.0;
      c.manifest["first_ms"] = so_far.first_ms;
      c.manifest["last_ms"] = so_far.last_ms;
      c.manifest["last_step_ms"] = so_far.last_step_ms;
      c.manifest["frames_csv_bytes"] = offsets.frames_bytes;
      c.manifest["tracks_pass1_csv_bytes"] = offsets.raw_bytes;
      c.manifest["checkpoints"] = summary.checkpoints_written + 1;
      c.manifest["run"] = run_json;
      c.state = state.bytes();
      TL_RETURN_IF_ERROR(WriteCheckpoint(std::filesystem::path(o.out_dir) / kCheckpointFile, c));
      ++summary.checkpoints_written;
      summary.checkpoint_ms += 1000.0 * (MonotonicSeconds() - t);
      next_checkpoint_ms =
          (std::floor((work.frame.time_ms - so_far.first_ms) / every_ms) + 1) * every_ms;
      return OkStatus();
    };
  }
  OnlinePassOptions pass_options;
  pass_options.threads = o.threads;
  const Status pass = RunOnlinePass(stages, pass_options, stop, &summary.outcome, &report);
  summary.frames = report.frames;
  summary.decode = report.decode;
  for (const auto& [k, v] : report.stage_ms) summary.stage_ms[k] += v;
  summary.cuts = cut.cuts();
  summary.calibrated_frames = calibrate.calibrated_frames();
  summary.auto_calibration_tries = calibrate.line_tries();
  summary.auto_calibrations = calibrate.line_calibrations();
  summary.model_calibrations = calibrate.model_calibrations();
  summary.detector_runs = detect->runs();
  summary.dropped_frames = report.dropped_frames;
  summary.carried_boxes = carry.carried_boxes();
  summary.duration_s =
      report.frames > 0 ? (report.last_ms - report.first_ms + report.last_step_ms) / 1000.0 : 0;
  if (realtime) {
    summary.latency_p50_ms = report.latency.Percentile(0.5);
    summary.latency_p99_ms = report.latency.Percentile(0.99);
  }
  TL_RETURN_IF_ERROR(pass);
  TL_RETURN_IF_ERROR(write->Close());
  if (render) TL_RETURN_IF_ERROR(render->Close());
  summary.rows = write->rows_written();
  out->team_model = team.model();
  out->players = std::move(write->players());
  return OkStatus();
}

// Post-match pass 3: decode again and draw the refined rows (and poses).
Status RenderPostMatch(const AnalyzeOptions& o, const PitchModel& pitch, const OnlineResult& online,
                       const std::optional<PoseStageResult>& pose_result, const StopFlag* stop,
                       AnalyzeSummary& summary) {
  const std::filesystem::path dir = o.out_dir;
  FrameSourceOptions source_options;
  source_options.uri = o.video;
  source_options.log_warnings = false;  // The first pass reported the file's problems.
  TL_ASSIGN_OR_RETURN(auto again, FrameSource::Create(source_options));
  TL_ASSIGN_OR_RETURN(auto reader,
                      TrackingStreamReader::Open(dir / "frames.csv", dir / "tracks.csv"));
  VideoRenderer renderer(RenderOptions(o), pitch);
  renderer.SetStyle(StyleFor(online.team_model));
  bool renderer_open = false;
  Progress render_progress("render", summary.frames);
  long long n = 0;
  while (true) {
    if (CheckStop(stop, "rendering", n, &summary.outcome)) break;
    TL_ASSIGN_OR_RETURN(auto rows, reader.Next());
    if (!rows) break;
    TL_ASSIGN_OR_RETURN(auto frame, again->Next());
    if (!frame) return IoError(fmt::format("'{}' ended early on the second read", o.video));
    if (!renderer_open) {
      TL_RETURN_IF_ERROR(renderer.Open(dir, frame->image.size(), online.fps));
      renderer_open = true;
    }
    if (rows->first.cut) renderer.Reset();
    std::vector<const PoseKeypoints*> frame_poses;
    if (pose_result) {
      if (auto it = pose_result->by_frame.find(rows->first.frame);
          it != pose_result->by_frame.end()) {
        for (size_t i : it->second) frame_poses.push_back(&pose_result->poses[i]);
      }
    }
    TL_RETURN_IF_ERROR(renderer.Write(frame->image, rows->first, rows->second, frame_poses));
    render_progress.Update(++n);
  }
  render_progress.Finish();
  if (renderer_open) TL_RETURN_IF_ERROR(renderer.Close());
  return OkStatus();
}

// Where the run's calibrations came from: "given" (--calibration), "none"
// (no automatic calibration), else the methods whose calibrations from the
// image were accepted ("landmark model", "pitch lines", both joined by " + ",
// or "not found" when none was).
std::string CalibrationSource(const AnalyzeOptions& o, const AnalyzeSummary& summary) {
  if (!o.calibration.empty()) return "given";
  if (!o.auto_calibration) return "none";
  const int model = summary.model_calibrations;
  const int lines = summary.auto_calibrations - model;
  if (model > 0 && lines > 0) return "landmark model + pitch lines";
  if (model > 0) return "landmark model";
  if (lines > 0) return "pitch lines";
  return "not found";
}

OrderedJson SummaryJson(const AnalyzeOptions& o, const AnalyzeSummary& summary,
                        const std::optional<TeamModel>& team_model,
                        const std::map<track_id_t, PlayerStats>& players,
                        const std::optional<PoseStageResult>& pose_result) {
  const bool realtime = o.mode == AnalyzeMode::kRealTime;
  OrderedJson j;
  j["video"] = o.video;
  j["mode"] = std::string(ToString(o.mode));
  WriteRunOutcome(summary.outcome, &j);
  j["model"] = o.model;
  j["input_size_px"] = {o.input_width_px, o.input_height_px};
  j["frames"] = summary.frames;
  WriteDecodeReport(summary.decode, &j);
  j["duration_s"] = summary.duration_s;
  j["wall_s"] = summary.wall_s;
  j["fps_processed"] = summary.fps_processed;
  j["realtime_factor"] = summary.realtime_factor;
  j["detection_hz"] = summary.duration_s > 0 ? summary.detector_runs / summary.duration_s : 0.0;
  j["detector_runs"] = summary.detector_runs;
  j["carried_boxes"] = summary.carried_boxes;
  j["dropped_frames"] = summary.dropped_frames;
  j["calibrated_frames"] = summary.calibrated_frames;
  j["cuts"] = summary.cuts;
  j["calibration_source"] = CalibrationSource(o, summary);
  j["auto_calibration"] = {
      {"tries", summary.auto_calibration_tries},
      {"accepted", summary.auto_calibrations},
      {"by_landmark_model", summary.model_calibrations},
      {"by_pitch_lines", summary.auto_calibrations - summary.model_calibrations}};
  j["rows"] = summary.rows;
  j["checkpoints"] = {{"every_s", o.checkpoint_every_s},
                      {"written", summary.checkpoints_written},
                      {"write_ms", summary.checkpoint_ms},
                      {"resumed_from_frame",
                       summary.resumed_from_frame ? Json(*summary.resumed_from_frame) : Json()}};
  OrderedJson stages = OrderedJson::object();
  for (const auto& [stage, ms] : summary.stage_ms) {
    stages[stage] = {{"total", ms}, {"per_frame", ms / summary.frames}};
  }
  j["stage_ms"] = stages;
  if (realtime) {
    j["latency_ms"] = {
        {"p50", JsonOrNull(summary.latency_p50_ms.value_or(NAN))},
        {"p99", JsonOrNull(summary.latency_p99_ms.value_or(NAN))},
        {"includes",
         o.live || summary.dropped_frames > 0
             ? "from the frame's arrival on the live feed to its rows written: decode, queues, "
               "cut detection, detection, carry, calibration, tracking, team, ball, writing (not "
               "rendering)"
             : "from the frame entering detection to its rows written: queues, detection, carry, "
               "calibration, tracking, team, ball, writing (not decode, not rendering)"}};
  } else {
    j["latency_ms"] = nullptr;
  }
  j["sprint_definition"] = {{"speed_mps", o.sprint_speed_mps},
                            {"min_duration_s", o.sprint_min_duration_s}};
  OrderedJson players_json = OrderedJson::array();
  for (const auto& [id, p] : players) {
    players_json.push_back({{"track_id", id},
                            {"role", std::string(ToString(p.role))},
                            {"team", p.team.empty() ? Json() : Json(p.team)},
                            {"frames", p.frames},
                            {"frames_on_pitch", p.frames_on_pitch},
                            {"distance_m", p.distance_m},
                            {"top_speed_mps", p.top_speed_mps},
                            {"sprints", p.sprints}});
  }
  j["players"] = players_json;
  j["teams"] = TeamsJson(team_model, players);
  j["pose"] = pose_result ? PoseSummaryJson(*pose_result) : OrderedJson();
  return j;
}

// The passes of one run, writing into o.out_dir (RunAnalyze's staging
// folder). `summary` is filled as the run goes, so that a run that fails
// can still say how far it got.
Status RunPasses(AnalyzeOptions o, const StopFlag* stop, const ResumePoint* resume,
                 AnalyzeSummary& summary) {
  o.ApplyModeDefaults();
  TL_RETURN_IF_ERROR(o.Validate());
  const bool realtime = o.mode == AnalyzeMode::kRealTime;
  const std::filesystem::path dir = o.out_dir;
  TL_RETURN_IF_ERROR(EnsureDirectory(dir));
  const double t_start = MonotonicSeconds();

  OnlineResult online;
  TL_RETURN_IF_ERROR(RunOnline(o, stop, resume, summary, &online));
  if (summary.frames == 0) {
    return FailedPrecondition(summary.outcome.status == RunStatus::kInterrupted
                                  ? std::string("interrupted before the first frame")
                                  : fmt::format("'{}' has no frames", o.video));
  }
  const PitchModel& pitch = online.pitch;
  std::map<track_id_t, PlayerStats> players = std::move(online.players);
  std::optional<PoseStageResult> pose_result;  // Post-match --pose only.
  if (!realtime) {
    const double t_post = MonotonicSeconds();
    const std::string video_name = std::filesystem::path(o.video).filename().string();
    TL_ASSIGN_OR_RETURN(auto w,
                        OutputWriter::Open(dir, video_name, pitch.length_m(), pitch.width_m()));
    TL_ASSIGN_OR_RETURN(PostProcessSummary post,
                        PostProcessTracks(dir / "frames.csv", dir / "tracks_pass1.csv",
                                          PostProcessOptions::From(o), &w));
    TL_RETURN_IF_ERROR(w.Close());
    summary.stage_ms["postprocess"] += 1000.0 * (MonotonicSeconds() - t_post);
    summary.rows = post.rows;
    players = std::move(post.players);
    LogInfo("post-match: {} fragments, {} linked, {} rows interpolated", post.fragments, post.links,
            post.interpolated);
    // Events from the refined tracks (doc/events.md); a failure here costs
    // the events files only, never the run.
    if (auto ev = RunEventStage(dir, pitch.length_m(), pitch.width_m()); !ev) {
      LogWarning("events: {}", ev.error().ToString());
    } else if (ev->written) {
      LogInfo("events: {} written to events.json/events.csv", ev->events);
    }
    // An interrupted run finalises its rows but skips the pose pass: the user
    // asked to stop, and the pass costs more than everything else.
    if (o.pose && summary.outcome.status == RunStatus::kComplete) {
      const double t_pose = MonotonicSeconds();
      PoseStageOptions pose_options = o.pose_stage;
      pose_options.biomechanics.pitch_length_m = pitch.length_m();
      pose_options.biomechanics.pitch_width_m = pitch.width_m();
      TL_ASSIGN_OR_RETURN(auto pose_run,
                          RunPoseStage(o.video, dir, pose_options, stop, &summary.outcome));
      pose_result.emplace(std::move(pose_run));
      summary.stage_ms["pose"] += 1000.0 * (MonotonicSeconds() - t_pose);
    }
    if (o.write_videos) {
      const double t_render = MonotonicSeconds();
      TL_RETURN_IF_ERROR(RenderPostMatch(o, pitch, online, pose_result, stop, summary));
      summary.stage_ms["render"] += 1000.0 * (MonotonicSeconds() - t_render);
    }
  }

  summary.wall_s = MonotonicSeconds() - t_start;
  summary.fps_processed = summary.wall_s > 0 ? summary.frames / summary.wall_s : 0;
  summary.realtime_factor = summary.wall_s > 0 ? summary.duration_s / summary.wall_s : 0;
  summary.json = SummaryJson(o, summary, online.team_model, players, pose_result);
  TL_RETURN_IF_ERROR(WriteFileAtomic(dir / "summary.json", summary.json.dump(2) + "\n"));
  return OkStatus();
}

// summary.json of a run that failed after its first frame: what ran, how it
// ended and how far it got (the other keys need the passes it did not end).
OrderedJson FailedSummaryJson(const AnalyzeOptions& o, const AnalyzeSummary& summary) {
  OrderedJson j;
  j["video"] = o.video;
  j["mode"] = std::string(ToString(o.mode));
  WriteRunOutcome(summary.outcome, &j);
  j["frames"] = summary.frames;
  WriteDecodeReport(summary.decode, &j);
  return j;
}

}  // namespace

Result<AnalyzeSummary> RunAnalyze(AnalyzeOptions o, const StopFlag* stop) {
  o.ApplyModeDefaults();
  TL_RETURN_IF_ERROR(o.Validate());
  if (o.resume && o.overwrite) {
    return InvalidArgument(
        "analyze: --resume continues the run in --out and --overwrite starts a new one; give one");
  }
  std::optional<ResumePoint> resume;
  std::optional<RunFolder> opened;
  if (o.resume) {
    TL_ASSIGN_OR_RETURN(RunFolder f, RunFolder::OpenForResume(o.out_dir));
    opened.emplace(std::move(f));
    TL_ASSIGN_OR_RETURN(ResumePoint r, FindResumePoint(o, *opened));
    resume.emplace(std::move(r));
    if (resume->in_staging) {
      opened->UseStaging(resume->dir);
    } else {
      // A run that ended failed or interrupted: continue on copies of its
      // row files, so that its outputs stay as they are until this run
      // replaces them.
      TL_RETURN_IF_ERROR(opened->CreateStaging());
      opened->set_overwrite(true);
      for (const char* name : {"frames.csv", "tracks_pass1.csv"}) {
        std::error_code ec;
        std::filesystem::copy_file(resume->dir / name, opened->staging_dir() / name, ec);
        if (ec) {
          opened->Discard();
          return IoError(fmt::format("--resume: cannot copy '{}' into '{}': {}",
                                     (resume->dir / name).string(), opened->staging_dir().string(),
                                     ec.message()));
        }
      }
    }
  } else {
    TL_ASSIGN_OR_RETURN(RunFolder f, RunFolder::Open(o.out_dir, o.overwrite));
    opened.emplace(std::move(f));
  }
  RunFolder& folder = *opened;
  o.out_dir = folder.staging_dir().string();
  AnalyzeSummary summary;
  const Status run = RunPasses(o, stop, resume ? &*resume : nullptr, summary);
  {
    // A checkpoint half written when an earlier run was killed is not an output.
    std::error_code ec;
    std::filesystem::remove(folder.staging_dir() / (std::string(kCheckpointFile) + ".tmp"), ec);
  }
  if (run) {
    if (summary.outcome.status == RunStatus::kComplete) {
      // Nothing left to resume.
      std::error_code ec;
      std::filesystem::remove(folder.staging_dir() / kCheckpointFile, ec);
    }
    TL_RETURN_IF_ERROR(folder.Publish());
    return summary;
  }
  if (resume && resume->in_staging && summary.frames <= resume->frames) {
    // Resuming failed before a new frame: the earlier run's folder stays
    // as it was (its checkpoint still matches its row files).
    Error error = run.error();
    error.message += fmt::format(" (the run to resume is still in '{}')", resume->dir.string());
    return std::unexpected(error);
  }
  if (summary.frames == 0 || (resume && summary.frames <= resume->frames)) {
    // Nothing processed (missing video, bad calibration, ...): nothing to
    // keep, and the folder stays as it was.
    folder.Discard();
    return std::unexpected(run.error());
  }
  summary.outcome.status = RunStatus::kFailed;
  summary.outcome.reason = run.error().ToString();
  if (!summary.outcome.frame) summary.outcome.frame = summary.frames;
  summary.json = FailedSummaryJson(o, summary);
  Error error = run.error();
  auto saved = WriteFileAtomic(folder.staging_dir() / "summary.json", summary.json.dump(2) + "\n");
  if (saved) saved = folder.Publish();
  if (saved) {
    error.message += fmt::format(" (the outputs so far are in '{}', summary.json says \"failed\")",
                                 folder.out_dir().string());
  } else {
    error.message +=
        fmt::format(" (and saving the outputs so far failed: {})", saved.error().message);
  }
  return std::unexpected(error);
}

}  // namespace touchline
