#include "touchline/pipeline/analyze.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <opencv2/imgproc.hpp>

#include "touchline/calib/calibration_file.h"
#include "touchline/calib/synthetic_pitch.h"
#include "touchline/detect/detections_file.h"
#include "touchline/testing/test_data.h"
#include "touchline/track/tracking_table.h"
#include "touchline/util/file.h"
#include "touchline/video/video_writer.h"

namespace touchline {
namespace {

const cv::Size kSize(640, 360);
constexpr int kFrames = 50;
constexpr double kFps = 25.0;

struct Person {
  cv::Point2d start_m;
  cv::Point2d velocity_mps;
  cv::Scalar shirt_bgr;
  int team;  // 0, 1, or -1 for the referee.
};

// Six players of two teams and a referee, moving at known speeds.
std::vector<Person> People() {
  const cv::Scalar red(40, 40, 210), blue(200, 90, 30), yellow(0, 230, 250);
  return {{{30, 20}, {3, 0}, red, 0},      {{35, 35}, {0, 2}, red, 0},
          {{45, 45}, {-2, -1}, red, 0},    {{55, 25}, {-3, 1}, blue, 1},
          {{40, 28}, {1, 1}, blue, 1},     {{60, 40}, {4, 0}, blue, 1},
          {{50, 15}, {1, 0.5}, yellow, -1}};
}

// The synthetic clip: a static broadcast camera over a textured pitch with
// its lines, people drawn as shirt-over-shorts boxes 1.8 m tall, and their
// true boxes as detections. Returns the true homography.
// `camera(f)` gives frame f's homography (default: one static camera).
Homography WriteClip(const std::filesystem::path& dir, std::function<Homography(int)> camera = {}) {
  const Homography h0 = BroadcastHomography({52.5, 68 + 35, -25}, {45, 30}, 700, kSize);
  if (!camera) camera = [h0](int) { return h0; };
  const PitchModel& pitch = DefaultPitchModel();
  const cv::Mat texture = MakePitchTexture(pitch);
  VideoWriterOptions vo;
  vo.fps = kFps;
  auto writer = VideoWriter::Open(dir / "clip.mp4", kSize, vo);
  EXPECT_TRUE(writer) << writer.error().ToString();
  std::vector<FrameDetections> detections;
  for (int f = 0; f < kFrames; ++f) {
    const Homography h = camera(f);
    cv::Mat image = RenderPitchView(texture, pitch, h, kSize);
    FrameDetections fd;
    fd.frame = f;
    fd.time_ms = f * 1000.0 / kFps;
    fd.width_px = kSize.width;
    fd.height_px = kSize.height;
    for (const auto& p : People()) {
      const cv::Point2d at = p.start_m + p.velocity_mps * (f / kFps);
      const cv::Point2d foot = *ProjectToImage(h, at);
      const double height_px = 1.8 / *MetresPerPixel(h, foot);
      const Box box = Box::FromCenter(foot.x, foot.y - height_px / 2, 0.4 * height_px, height_px);
      cv::rectangle(image,
                    cv::Rect(cv::Point(box.x_px, box.y_px),
                             cv::Point(box.Right(), box.y_px + 0.55 * box.h_px)),
                    p.shirt_bgr, cv::FILLED);
      cv::rectangle(image,
                    cv::Rect(cv::Point(box.x_px, box.y_px + 0.55 * box.h_px),
                             cv::Point(box.Right(), box.Bottom())),
                    cv::Scalar(30, 30, 30), cv::FILLED);
      fd.detections.push_back({box, 0.9f, Role::kPerson, 0});
    }
    EXPECT_TRUE(writer->Write(image));
    detections.push_back(fd);
  }
  EXPECT_TRUE(writer->Close());
  EXPECT_TRUE(WriteDetectionsFile(dir / "detections.jsonl", detections));
  Calibration calib;
  calib.image_size_px = kSize;
  calib.homography = camera(0);
  EXPECT_TRUE(SaveCalibration(calib, dir / "calib.json"));
  return camera(0);
}

AnalyzeOptions Options(const std::filesystem::path& dir, AnalyzeMode mode) {
  AnalyzeOptions o;
  o.video = (dir / "clip.mp4").string();
  o.out_dir = (dir / ToString(mode)).string();
  o.mode = mode;
  o.calibration = (dir / "calib.json").string();
  o.detections = (dir / "detections.jsonl").string();
  o.team_fit_samples = 30;
  o.team_fit_min_frames = 5;
  // The detector on every frame: these tests hold every stage to the truth
  // frame by frame. The strided default (10 Hz, boxes carried by flow) has
  // its own test below.
  o.detection_hz = 0;
  return o;
}

void CheckAgainstTruth(const std::filesystem::path& out, AnalyzeMode mode,
                       int min_rows_with_position = kFrames * 6, double max_error_m = 0.5) {
  const auto rows = ReadTrackingCsv(out / "tracks.csv");
  ASSERT_TRUE(rows) << rows.error().ToString();
  const auto people = People();
  // Each true person is matched to the track nearest to it on the pitch.
  std::map<track_id_t, std::map<int, int>> votes;           // track -> person -> rows.
  std::map<track_id_t, std::pair<double, double>> span_ms;  // First and last time with a position.
  double worst_error_m = 0;
  int with_position = 0;
  for (const auto& r : *rows) {
    if (!r.x_m) continue;
    ++with_position;
    int best = -1;
    double best_d = 1e9;
    for (size_t i = 0; i < people.size(); ++i) {
      const cv::Point2d at = people[i].start_m + people[i].velocity_mps * (r.time_ms / 1000.0);
      const double d = std::hypot(*r.x_m - at.x, *r.y_m - at.y);
      if (d < best_d) {
        best_d = d;
        best = static_cast<int>(i);
      }
    }
    worst_error_m = std::max(worst_error_m, best_d);
    auto [it, fresh] = span_ms.try_emplace(r.track_id, r.time_ms, r.time_ms);
    it->second.first = std::min(it->second.first, r.time_ms);
    it->second.second = std::max(it->second.second, r.time_ms);
    ++votes[r.track_id][best];
  }
  EXPECT_GT(with_position, min_rows_with_position);
  // Pitch positions come from the true calibration followed through the
  // clip: within 0.5 m everywhere (the foot point is exact). A clip
  // calibrated from the image alone passes a wider bound (the landmark
  // model's own error, see its caller).
  EXPECT_LT(worst_error_m, max_error_m);
  // One identity per person, no switches: every track is one person.
  std::map<int, std::vector<track_id_t>> tracks_of;
  for (const auto& [id, v] : votes) {
    EXPECT_EQ(v.size(), 1u) << "track " << id << " covers several people";
    tracks_of[v.begin()->first].push_back(id);
  }
  EXPECT_EQ(tracks_of.size(), people.size());
  // Teams: the two shirt colours give two letters; the referee is apart.
  std::map<track_id_t, std::string> team_of;
  std::map<track_id_t, Role> role_of;
  for (const auto& r : *rows) {
    if (r.frame == kFrames - 1) {
      team_of[r.track_id] = r.team;
      role_of[r.track_id] = r.role;
    }
  }
  std::array<std::string, 2> letter;
  for (const auto& [person, ids] : tracks_of) {
    for (track_id_t id : ids) {
      if (!team_of.count(id)) continue;
      if (people[person].team < 0) {
        EXPECT_EQ(role_of[id], Role::kReferee);
        continue;
      }
      EXPECT_EQ(role_of[id], Role::kPlayer);
      std::string& l = letter[people[person].team];
      if (l.empty()) l = team_of[id];
      EXPECT_EQ(team_of[id], l) << "person " << person;
    }
  }
  EXPECT_FALSE(letter[0].empty());
  EXPECT_NE(letter[0], letter[1]);
  // summary.json: frames, calibration, distances and speeds from the truth.
  const auto summary = ReadJsonFile(out / "summary.json");
  ASSERT_TRUE(summary) << summary.error().ToString();
  EXPECT_EQ((*summary)["frames"], kFrames);
  EXPECT_EQ((*summary)["calibrated_frames"], kFrames);
  EXPECT_NEAR((*summary)["duration_s"].get<double>(), kFrames / kFps, 1e-6);
  for (const auto& key : {"fps_processed", "stage_ms", "players", "teams", "latency_ms"}) {
    EXPECT_TRUE(summary->contains(key)) << key;
  }
  if (mode == AnalyzeMode::kRealTime) {
    EXPECT_TRUE((*summary)["latency_ms"]["p50"].is_number());
    EXPECT_GE((*summary)["latency_ms"]["p99"].get<double>(),
              (*summary)["latency_ms"]["p50"].get<double>());
  }
  for (const auto& p : (*summary)["players"]) {
    const track_id_t id = p["track_id"];
    const auto it = votes.find(id);
    if (it == votes.end()) continue;
    const auto& person = people[it->second.begin()->first];
    const double speed = std::hypot(person.velocity_mps.x, person.velocity_mps.y);
    const double seconds = (span_ms[id].second - span_ms[id].first) / 1000.0;
    // Post-match distances come from smoothed positions (within 10 %);
    // real-time ones from raw per-frame positions, whose calibration jitter
    // (a few cm a frame) inflates slow players' distances: within 30 %.
    const double tolerance = mode == AnalyzeMode::kPostMatch ? 0.1 : 0.3;
    EXPECT_NEAR(p["distance_m"].get<double>(), speed * seconds, tolerance * speed * seconds + 0.3)
        << "track " << id;
    EXPECT_EQ(p["sprints"], 0);  // Nobody runs above 7 m/s.
  }
  EXPECT_EQ((*summary)["teams"]["referee_tracks"], 1);
  for (const auto& file :
       {"mot_results.txt", "soccernet_gsr.json", "annotated.mp4", "radar.mp4", "frames.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(out / file)) << file;
  }
  const auto gsr = ReadJsonFile(out / "soccernet_gsr.json");
  ASSERT_TRUE(gsr) << gsr.error().ToString();
  EXPECT_EQ((*gsr)["images"].size(), static_cast<size_t>(kFrames));
  EXPECT_EQ((*gsr)["annotations"].size(), rows->size());
}

TEST(RunAnalyze, NominalSyntheticClipPostMatch) {
  const auto dir = testing::TempDir();
  WriteClip(dir);
  const auto summary = RunAnalyze(Options(dir, AnalyzeMode::kPostMatch));
  ASSERT_TRUE(summary) << summary.error().ToString();
  CheckAgainstTruth(dir / "postmatch", AnalyzeMode::kPostMatch);
}

TEST(RunAnalyze, NominalSyntheticClipRealTime) {
  const auto dir = testing::TempDir();
  WriteClip(dir);
  const auto summary = RunAnalyze(Options(dir, AnalyzeMode::kRealTime));
  ASSERT_TRUE(summary) << summary.error().ToString();
  ASSERT_TRUE(summary->latency_p50_ms);
  CheckAgainstTruth(dir / "realtime", AnalyzeMode::kRealTime);
}

// The default post-match rate: the detector on 10 frames a second, the
// boxes carried by optical flow in between. The synthetic players are flat
// colour boxes, which give flow only their outlines, so fewer frames keep
// every player than with the detector on every frame (about 300 rows with a
// position of 350 here, against 330); positions, identities, teams and
// distances meet the same truth.
TEST(RunAnalyze, StridedDetectionMeetsTheTruth) {
  const auto dir = testing::TempDir();
  WriteClip(dir);
  AnalyzeOptions o = Options(dir, AnalyzeMode::kPostMatch);
  o.detection_hz = 10;
  const auto summary = RunAnalyze(o);
  ASSERT_TRUE(summary) << summary.error().ToString();
  EXPECT_EQ(summary->detector_runs, 20);  // 2 s at 10 Hz.
  EXPECT_GT(summary->carried_boxes, 7 * 20);
  const auto json = ReadJsonFile(dir / "postmatch" / "summary.json");
  ASSERT_TRUE(json);
  EXPECT_NEAR((*json)["detection_hz"].get<double>(), 10.0, 1e-9);
  EXPECT_GT((*json)["realtime_factor"].get<double>(), 0.0);
  EXPECT_EQ((*json)["dropped_frames"], 0);
  CheckAgainstTruth(dir / "postmatch", AnalyzeMode::kPostMatch, kFrames * 11 / 2);
}

// No calibration given: the pipeline finds it from the image of the first
// frame and must then meet the same truth (positions within 0.5 m, every
// frame calibrated). The committed landmark model calibrates this rendered
// pitch (the line search is the fallback), and summary.json says which
// method did (it used to say "pitch lines" whatever calibrated).
TEST(RunAnalyze, NominalSyntheticClipCalibratedFromTheImage) {
  const auto dir = testing::TempDir();
  WriteClip(dir);
  AnalyzeOptions o = Options(dir, AnalyzeMode::kPostMatch);
  o.calibration.clear();
  const auto summary = RunAnalyze(o);
  ASSERT_TRUE(summary) << summary.error().ToString();
  EXPECT_EQ(summary->json["calibration_source"], "landmark model");
  EXPECT_EQ(summary->json["auto_calibration"]["accepted"], 1);
  EXPECT_EQ(summary->json["auto_calibration"]["by_landmark_model"], 1);
  EXPECT_EQ(summary->json["auto_calibration"]["by_pitch_lines"], 0);
  // The calibration is the landmark model's (followed through the clip),
  // not the truth: the worst row may be off by the model's error at the
  // edge of the view, 0.42-0.53 m on this clip (issue 12's target for real
  // frames is a median of 0.6 m), so 0.6 m here.
  CheckAgainstTruth(dir / "postmatch", AnalyzeMode::kPostMatch, kFrames * 6, 0.6);
  // Switched off, nothing is calibrated and no row has a pitch position.
  o.auto_calibration = false;
  o.out_dir = (dir / "off").string();
  o.write_videos = false;
  const auto off = RunAnalyze(o);
  ASSERT_TRUE(off) << off.error().ToString();
  EXPECT_EQ(off->json["calibrated_frames"], 0);
  EXPECT_EQ(off->json["calibration_source"], "none");
}

// A camera cut half-way (the director switches to a tighter view of the
// other half): the cut is found, the old homography does not fit the new
// view, and the pipeline calibrates again from the pitch lines, so every
// frame keeps correct pitch positions.
TEST(RunAnalyze, RecalibratesFromTheImageAfterACut) {
  const auto dir = testing::TempDir();
  const Homography wide = BroadcastHomography({52.5, 68 + 35, -25}, {45, 30}, 700, kSize);
  const Homography tight = BroadcastHomography({50, 68 + 30, -20}, {50, 32}, 900, kSize);
  WriteClip(dir, [&](int f) { return f < kFrames / 2 ? wide : tight; });
  AnalyzeOptions o = Options(dir, AnalyzeMode::kPostMatch);
  o.calibration.clear();
  o.write_videos = false;
  const auto summary = RunAnalyze(o);
  ASSERT_TRUE(summary) << summary.error().ToString();
  EXPECT_EQ(summary->json["cuts"], 1);
  EXPECT_EQ(summary->json["auto_calibration"]["accepted"], 2);
  EXPECT_EQ(summary->json["calibrated_frames"], kFrames);
  const auto rows = ReadTrackingCsv(dir / "postmatch" / "tracks.csv");
  ASSERT_TRUE(rows) << rows.error().ToString();
  int with_position = 0;
  for (const auto& r : *rows) {
    if (!r.x_m) continue;
    ++with_position;
    double best = 1e9;
    for (const auto& p : People()) {
      const cv::Point2d at = p.start_m + p.velocity_mps * (r.time_ms / 1000.0);
      best = std::min(best, std::hypot(*r.x_m - at.x, *r.y_m - at.y));
    }
    // Both shots are calibrated from the image alone. The wide shot: within
    // 0.6 m everywhere. The tight shot is calibrated by the landmark model
    // from 5 landmarks (the 26-epoch model found none there and the line
    // search took it): its lines land within 2 px, but where it shows no
    // line (its edges) the homography extrapolates, and one player there is
    // off by up to 1.05 m (measured).
    const double tolerance_m = r.frame < kFrames / 2 ? 0.6 : 1.2;
    EXPECT_LT(best, tolerance_m) << "frame " << r.frame << " track " << r.track_id;
  }
  EXPECT_GT(with_position, kFrames * 6);
}

TEST(RunAnalyze, InvalidInput) {
  const auto dir = testing::TempDir();
  AnalyzeOptions o;
  o.video = (dir / "missing.mp4").string();
  o.out_dir = (dir / "out").string();
  auto r = RunAnalyze(o);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("missing.mp4"), std::string::npos) << r.error().message;
  // A corrupt video: bytes that are no container.
  ASSERT_TRUE(WriteFileAtomic(dir / "corrupt.mp4", std::string(4096, '\x17')));
  o.video = (dir / "corrupt.mp4").string();
  r = RunAnalyze(o);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("corrupt.mp4"), std::string::npos) << r.error().message;
  o.out_dir.clear();
  EXPECT_NE(RunAnalyze(o).error().message.find("--out"), std::string::npos);
}

// Writes `text` as a config file, loads it into options for a valid video
// and output folder, fills the mode defaults and validates: the status of a
// run with that config.
Status ValidateConfigText(const std::filesystem::path& file, std::string_view text) {
  if (auto w = WriteFileAtomic(file, text); !w) return w;
  AnalyzeOptions o;
  o.video = "v.mp4";
  o.out_dir = "out";
  TL_RETURN_IF_ERROR(LoadAnalyzeConfig(file.string(), &o));
  o.ApplyModeDefaults();
  return o.Validate();
}

// The calibration retry policy's mode defaults (doc/formats.md): post-match
// tries every 12 frames with the line search on the first and every 10th
// failed try; real time every 25 frames with the landmark model alone. A
// value given in the config is kept.
TEST(AnalyzeConfig, CalibrationRetryDefaultsDependOnTheMode) {
  AnalyzeOptions post;
  post.ApplyModeDefaults();
  EXPECT_EQ(post.auto_calibration_interval_frames, 12);
  EXPECT_EQ(post.line_search_every_tries, 10);
  EXPECT_EQ(post.auto_calibration_max_interval_frames, 25);
  AnalyzeOptions live;
  live.mode = AnalyzeMode::kRealTime;
  live.ApplyModeDefaults();
  EXPECT_EQ(live.auto_calibration_interval_frames, 25);
  EXPECT_EQ(live.line_search_every_tries, 0);
  const auto dir = testing::TempDir();
  ASSERT_TRUE(WriteFileAtomic(dir / "c.json", R"({"mode": "realtime", "line_search_every_tries": 3,
                                                  "auto_calibration_interval_frames": 6,
                                                  "auto_calibration_max_interval_frames": 48})"));
  AnalyzeOptions given;
  ASSERT_TRUE(LoadAnalyzeConfig((dir / "c.json").string(), &given));
  given.ApplyModeDefaults();
  EXPECT_EQ(given.line_search_every_tries, 3);
  EXPECT_EQ(given.auto_calibration_interval_frames, 6);
  EXPECT_EQ(given.auto_calibration_max_interval_frames, 48);
  const Status s = ValidateConfigText(dir / "bad.json", R"({"line_search_every_tries": -2})");
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("line_search_every_tries"), std::string::npos);
  const Status g =
      ValidateConfigText(dir / "bad_gap.json", R"({"auto_calibration_max_interval_frames": 0})");
  ASSERT_FALSE(g);
  EXPECT_NE(g.error().message.find("auto_calibration_max_interval_frames"), std::string::npos);
}

