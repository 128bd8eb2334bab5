#include "touchline/pipeline/analyze.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <fmt/format.h>
#include <fstream>
#include <unordered_map>

#include <opencv2/imgproc.hpp>

#include "touchline/calib/calibration_file.h"
#include "touchline/calib/line_calibration.h"
#include "touchline/calib/pitch_tracker.h"
#include "touchline/detect/detections_file.h"
#include "touchline/detect/detector.h"
#include "touchline/pipeline/event_stage.h"
#include "touchline/pipeline/outputs.h"
#include "touchline/pipeline/pose_stage.h"
#include "touchline/pipeline/post_process.h"
#include "touchline/pipeline/run_folder.h"
#include "touchline/render/render.h"
#include "touchline/team/team_classifier.h"
#include "touchline/team/team_voter.h"
#include "touchline/team/torso_color.h"
#include "touchline/track/ball_tracker.h"
#include "touchline/track/camera_motion.h"
#include "touchline/track/tracker.h"
#include "touchline/util/file.h"
#include "touchline/util/log.h"
#include "touchline/video/frame_source.h"
#include "touchline/video/shot_cut.h"
#include "touchline/video/video_writer.h"

namespace touchline {
namespace {

// Per-frame latency histogram: bounded memory whatever the match length.
class LatencyHistogram {
 public:
  void Add(double ms) {
    const int bin = std::clamp(static_cast<int>(ms / kBinMs), 0, kBins - 1);
    ++bins_[bin];
    ++count_;
  }
  std::optional<double> Percentile(double q) const {
    if (count_ == 0) return std::nullopt;
    const long long rank = static_cast<long long>(std::ceil(q * count_));
    long long seen = 0;
    for (int i = 0; i < kBins; ++i) {
      seen += bins_[i];
      if (seen >= std::max(1LL, rank)) return (i + 0.5) * kBinMs;
    }
    return (kBins - 0.5) * kBinMs;
  }

 private:
  static constexpr double kBinMs = 0.5;
  static constexpr int kBins = 20000;  // Up to 10 s.
  std::vector<long long> bins_ = std::vector<long long>(kBins, 0);
  long long count_ = 0;
};

class StageClock {
 public:
  explicit StageClock(std::map<std::string, double>* totals) : totals_(totals) {}
  void Start() { start_ = MonotonicSeconds(); }
  void Stop(const std::string& stage) { (*totals_)[stage] += 1000.0 * (MonotonicSeconds() - start_); }

