// Tests of the time-series parts: pose.csv, One Euro smoothing, stride
// frequency, per-player summaries, the fatigue index and kicks.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "touchline/pose/player_biomechanics.h"
#include "touchline/pose/pose_smoothing.h"
#include "touchline/pose/pose_table.h"
#include "touchline/util/random.h"

namespace touchline {
namespace {

using K = CocoKeypoint;
constexpr double kPi = std::numbers::pi;

// A running player seen side-on: box 120 px tall moving right at 100 px/s,
// legs swinging at `stride_hz`, trunk leaning `lean_deg` forwards, arms
// swinging +-`arm_deg` about the trunk.
PoseKeypoints Runner(double t_ms, double stride_hz, double lean_deg, double arm_deg,
                     track_id_t id = 1) {
  PoseKeypoints p;
  p.frame = static_cast<frame_index_t>(std::lround(t_ms / 40));
  p.time_ms = t_ms;
  p.track_id = id;
  const double x = 100 + 0.1 * t_ms;
  p.box = {x - 30, 100, 60, 120};
  p.reliable = true;
  const double phase = 2 * kPi * stride_hz * t_ms / 1000;
  const double lean = lean_deg * kPi / 180;
  const Point2 hip{x, 160};
  const Point2 shoulder{hip.x + 45 * std::sin(lean), hip.y - 45 * std::cos(lean)};
  auto set = [&](K k, Point2 q) { p[k] = {q.x, q.y, 0.9}; };
  set(K::kNose, {shoulder.x + 5, shoulder.y - 15});
  set(K::kLeftShoulder, {shoulder.x + 2, shoulder.y});
  set(K::kRightShoulder, {shoulder.x - 2, shoulder.y});
  set(K::kLeftHip, {hip.x + 1, hip.y});
  set(K::kRightHip, {hip.x - 1, hip.y});
  for (int side = 0; side < 2; ++side) {
    const double s = side == 0 ? 1 : -1;
    const double leg = 0.5 * std::sin(phase) * s;  // radians from vertical
    const Point2 knee{hip.x + 28 * std::sin(leg), hip.y + 28 * std::cos(leg)};
    // Knee flexion 0.3..0.8 rad, once per stride.
    const double flex = 0.3 + 0.25 * (1 + s * std::cos(phase));
    const Point2 ankle{knee.x + 30 * std::sin(leg - flex), knee.y + 30 * std::cos(leg - flex)};
    const double arm = -s * arm_deg * kPi / 180 * std::sin(phase) + lean;
    const Point2 elbow{shoulder.x + 25 * std::sin(arm), shoulder.y + 25 * std::cos(arm)};
    set(side == 0 ? K::kLeftKnee : K::kRightKnee, knee);
    set(side == 0 ? K::kLeftAnkle : K::kRightAnkle, ankle);
    set(side == 0 ? K::kLeftElbow : K::kRightElbow, elbow);
  }
  double sum = 0;
  int n = 0;
  for (const auto& k : p.keypoints) {
    if (k.score > 0) {
      sum += k.score;
      ++n;
    }
  }
  p.score = sum / n;
  return p;
}

TEST(PoseCsv, RoundTrip) {
  PoseKeypoints p = Runner(440, 1.5, 10, 30, 7);
  p[K::kLeftEye] = {1.25, 2.5, 0.125};
  const std::string text = FormatPoseCsvHeader() + FormatPoseCsvRow(p);
  auto back = ParsePoseCsv(text);
  ASSERT_TRUE(back) << back.error().ToString();
  ASSERT_EQ(back->size(), 1u);
  const PoseKeypoints& q = (*back)[0];
  EXPECT_EQ(q.frame, p.frame);
  EXPECT_EQ(q.track_id, 7);
  EXPECT_NEAR(q.time_ms, 440, 1e-9);
  EXPECT_TRUE(q.reliable);
  EXPECT_NEAR(q.box.h_px, 120, 1e-9);
  for (int k = 0; k < kNumCocoKeypoints; ++k) {
    EXPECT_NEAR(q.keypoints[k].x_px, p.keypoints[k].x_px, 0.005);
    EXPECT_NEAR(q.keypoints[k].y_px, p.keypoints[k].y_px, 0.005);
    EXPECT_NEAR(q.keypoints[k].score, p.keypoints[k].score, 5e-5);
  }
  EXPECT_EQ(PoseCsvColumns().size(), 9u + 3 * 17);
  EXPECT_EQ(PoseCsvColumns()[9], "nose_x_px");
  EXPECT_EQ(PoseCsvColumns().back(), "right_ankle_score");
}

TEST(PoseCsv, InvalidInput) {
  const std::string header = FormatPoseCsvHeader();
  std::string row = FormatPoseCsvRow(Runner(0, 1, 0, 0));
  // Missing column.
  auto missing = ParsePoseCsv("frame,time_ms\n1,2\n", "pose.csv");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("track_id"), std::string::npos) << missing.error().message;
  // A score above 1 names the line and the column.
  std::string bad = row;
  bad.replace(bad.rfind(','), std::string::npos, ",1.5\n");
  auto score = ParsePoseCsv(header + row + bad, "pose.csv");
  ASSERT_FALSE(score);
  EXPECT_NE(score.error().message.find("pose.csv:3"), std::string::npos) << score.error().message;
  EXPECT_NE(score.error().message.find("right_ankle_score"), std::string::npos);
  // Not a number; a reliable flag that is not 0/1; a negative frame.
  std::string nan_row = row;
  nan_row.replace(nan_row.find(',') + 1, 0, "x");
  EXPECT_FALSE(ParsePoseCsv(header + nan_row));
  EXPECT_FALSE(ParsePoseCsv(header + "-1" + row.substr(row.find(','))));
  EXPECT_FALSE(ReadPoseCsv("/nonexistent/pose.csv"));
  // A position that is not finite.
  std::string inf_row = row;
  const size_t nose_x = [&] {
    size_t pos = 0;
    for (int i = 0; i < 9; ++i) pos = inf_row.find(',', pos) + 1;
    return pos;
  }();
  inf_row.replace(nose_x, inf_row.find(',', nose_x) - nose_x, "inf");
  auto inf = ParsePoseCsv(header + inf_row, "pose.csv");
  ASSERT_FALSE(inf);
  EXPECT_NE(inf.error().message.find("nose"), std::string::npos) << inf.error().message;
}

TEST(SmoothPoseTrack, RemovesJitterAndKeepsTheMotion) {
  // A running player with 3 px of per-frame jitter: smoothing brings the
  // keypoints closer to the clean ones, and a slow-moving knee keeps its
  // path.
  std::mt19937_64& rng = GlobalRng();
  std::normal_distribution<double> noise(0, 3);
  std::vector<PoseKeypoints> clean, noisy;
  for (int i = 0; i < 100; ++i) {
    clean.push_back(Runner(40.0 * i, 1.4, 8, 30));
    PoseKeypoints n = clean.back();
    for (auto& k : n.keypoints) {
      if (k.score <= 0) continue;
      k.x_px += noise(rng);
      k.y_px += noise(rng);
    }
    noisy.push_back(n);
  }
  auto err = [&](const std::vector<PoseKeypoints>& v) {
    double e = 0;
    int n = 0;
    for (size_t i = 5; i + 5 < v.size(); ++i) {
      for (int k = 0; k < kNumCocoKeypoints; ++k) {
        if (clean[i].keypoints[k].score <= 0) continue;
        e += std::hypot(v[i].keypoints[k].x_px - clean[i].keypoints[k].x_px,
                        v[i].keypoints[k].y_px - clean[i].keypoints[k].y_px);
        ++n;
      }
    }
    return e / n;
  };
  std::vector<PoseKeypoints> smoothed = noisy;
  ASSERT_TRUE(SmoothPoseTrack(smoothed, PoseSmoothingOptions{}));
  EXPECT_LT(err(smoothed), 0.7 * err(noisy));
  // The causal pass lags the swinging legs (a first-order filter's phase
  // lag at 1.4 Hz), so it is worse than the zero-phase pair.
  std::vector<PoseKeypoints> causal = noisy;
  PoseSmoothingOptions o;
  o.zero_phase = false;
  ASSERT_TRUE(SmoothPoseTrack(causal, o));
  EXPECT_LT(err(smoothed), err(causal));
}

TEST(SmoothPoseTrack, GapsAndInvalidInput) {
  std::vector<PoseKeypoints> v = {Runner(0, 1, 0, 0), Runner(40, 1, 0, 0), Runner(1000, 1, 0, 0)};
  v[1][K::kNose].score = 0.1;
  const double raw = v[1][K::kNose].x_px;
  ASSERT_TRUE(SmoothPoseTrack(v, PoseSmoothingOptions{}));
  EXPECT_EQ(v[1][K::kNose].x_px, raw);  // Low score: left as it was.
  // After a gap longer than max_gap_ms the filter restarts: the lone pose
  // keeps its own coordinates.
  const PoseKeypoints lone = Runner(1000, 1, 0, 0);
  EXPECT_NEAR(v[2][K::kLeftKnee].x_px, lone[K::kLeftKnee].x_px, 1e-9);
  std::vector<PoseKeypoints> unsorted = {Runner(40, 1, 0, 0), Runner(0, 1, 0, 0)};
  EXPECT_FALSE(SmoothPoseTrack(unsorted, PoseSmoothingOptions{}));
  PoseSmoothingOptions bad;
  bad.min_cutoff_hz = 0;
  EXPECT_FALSE(SmoothPoseTrack(v, bad));
}

TEST(StrideFrequencyHz, SineOfKnownFrequency) {
  for (double f : {1.2, 1.5, 1.9}) {
    std::vector<double> t, s;
    for (int i = 0; i < 75; ++i) {  // 3 s at 25 fps.
      t.push_back(40.0 * i);
      s.push_back(0.3 * std::sin(2 * kPi * f * 0.04 * i + 0.3) + 0.02);
    }
    auto hz = StrideFrequencyHz(t, s);
    ASSERT_TRUE(hz);
    // One stride = two zero crossings (two steps).
    EXPECT_NEAR(*hz, f, 0.05) << f;
  }
  // A flat or too short signal has no stride.
  EXPECT_FALSE(StrideFrequencyHz({0, 40, 80, 120}, {0.01, 0.0, 0.01, 0.0}));
  EXPECT_FALSE(StrideFrequencyHz({0, 40}, {1, -1}));
}

TEST(AnalyzeBiomechanics, RunnerSummaryAndFatigue) {
  // 60 s of a runner at 1.5 Hz whose trunk lean grows from 6 to 9 deg: the
  // fatigue index over the first and last sixth is ~9/6.
  std::vector<PoseKeypoints> poses;
  for (int i = 0; i < 1500; ++i) {
    const double t = 40.0 * i;
    poses.push_back(Runner(t, 1.5, 6 + 3 * t / 60000, 30));
  }
  std::vector<TrackingRow> rows;
  for (const auto& p : poses) {
    TrackingRow r;
    r.frame = p.frame;
    r.time_ms = p.time_ms;
    r.track_id = 1;
    r.role = Role::kPlayer;
    r.team = "A";
    r.box = p.box;
    rows.push_back(r);
  }
  auto report = AnalyzeBiomechanics(poses, rows, {}, BiomechanicsRunOptions{});
  ASSERT_TRUE(report) << report.error().ToString();
  ASSERT_EQ(report->players.size(), 1u);
  const PlayerBiomechanics& pb = report->players[0];
  EXPECT_EQ(pb.samples, 1500);
  EXPECT_EQ(pb.team, "A");
  EXPECT_EQ(pb.role, Role::kPlayer);
  ASSERT_TRUE(pb.stride_frequency_hz);
  EXPECT_NEAR(*pb.stride_frequency_hz, 1.5, 0.05);
  ASSERT_TRUE(pb.arm_swing_amplitude_deg);
  EXPECT_NEAR(*pb.arm_swing_amplitude_deg, 30, 2.0);
  ASSERT_TRUE(pb.trunk_lean_deg);
  EXPECT_NEAR(*pb.trunk_lean_deg, 7.5, 0.2);
  ASSERT_TRUE(pb.fatigue) << pb.fatigue_note;
  // Early window 0-10 s: mean lean 6.25; late 50-60 s: 8.75.
  EXPECT_NEAR(pb.fatigue->value, 8.75 / 6.25, 0.02);
  EXPECT_GT(pb.fatigue->standard_error, 0);
  EXPECT_LT(pb.fatigue->standard_error, 0.05);
  EXPECT_EQ(pb.fatigue->early_seconds, 10);
  // Knee angular velocity: the knee bends and straightens once per stride.
  double max_w = 0;
  for (const auto& s : report->samples) {
    if (s.knee_velocity_left_dps) max_w = std::max(max_w, std::abs(*s.knee_velocity_left_dps));
  }
  // Flexion 0.3 + 0.25 (1 + cos(2 pi 1.5 t)) rad: peak rate 0.25 x 2 pi x
  // 1.5 rad/s = 135 deg/s (central differences at 25 fps read ~2 % low).
  EXPECT_NEAR(max_w, 135, 10);
  // Explicit windows that hold no data give a note, not an index.
  BiomechanicsRunOptions o;
  o.fatigue.early_s = {{0, 900}};
  o.fatigue.late_s = {{4500, 5400}};
  auto match = AnalyzeBiomechanics(poses, rows, {}, o);
  ASSERT_TRUE(match);
  EXPECT_FALSE(match->players[0].fatigue);
  EXPECT_NE(match->players[0].fatigue_note.find("too few seconds"), std::string::npos);
  BiomechanicsRunOptions bad;
  bad.fatigue.early_s = {{10, 5}};
  EXPECT_FALSE(AnalyzeBiomechanics(poses, rows, {}, bad));
  // A file row per sample.
  const std::string header = FormatBiomechanicsCsvHeader(),
                    line = FormatBiomechanicsCsvRow(report->samples[0]);
  EXPECT_EQ(std::count(header.begin(), header.end(), ','),
            std::count(line.begin(), line.end(), ','));
}

TEST(AnalyzeBiomechanics, KickAtABallSpeedPeakNearTheFoot) {
  // A top-down camera, 10 px per metre. The ball rolls at 1 m/s beside the
  // kicker's right ankle, then leaves at 20 m/s towards the right goal; a
  // goalkeeper stands in that goal.
  auto h = Homography::FromImageFromPitch(cv::Matx33d(10, 0, 0, 0, 10, 0, 0, 0, 1));
  ASSERT_TRUE(h);
  std::map<frame_index_t, Homography> hs;
  std::vector<PoseKeypoints> poses;
  std::vector<TrackingRow> rows;
  for (int i = 0; i < 50; ++i) {
    const double t = 40.0 * i;
    hs[i] = *h;
    // Kicker at (80 m, 34 m), standing; right ankle at the ball at frame 25.
    PoseKeypoints k = Runner(t, 0.01, 5, 0, 1);
    k.frame = i;
    const double fx = 800, fy = 340;
    for (auto& kp : k.keypoints) {
      kp.x_px += fx - (k.box.x_px + 30);
      kp.y_px += fy - (k.box.y_px + 120);
    }
    k.box = {fx - 30, fy - 120, 60, 120};
    k[K::kRightAnkle] = {fx + 4, fy, 0.9};
    k[K::kLeftAnkle] = {fx - 4, fy - 2, 0.9};
    poses.push_back(k);
    TrackingRow kr;
    kr.frame = i;
    kr.time_ms = t;
    kr.track_id = 1;
    kr.role = Role::kPlayer;
    kr.team = "A";
    kr.box = k.box;
    kr.x_m = 80 + 0.002 * t;  // Walking forward at 2 m/s.
    kr.y_m = 34;
    rows.push_back(kr);
    TrackingRow gk = kr;
    gk.track_id = 2;
    gk.role = Role::kGoalkeeper;
    gk.team = "B";
    gk.x_m = 104;
    gk.y_m = 34;
    rows.push_back(gk);
    TrackingRow b;
    b.frame = i;
    b.time_ms = t;
    b.track_id = 1000000;
    b.role = Role::kBall;
    const double bx = i <= 25 ? 80.4 - 0.001 * (25 - i) * 40 : 80.4 + 0.02 * (t - 1000);
    b.x_m = bx;
    b.y_m = 34;
    b.foot_px = {bx * 10, 340};
    rows.push_back(b);
  }
  auto report = AnalyzeBiomechanics(poses, rows, hs, BiomechanicsRunOptions{});
  ASSERT_TRUE(report) << report.error().ToString();
  ASSERT_EQ(report->kicks.size(), 1u);
  const KickAnalysis& kick = report->kicks[0];
  EXPECT_NEAR(kick.time_ms, 1000, 80);
  EXPECT_EQ(kick.track_id, 1);
  EXPECT_EQ(kick.kicking_leg, "right");
  EXPECT_NEAR(kick.ball_speed_after_mps, 20, 1);
  ASSERT_TRUE(kick.plant_foot_distance_m);
  EXPECT_NEAR(*kick.plant_foot_distance_m, 0.8, 0.2);
  ASSERT_TRUE(kick.approach_angle_deg);
  EXPECT_LT(*kick.approach_angle_deg, 5);
  EXPECT_TRUE(kick.towards_goal);
  ASSERT_TRUE(kick.goalkeeper);
  EXPECT_EQ(kick.goalkeeper->track_id, 2);
}

}  // namespace
}  // namespace touchline