// The camera-motion and carry keys of the config reach their stages'
// options; analyze's defaults are 500 corners, followed until half are
// lost, and a 960 px carry width.
TEST(AnalyzeConfig, CameraMotionAndCarryKeys) {
  AnalyzeOptions defaults;
  EXPECT_EQ(defaults.camera_motion.max_corners, 500);
  EXPECT_EQ(defaults.camera_motion.refill_fraction, 0.5);
  EXPECT_EQ(CameraMotionOptions{}.refill_fraction, 1.0);  // `touchline track`: BoT-SORT's.
  EXPECT_EQ(defaults.carry.max_width_px, 960);
  const auto dir = testing::TempDir();
  ASSERT_TRUE(WriteFileAtomic(dir / "cm.json", R"({"camera_motion": {"max_corners": 1000, "max_width_px": 0, "refill_fraction": 1},
                                                   "carry": {"max_width_px": 0, "points_per_box": 12}})"));
  AnalyzeOptions o;
  ASSERT_TRUE(LoadAnalyzeConfig((dir / "cm.json").string(), &o));
  EXPECT_EQ(o.camera_motion.max_corners, 1000);
  EXPECT_EQ(o.camera_motion.max_width_px, 0);
  EXPECT_EQ(o.camera_motion.refill_fraction, 1.0);
  EXPECT_EQ(o.carry.max_width_px, 0);
  EXPECT_EQ(o.carry.points_per_box, 12);
  const Status s = ValidateConfigText(dir / "cm_bad.json", R"({"carry": {"max_width_px": -5}})");
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("max_width_px"), std::string::npos) << s.error().message;
  const Status s2 =
      ValidateConfigText(dir / "cm_bad2.json", R"({"camera_motion": {"refill_fraction": 1.5}})");
  ASSERT_FALSE(s2);
  EXPECT_NE(s2.error().message.find("refill_fraction"), std::string::npos) << s2.error().message;
}