 private:
  std::map<std::string, double>* totals_;
  double start_ = 0;
};

struct OnlineTrack {
  std::optional<cv::Point2d> last_m;
  time_ms_t last_ms = 0;
  std::optional<double> speed_mps;  // Exponentially smoothed.
};

// A shirt colour for drawing: torso means of small players are washed out
// by the grass around them, so near-neutral light colours are drawn white,
// near-neutral dark ones near black, and others with their chroma doubled.
cv::Scalar DisplayColor(const LabColor& lab) {
  const double da = lab.a - 128, db = lab.b - 128;
  if (std::hypot(da, db) < 20) {
    const float l = lab.l > 128 ? 245.0f : 40.0f;
    return LabToBgr({l, 128, 128});
  }
  return LabToBgr({lab.l, static_cast<float>(128 + 2 * da), static_cast<float>(128 + 2 * db)});
}

RenderStyle StyleFor(const std::optional<TeamModel>& model) {
  RenderStyle style;
  // Officials in magenta: a colour almost no kit uses.
  style.referee_bgr = cv::Scalar(255, 0, 255);
  if (model) {
    const cv::Scalar a = DisplayColor(model->team_lab[0]);
    const cv::Scalar b = DisplayColor(model->team_lab[1]);
    // Two kits that look alike on screen (grey-green shirts on grass) would
    // make the teams indistinguishable: draw a fixed contrasting pair then
    // (red / blue, as the web overlay does; summary.json keeps the kit colours).
    constexpr double kMinDistance = 120;
    if (cv::norm(a - b) < kMinDistance) {
      style.team_bgr = {cv::Scalar(70, 57, 230), cv::Scalar(255, 134, 58)};
    } else {
      style.team_bgr = {a, b};
    }
  }
  return style;
}

std::optional<int> TeamIndexFromLetter(const std::string& team) {
  if (team == "A") return 0;
  if (team == "B") return 1;
  return std::nullopt;
}

// Draws one annotated frame and one radar frame from the rows of a frame.
class VideoRenderer {
 public:
  VideoRenderer(const AnalyzeOptions& o, const PitchModel& pitch) : o_(o), pitch_(pitch) {}
  Status Open(const std::filesystem::path& dir, cv::Size frame_size, double fps) {
    VideoWriterOptions vo;
    vo.codec = o_.video_codec;
    vo.fps = fps > 0 ? fps : 25.0;
    TL_ASSIGN_OR_RETURN(auto annotated, VideoWriter::Open(dir / "annotated.mp4", frame_size, vo));
    TL_ASSIGN_OR_RETURN(auto radar, VideoWriter::Open(dir / "radar.mp4", RadarSize(pitch_, radar_options_), vo));
    annotated_.emplace(std::move(annotated));
    radar_.emplace(std::move(radar));
    return OkStatus();
  }
  void SetStyle(const RenderStyle& style) { style_ = style; }
  void Reset() { trails_.clear(); }
  // `poses`: the frame's poses (post-match --pose), drawn over the boxes.
  Status Write(const cv::Mat& image, const FrameRecord& record, const std::vector<TrackingRow>& rows,
               const std::vector<const PoseKeypoints*>& poses = {}) {
    std::vector<RenderObject> objects;
    for (const auto& r : rows) {
      auto& trail = trails_[r.track_id];
      trail.emplace_back(r.time_ms, r.foot_px);
      while (!trail.empty() && trail.front().first < r.time_ms - o_.trail_ms) trail.pop_front();
      RenderObject obj;
      obj.track_id = r.track_id;
      obj.role = r.role;
      obj.team = TeamIndexFromLetter(r.team);
      obj.box = r.box;
      obj.visible = r.visible;
      if (r.x_m && r.y_m) obj.pitch_m = Point2{*r.x_m, *r.y_m};
      for (const auto& [ms, p] : trail) obj.trail_px.push_back(p);
      objects.push_back(std::move(obj));
    }
    // Forget trails of tracks not seen for a while (bounded memory).
    for (auto it = trails_.begin(); it != trails_.end();) {
      if (it->second.empty() || it->second.back().first < record.time_ms - o_.trail_ms) {
        it = trails_.erase(it);
      } else {
        ++it;
      }
    }
    cv::Mat annotated = image.clone();
    std::vector<cv::Point2d> view;
    if (record.image_from_pitch) {
      if (auto h = Homography::FromImageFromPitch(*record.image_from_pitch)) {
        DrawPitchOverlay(annotated, pitch_, *h, cv::Scalar(0, 255, 255), 1);
        if (auto region = ComputeValidityRegion(*h, image.size(), pitch_.length_m(), pitch_.width_m())) {
          view = region->polygon_m;
        }
      }
    }
    DrawAnnotations(annotated, objects, style_);
    for (const PoseKeypoints* pose : poses) {
      std::optional<int> team;
      Role role = Role::kPlayer;
      for (const auto& r : rows) {
        if (r.track_id == pose->track_id) {
          team = TeamIndexFromLetter(r.team);
          role = r.role;
        }
      }
      DrawSkeleton(annotated, *pose, style_.ColorOf(role, team));
    }
    cv::putText(annotated, fmt::format("frame {}  {:.0f} ms{}", record.frame, record.time_ms,
                                       record.calibrated ? "" : "  (no calibration)"),
                {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    TL_RETURN_IF_ERROR(annotated_->Write(annotated));
    TL_RETURN_IF_ERROR(radar_->Write(RenderRadar(pitch_, objects, view, style_, radar_options_)));
    return OkStatus();
  }
  Status Close() {
    if (annotated_) TL_RETURN_IF_ERROR(annotated_->Close());
    if (radar_) TL_RETURN_IF_ERROR(radar_->Close());
    return OkStatus();
  }

 private:
  const AnalyzeOptions& o_;
  const PitchModel& pitch_;
  RadarOptions radar_options_;
  RenderStyle style_;
  std::optional<VideoWriter> annotated_, radar_;
  std::unordered_map<track_id_t, std::deque<std::pair<time_ms_t, Point2>>> trails_;
};

OrderedJson TeamsJson(const std::optional<TeamModel>& model, const std::map<track_id_t, PlayerStats>& players) {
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
      team["color_bgr"] = {static_cast<int>(bgr[0]), static_cast<int>(bgr[1]), static_cast<int>(bgr[2])};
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
    teams["referee_color_lab"] = {model->referee_lab->l, model->referee_lab->a, model->referee_lab->b};
  }
  return teams;
}

// The passes of one run, writing into o.out_dir (RunAnalyze's staging
// folder). `summary` is filled as the run goes, so that a run that fails
// can still say how far it got.
Status RunPasses(AnalyzeOptions o, const StopFlag* stop, AnalyzeSummary& summary) {
  o.ApplyModeDefaults();
  TL_RETURN_IF_ERROR(o.Validate());
  const bool realtime = o.mode == AnalyzeMode::kRealTime;
  const std::filesystem::path dir = o.out_dir;
  TL_RETURN_IF_ERROR(EnsureDirectory(dir));

  FrameSourceOptions source_options;
  source_options.uri = o.video;
  TL_ASSIGN_OR_RETURN(auto source, FrameSource::Create(source_options));
  const VideoInfo info = source->Info();
  // Smaller frames show no player worth tracking, and the image stages
  // work on shrunk copies (camera motion, shot cuts) that would be empty.
  constexpr int kMinFrameSidePx = 32;
  if (info.width_px < kMinFrameSidePx || info.height_px < kMinFrameSidePx) {
    return Unsupported(fmt::format("{}: frames are {}x{} px; analyze needs at least {}x{}", o.video,
                                   info.width_px, info.height_px, kMinFrameSidePx,
                                   kMinFrameSidePx));
  }

  PitchModel pitch = DefaultPitchModel();
  std::optional<Homography> given;
  if (!o.calibration.empty()) {
    TL_ASSIGN_OR_RETURN(Calibration calib, LoadCalibration(o.calibration));
    if (calib.image_size_px.width > 0 &&
        (calib.image_size_px.width != info.width_px || calib.image_size_px.height != info.height_px)) {
      return InvalidArgument(fmt::format("{}: calibration is for {}x{} images but '{}' is {}x{}", o.calibration,
                                         calib.image_size_px.width, calib.image_size_px.height, o.video,
                                         info.width_px, info.height_px));
    }
    if (calib.HasDistortion()) {
      LogWarning("{}: lens distortion is ignored while tracking the camera (homography only)", o.calibration);
    }
    TL_ASSIGN_OR_RETURN(pitch, MakePitchModel(calib.pitch));
    given = calib.homography;
  }

  std::unique_ptr<Detector> detector;
  std::ifstream detections_in;
  int detections_line = 0;
  if (o.detections.empty()) {
    TL_ASSIGN_OR_RETURN(detector, Detector::Create(o.detector));
  } else {
    detections_in.open(o.detections);
    if (!detections_in) return NotFound(fmt::format("cannot open detections file '{}'", o.detections));
  }
  // Next frame's detections from the file (streamed, one line per frame).
  auto read_detections = [&](const Frame& frame) -> Result<std::vector<Detection>> {
    std::string line;
    while (std::getline(detections_in, line)) {
      ++detections_line;
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      TL_ASSIGN_OR_RETURN(FrameDetections fd,
                          ParseDetectionsLine(line, fmt::format("{}:{}", o.detections, detections_line)));
      if (fd.frame != frame.index) {
        return ParseError(fmt::format("{}:{}: detections of frame {} where frame {} was expected", o.detections,
                                      detections_line, fd.frame, frame.index));
      }
      return fd.detections;
    }
    return ParseError(fmt::format("{}: no detections for frame {} (file ended)", o.detections, frame.index));
  };
  TL_ASSIGN_OR_RETURN(auto tracker, Tracker::Create(o.tracker));
  ShotCutDetector shot_cut(o.shot_cut);
  PitchTracker pitch_tracker(pitch, o.pitch_tracker);
  CameraMotionTracker camera_motion(o.camera_motion);
  TeamVoter voter(o.voter);
  GreedyBallOptions ball_options;
  ball_options.max_speed_mps = o.max_ball_speed_mps;
  ball_options.max_jump_px = o.max_ball_jump_px;
  ball_options.max_lost_ms = o.ball_max_lost_ms;
  auto ball = MakeGreedyBallTracker(ball_options);
  std::optional<TeamModel> team_model;
  std::vector<LabColor> team_samples;
  int team_sample_frames = 0;
  std::unordered_map<track_id_t, OnlineTrack> online;
  std::array<std::optional<double>, 2> team_mean_x;
  StatsOptions stats_options;
  stats_options.sprint_speed_mps = o.sprint_speed_mps;
  stats_options.sprint_min_duration_s = o.sprint_min_duration_s;
  std::map<track_id_t, PlayerStats> players;

  StageClock clock(&summary.stage_ms);
  LatencyHistogram latency;
  std::ofstream frames_out(dir / "frames.csv", std::ios::out | std::ios::trunc);
  if (!frames_out) return IoError(fmt::format("cannot write '{}'", (dir / "frames.csv").string()));
  frames_out << FormatFrameRecordHeader();
  std::optional<OutputWriter> writer;
  std::ofstream raw_out;
  const auto raw_path = dir / "tracks_pass1.csv";
  const std::string video_name = std::filesystem::path(o.video).filename().string();
  if (realtime) {
    TL_ASSIGN_OR_RETURN(auto w, OutputWriter::Open(dir, video_name, pitch.length_m(), pitch.width_m()));
    writer.emplace(std::move(w));
  } else {
    raw_out.open(raw_path, std::ios::out | std::ios::trunc);
    if (!raw_out) return IoError(fmt::format("cannot write '{}'", raw_path.string()));
    raw_out << FormatTrackingCsvHeader();
  }
  VideoRenderer renderer(o, pitch);
  bool renderer_open = false;
  std::optional<PoseStageResult> pose_result;  // Post-match --pose only.
  int lost_calibration_frames = 0;
  // Frames since the last try to calibrate from lines; -1 = never tried.
  int frames_since_auto_calibration = -1;
  time_ms_t first_ms = 0, last_ms = 0, last_step_ms = 40;
  const double t_start = MonotonicSeconds();
  Progress progress("analyze", o.max_frames > 0 ? std::min<long long>(o.max_frames, info.frame_count)
                                                : info.frame_count);

  while (o.max_frames == 0 || summary.frames < o.max_frames) {
    if (CheckStop(stop, "analysis", summary.frames, &summary.outcome)) break;
    clock.Start();
    TL_ASSIGN_OR_RETURN(auto next, source->Next());
    summary.decode = source->Report();
    clock.Stop("decode");
    if (!next) break;
    const Frame& frame = *next;
    const double t_frame = MonotonicSeconds();
    if (summary.frames == 0) first_ms = frame.time_ms;
    if (summary.frames > 0) last_step_ms = frame.time_ms - last_ms;
    last_ms = frame.time_ms;

    clock.Start();
    TL_ASSIGN_OR_RETURN(ShotCutMeasure cut, shot_cut.Push(frame.image));
    if (cut.cut) {
      ++summary.cuts;
      tracker->Reset();
      camera_motion.Reset();
      pitch_tracker.Reset();
      ball->Reset();
      online.clear();
      if (realtime) renderer.Reset();
      LogInfo("camera cut at frame {} ({:.0f} ms)", frame.index, frame.time_ms);
    }
    clock.Stop("shot_cut");

    clock.Start();
    auto detections = detector ? detector->Detect(frame.image) : read_detections(frame);
    if (!detections) return std::unexpected(detections.error().WithContext(fmt::format("frame {}", frame.index)));
    clock.Stop("detect");
    std::vector<Detection> people, balls;
    std::vector<Box> people_boxes;
    for (const auto& d : *detections) {
      if (d.role == Role::kBall) {
        balls.push_back(d);
      } else if (d.role == Role::kPerson || d.role == Role::kPlayer || d.role == Role::kGoalkeeper ||
                 d.role == Role::kReferee) {
        people.push_back(d);
        people_boxes.push_back(d.box);
      }
    }

    // Calibration: anchor on the given calibration, then follow the camera;
    // after a cut or a loss, try to re-anchor from the last good homography.
    clock.Start();
    PitchTrackState calib_state;
    if (summary.frames == 0 && given) {
      TL_ASSIGN_OR_RETURN(calib_state, pitch_tracker.Anchor(frame.image, *given, people_boxes));
    } else if (pitch_tracker.HasCalibration()) {
      TL_ASSIGN_OR_RETURN(calib_state, pitch_tracker.Track(frame.image, people_boxes));
    } else {
      // Uncalibrated: after a cut the new shot is calibrated from its pitch
      // lines first (the last homography belongs to another view and may
      // lock onto the wrong lines); after a loss within a shot the last
      // homography is the better starting guess. Calibration from lines is
      // tried right away after a cut, else at most every interval frames.
      auto try_last = [&]() -> Status {
        if (calib_state.valid || !pitch_tracker.LastHomography()) return OkStatus();
        const Homography guess = *pitch_tracker.LastHomography();
        TL_ASSIGN_OR_RETURN(calib_state, pitch_tracker.Anchor(frame.image, guess, people_boxes));
        if (!calib_state.valid) pitch_tracker.Reset();
        return OkStatus();
      };
      auto try_lines = [&]() -> Status {
        if (calib_state.valid || !o.auto_calibration) return OkStatus();
        if (!cut.cut && frames_since_auto_calibration >= 0 &&
            frames_since_auto_calibration < o.auto_calibration_interval_frames) {
          ++frames_since_auto_calibration;
          return OkStatus();
        }
        frames_since_auto_calibration = 0;
        ++summary.auto_calibration_tries;
        auto found = CalibrateFromLines(frame.image, pitch, people_boxes, o.line_calibration);
        if (!found) {
          LogDebug("frame {}: {}", frame.index, found.error().message);
          return OkStatus();
        }
        TL_ASSIGN_OR_RETURN(calib_state, pitch_tracker.Anchor(frame.image, found->homography, people_boxes));
        if (calib_state.valid) {
          ++summary.auto_calibrations;
          LogInfo("frame {}: calibrated from the pitch lines (precision {:.2f}, recall {:.2f})", frame.index,
                  found->precision, found->recall);
        } else {
          pitch_tracker.Reset();
        }
        return OkStatus();
      };
      if (cut.cut) {
        TL_RETURN_IF_ERROR(try_lines());
        TL_RETURN_IF_ERROR(try_last());
      } else {
        TL_RETURN_IF_ERROR(try_last());
        TL_RETURN_IF_ERROR(try_lines());
      }
    }
    if (calib_state.valid) {
      lost_calibration_frames = 0;
    } else if (pitch_tracker.HasCalibration() && ++lost_calibration_frames > 25) {
      pitch_tracker.Reset();  // A second of bad alignment: stop trusting it.
      lost_calibration_frames = 0;
    }
    std::optional<Homography> h;
    if (calib_state.valid) h = calib_state.homography;
    std::optional<ValidityRegion> region;
    if (h) {
      auto r = ComputeValidityRegion(*h, frame.image.size(), pitch.length_m(), pitch.width_m());
      if (r) region = *r;
    }
    clock.Stop("calibrate");

    // Team colours of every person detection.
    clock.Start();
    std::vector<std::optional<LabColor>> colors(people.size());
    if (const auto grass = EstimateGrassColor(frame.image)) {
      for (size_t i = 0; i < people.size(); ++i) {
        if (auto c = ExtractTorsoColor(frame.image, people[i].box, *grass, o.torso)) colors[i] = c->lab;
      }
    }
    if (!team_model) {
      for (size_t i = 0; i < colors.size(); ++i) {
        if (!colors[i]) continue;
        // With a calibration, only people on the field of play itself feed
        // the team colours: officials and staff along the touchline can be
        // as many as a team in a wide shot and would form a "team".
        if (h) {
          const Point2 foot = people[i].box.FootPoint();
          const auto p = ProjectToPitch(*h, {foot.x, foot.y});
          if (!p || p->x < 0 || p->y < 0 || p->x > pitch.length_m() || p->y > pitch.width_m()) continue;
        }
        team_samples.push_back(*colors[i]);
      }
      ++team_sample_frames;
      if (static_cast<int>(team_samples.size()) >= o.team_fit_samples &&
          team_sample_frames >= o.team_fit_min_frames) {
        auto fitted = FitTeamModel(team_samples, o.team);
        if (fitted) {
          team_model = *fitted;
          team_samples.clear();
          team_samples.shrink_to_fit();
          renderer.SetStyle(StyleFor(team_model));
          LogInfo("team colours fitted at frame {}: A {} samples, B {}, others {}", frame.index,
                  team_model->team_count[0], team_model->team_count[1], team_model->outlier_count);
        }
      }
    }
    clock.Stop("team");

    clock.Start();
    std::optional<cv::Matx23d> motion;
    {
      auto m = camera_motion.Process(frame.image, people_boxes);
      if (m && m->valid) motion = m->image_from_previous;
    }
    TL_ASSIGN_OR_RETURN(auto states, tracker->Update(people, frame.time_ms, motion));
    std::vector<TrackingRow> rows;
    std::array<double, 2> x_sum{0, 0};
    std::array<int, 2> x_n{0, 0};
    for (const auto& s : states) {
      if (s.status == TrackStatus::kRemoved) {
        voter.Forget(s.id);
        online.erase(s.id);
        continue;
      }
      if (s.status != TrackStatus::kConfirmed || s.detection_index < 0) continue;
      TrackingRow row;
      row.frame = frame.index;
      row.time_ms = frame.time_ms;
      row.track_id = s.id;
      // The matched detection's box, not the Kalman estimate: the filter
      // lags behind a player who changes pace, and post-match smoothing
      // handles the detection noise without lag.
      row.box = people[static_cast<size_t>(s.detection_index)].box;
      row.foot_px = row.box.FootPoint();
      row.confidence = s.score;
      std::optional<Point2> pitch_m;
      if (h) {
        if (auto p = ProjectToPitch(*h, {row.foot_px.x, row.foot_px.y});
            p && region && Contains(*region, *p)) {
          pitch_m = Point2{p->x, p->y};
        }
      }
      const auto& color = colors[static_cast<size_t>(s.detection_index)];
      if (team_model && color) {
        TeamContext context;
        context.pitch_m = pitch_m;
        context.pitch_length_m = pitch.length_m();
        context.pitch_width_m = pitch.width_m();
        context.team_mean_x_m = team_mean_x;
        const TeamDecision d = ClassifyTeam(*team_model, *color, context, o.team);
        voter.Add(s.id, d.team_class, std::max(0.05, d.confidence));
      }
      TeamClass cls = TeamClass::kUnknown;
      if (auto vote = voter.Get(s.id)) cls = vote->team_class;
      row.role = RoleOf(cls);
      row.team = std::string(TeamLetter(cls));
      OnlineTrack& t = online[s.id];
      if (pitch_m) {
        const cv::Point2d now(pitch_m->x, pitch_m->y);
        bool accept = true;
        if (t.last_m && frame.time_ms > t.last_ms) {
          const double dt_s = (frame.time_ms - t.last_ms) / 1000.0;
          const double v = cv::norm(now - *t.last_m) / dt_s;
          if (v > o.max_player_speed_mps && dt_s < 1.0) {
            // A jump no player can make: an identity switch or a bad foot
            // point. Keep the box, drop the position for this frame.
            accept = false;
            row.confidence *= 0.5;
          } else {
            const double alpha = 1.0 - std::exp(-dt_s * 1000.0 / std::max(o.smoothing_window_ms, 1.0));
            t.speed_mps = t.speed_mps ? *t.speed_mps + alpha * (v - *t.speed_mps) : v;
          }
        }
        if (accept) {
          row.x_m = now.x;
          row.y_m = now.y;
          row.speed_mps = t.speed_mps;
          t.last_m = now;
          t.last_ms = frame.time_ms;
          if (const auto ti = TeamIndexOf(cls); ti && row.role == Role::kPlayer) {
            x_sum[*ti] += now.x;
            ++x_n[*ti];
          }
        }
      }
      rows.push_back(std::move(row));
    }
    for (int t = 0; t < 2; ++t) {
      if (x_n[t] > 0) team_mean_x[t] = x_sum[t] / x_n[t];
    }
    BallFrame ball_frame;
    ball_frame.frame = frame.index;
    ball_frame.time_ms = frame.time_ms;
    ball_frame.balls = balls;
    ball_frame.people = people;
    ball_frame.homography = h;
    ball_frame.image_from_previous = motion;
    ball_frame.image = &frame.image;
    TL_ASSIGN_OR_RETURN(auto ball_row, ball->Update(ball_frame));
    if (ball_row) rows.push_back(*ball_row);
    clock.Stop("track");

    clock.Start();
    FrameRecord record;
    record.frame = frame.index;
    record.time_ms = frame.time_ms;
    record.cut = cut.cut;
    record.calibrated = h.has_value();
    record.alignment = calib_state.alignment.value_or(-1);
    if (h) record.image_from_pitch = h->image_from_pitch;
    if (h) ++summary.calibrated_frames;
    frames_out << FormatFrameRecord(record);
    if (realtime) {
      TL_RETURN_IF_ERROR(writer->WriteFrame(record, rows));
      for (const auto& r : rows) AccumulateStats(r, stats_options, &players);
    } else {
      for (const auto& r : rows) raw_out << FormatTrackingCsvRow(r);
    }
    clock.Stop("write");
    latency.Add(1000.0 * (MonotonicSeconds() - t_frame));

    if (realtime && o.write_videos) {
      clock.Start();
      if (!renderer_open) {
        TL_RETURN_IF_ERROR(renderer.Open(dir, frame.image.size(), info.fps));
        renderer_open = true;
      }
      TL_RETURN_IF_ERROR(renderer.Write(frame.image, record, rows));
      clock.Stop("render");
    }
    ++summary.frames;
    progress.Update(summary.frames);
  }
  progress.Finish();
  // Later passes read the file again: its problems were reported once.
  source_options.log_warnings = false;
  frames_out.close();
  if (!frames_out) return IoError(fmt::format("writing '{}' failed", (dir / "frames.csv").string()));
  if (summary.frames == 0) {
    return FailedPrecondition(summary.outcome.status == RunStatus::kInterrupted
                                  ? std::string("interrupted before the first frame")
                                  : fmt::format("'{}' has no frames", o.video));
  }

  if (realtime) {
    TL_RETURN_IF_ERROR(writer->Close());
    summary.rows = writer->rows_written();
    if (renderer_open) TL_RETURN_IF_ERROR(renderer.Close());
  } else {
    raw_out.close();
    if (!raw_out) return IoError(fmt::format("writing '{}' failed", raw_path.string()));
    clock.Start();
    TL_ASSIGN_OR_RETURN(auto w, OutputWriter::Open(dir, video_name, pitch.length_m(), pitch.width_m()));
    TL_ASSIGN_OR_RETURN(PostProcessSummary post, PostProcessTracks(dir / "frames.csv", raw_path,
                                                                    PostProcessOptions::From(o), &w));
    TL_RETURN_IF_ERROR(w.Close());
    clock.Stop("postprocess");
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
      clock.Start();
      PoseStageOptions pose_options = o.pose_stage;
      pose_options.biomechanics.pitch_length_m = pitch.length_m();
      pose_options.biomechanics.pitch_width_m = pitch.width_m();
      TL_ASSIGN_OR_RETURN(auto pose_run, RunPoseStage(o.video, dir, pose_options, stop, &summary.outcome));
      pose_result.emplace(std::move(pose_run));
      clock.Stop("pose");
    }
    if (o.write_videos) {
      // Pass 3: decode again and draw the refined rows.
      clock.Start();
      TL_ASSIGN_OR_RETURN(auto again, FrameSource::Create(source_options));
      TL_ASSIGN_OR_RETURN(auto reader, TrackingStreamReader::Open(dir / "frames.csv", dir / "tracks.csv"));
      renderer.SetStyle(StyleFor(team_model));
      Progress render_progress("render", summary.frames);
      long long n = 0;
      while (true) {
        if (CheckStop(stop, "rendering", n, &summary.outcome)) break;
        TL_ASSIGN_OR_RETURN(auto rows, reader.Next());
        if (!rows) break;
        TL_ASSIGN_OR_RETURN(auto frame, again->Next());
        if (!frame) return IoError(fmt::format("'{}' ended early on the second read", o.video));
        if (!renderer_open) {
          TL_RETURN_IF_ERROR(renderer.Open(dir, frame->image.size(), info.fps));
          renderer_open = true;
        }
        if (rows->first.cut) renderer.Reset();
        std::vector<const PoseKeypoints*> frame_poses;
        if (pose_result) {
          if (auto it = pose_result->by_frame.find(rows->first.frame); it != pose_result->by_frame.end()) {
            for (size_t i : it->second) frame_poses.push_back(&pose_result->poses[i]);
          }
        }
        TL_RETURN_IF_ERROR(renderer.Write(frame->image, rows->first, rows->second, frame_poses));
        render_progress.Update(++n);
      }
      render_progress.Finish();
      if (renderer_open) TL_RETURN_IF_ERROR(renderer.Close());
      clock.Stop("render");
    }
  }