TEST(AnalyzeConfig, InvalidInput) {
  const auto dir = testing::TempDir();
  AnalyzeOptions o;
  ASSERT_TRUE(WriteFileAtomic(dir / "broken.json", "{\"mode\": "));
  auto s = LoadAnalyzeConfig((dir / "broken.json").string(), &o);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("broken.json"), std::string::npos);
  ASSERT_TRUE(WriteFileAtomic(dir / "unknown.json", "{\"tracker\": {\"max_lost_sec\": 3}}"));
  s = LoadAnalyzeConfig((dir / "unknown.json").string(), &o);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("unknown key 'max_lost_sec'"), std::string::npos)
      << s.error().message;
  EXPECT_NE(s.error().message.find("unknown.json.tracker"), std::string::npos) << s.error().message;
  ASSERT_TRUE(WriteFileAtomic(dir / "type.json", "{\"max_player_speed_mps\": \"fast\"}"));
  s = LoadAnalyzeConfig((dir / "type.json").string(), &o);
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("max_player_speed_mps: expected a number"), std::string::npos);
  ASSERT_TRUE(WriteFileAtomic(dir / "mode.json", "{\"mode\": \"live\"}"));
  EXPECT_FALSE(LoadAnalyzeConfig((dir / "mode.json").string(), &o));
  ASSERT_TRUE(WriteFileAtomic(
      dir / "good.json",
      "{\"mode\": \"realtime\", \"tracker\": {\"kind\": \"sort\"}, \"sprint_speed_mps\": 6.5}"));
  ASSERT_TRUE(LoadAnalyzeConfig((dir / "good.json").string(), &o));
  EXPECT_EQ(o.mode, AnalyzeMode::kRealTime);
  EXPECT_EQ(o.tracker.kind, TrackerKind::kSort);
  EXPECT_EQ(o.sprint_speed_mps, 6.5);
  o.video = "x.mp4";
  o.out_dir = "out";
  o.max_player_speed_mps = -1;
  EXPECT_NE(o.Validate().error().message.find("max_player_speed_mps"), std::string::npos);
}

TEST(AnalyzeCommand, UsageAndErrors) {
  auto r = testing::RunTouchline("analyze");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  r = testing::RunTouchline(
      "analyze /nonexistent/clip.mp4 --out /tmp/touchline_analyze_test_out --mode live");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--mode"), std::string::npos) << r.err;
  r = testing::RunTouchline("analyze /nonexistent/clip.mp4 --out /tmp/touchline_analyze_test_out");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/clip.mp4"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace touchline