  summary.wall_s = MonotonicSeconds() - t_start;
  summary.duration_s = (last_ms - first_ms + last_step_ms) / 1000.0;
  summary.fps_processed = summary.wall_s > 0 ? summary.frames / summary.wall_s : 0;
  if (realtime) {
    summary.latency_p50_ms = latency.Percentile(0.5);
    summary.latency_p99_ms = latency.Percentile(0.99);
  }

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
  j["calibrated_frames"] = summary.calibrated_frames;
  j["cuts"] = summary.cuts;
  j["calibration_source"] = o.calibration.empty() ? (o.auto_calibration ? "pitch lines" : "none") : "given";
  j["auto_calibration"] = {{"tries", summary.auto_calibration_tries}, {"accepted", summary.auto_calibrations}};
  j["rows"] = summary.rows;
  OrderedJson stages = OrderedJson::object();
  for (const auto& [stage, ms] : summary.stage_ms) {
    stages[stage] = {{"total", ms}, {"per_frame", ms / summary.frames}};
  }
  j["stage_ms"] = stages;
  if (realtime) {
    j["latency_ms"] = {{"p50", JsonOrNull(summary.latency_p50_ms.value_or(NAN))},
                       {"p99", JsonOrNull(summary.latency_p99_ms.value_or(NAN))},
                       {"includes", "cut detection, detection, calibration, team, tracking, writing rows (not decode, not rendering)"}};
  } else {
    j["latency_ms"] = nullptr;
  }
  j["sprint_definition"] = {{"speed_mps", o.sprint_speed_mps}, {"min_duration_s", o.sprint_min_duration_s}};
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
  summary.json = j;
  TL_RETURN_IF_ERROR(WriteFileAtomic(dir / "summary.json", j.dump(2) + "\n"));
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
  TL_ASSIGN_OR_RETURN(RunFolder folder, RunFolder::Open(o.out_dir, o.overwrite));
  o.out_dir = folder.staging_dir().string();
  AnalyzeSummary summary;
  const Status run = RunPasses(o, stop, summary);
  if (run) {
    TL_RETURN_IF_ERROR(folder.Publish());
    return summary;
  }
  if (summary.frames == 0) {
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
    error.message += fmt::format(" (and saving the outputs so far failed: {})", saved.error().message);
  }
  return std::unexpected(error);
}

}  // namespace touchline
