#include "touchline/pipeline/track_stage.h"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "touchline/calib/synthetic_pitch.h"

namespace touchline {
namespace {

const cv::Size kSize(640, 360);

Homography Camera(double target_x = 45) {
  return BroadcastHomography({52.5, 68 + 35, -25}, {target_x, 30}, 700, kSize);
}

// Three players at 3 m/s along x; their boxes 1.8 m tall under `h`.
FrameWork Frame(int f, const Homography& h) {
  FrameWork w;
  w.frame.index = f;
  w.frame.time_ms = f * 40.0;
  w.frame.image = cv::Mat(kSize, CV_8UC3, cv::Scalar(60, 140, 60));
  w.detected = true;
  for (int i = 0; i < 3; ++i) {
    const cv::Point2d at(30 + 10 * i + 3.0 * f / 25.0, 20 + 8 * i);
    const cv::Point2d foot = *ProjectToImage(Camera(), at);
    const double height_px = 1.8 / *MetresPerPixel(Camera(), foot);
    w.people.push_back({Box::FromCenter(foot.x, foot.y - height_px / 2, 0.4 * height_px, height_px),
                        0.9f, Role::kPerson, 0});
  }
  w.homography = h;
  w.region = *ComputeValidityRegion(h, kSize, 105, 68);
  return w;
}

TEST(TrackStage, NominalRowsCarryPitchPositionsAndSmoothedSpeeds) {
  auto stage = TrackStage::Create(TrackStageOptions{});
  ASSERT_TRUE(stage) << stage.error().ToString();
  std::map<track_id_t, int> rows_of;
  for (int f = 0; f < 25; ++f) {
    FrameWork w = Frame(f, Camera());
    ASSERT_TRUE((*stage)->Process(w));
    ASSERT_EQ(w.rows.size(), w.row_person.size());
    for (size_t r = 0; r < w.rows.size(); ++r) {
      const TrackingRow& row = w.rows[r];
      ++rows_of[row.track_id];
      EXPECT_EQ(row.frame, f);
      EXPECT_EQ(row.box.x_px,
                w.people[static_cast<size_t>(w.row_person[r])].box.x_px);  // The detection's box.
      ASSERT_TRUE(row.x_m && row.y_m);
      const int i = w.row_person[r];
      EXPECT_NEAR(*row.x_m, 30 + 10 * i + 3.0 * f / 25.0, 0.05);
      EXPECT_NEAR(*row.y_m, 20 + 8 * i, 0.05);
      if (f >= 15) {
        ASSERT_TRUE(row.speed_mps);
        EXPECT_NEAR(*row.speed_mps, 3.0, 0.3);
      }
    }
  }
  EXPECT_EQ(rows_of.size(), 3u);  // One identity per player.
  for (const auto& [id, n] : rows_of) EXPECT_GE(n, 22) << id;
}

TEST(TrackStage, AJumpNoPlayerCanMakeDropsThePositionAndACutStartsNewTracks) {
  auto stage = TrackStage::Create(TrackStageOptions{});
  ASSERT_TRUE(stage);
  std::set<track_id_t> before;
  for (int f = 0; f < 10; ++f) {
    FrameWork w = Frame(f, Camera());
    ASSERT_TRUE((*stage)->Process(w));
    for (const auto& r : w.rows) before.insert(r.track_id);
  }
  // The calibration jumps: the same boxes land about 6 m away on the pitch,
  // 150 m/s in one frame.
  FrameWork jump = Frame(10, Camera(51));
  ASSERT_TRUE((*stage)->Process(jump));
  ASSERT_EQ(jump.rows.size(), 3u);
  for (const auto& r : jump.rows) {
    EXPECT_FALSE(r.x_m) << r.track_id;
    EXPECT_NEAR(r.confidence, 0.45, 1e-6);
  }
  (*stage)->OnCut();
  for (int f = 11; f < 16; ++f) {
    FrameWork w = Frame(f, Camera());
    ASSERT_TRUE((*stage)->Process(w));
    for (const auto& r : w.rows) EXPECT_FALSE(before.count(r.track_id)) << "id reused after a cut";
  }
}

// Real time warms the stage up before the feed: its rows are then exactly
// those of a fresh stage (the warm-up's estimator is its own).
TEST(TrackStage, WarmUpLeavesTheRowsAsTheyWere) {
  auto fresh = TrackStage::Create(TrackStageOptions{});
  auto warmed = TrackStage::Create(TrackStageOptions{});
  ASSERT_TRUE(fresh && warmed);
  ASSERT_TRUE((*warmed)->WarmUp(kSize));
  for (int f = 0; f < 6; ++f) {
    FrameWork a = Frame(f, Camera()), b = Frame(f, Camera());
    ASSERT_TRUE((*fresh)->Process(a));
    ASSERT_TRUE((*warmed)->Process(b));
    ASSERT_EQ(a.rows.size(), b.rows.size()) << f;
    for (size_t r = 0; r < a.rows.size(); ++r) {
      EXPECT_EQ(a.rows[r].track_id, b.rows[r].track_id);
      EXPECT_EQ(a.rows[r].x_m, b.rows[r].x_m);
      EXPECT_EQ(a.rows[r].box.x_px, b.rows[r].box.x_px);
    }
  }
}

TEST(TrackStage, InvalidInputNamesTheField) {
  TrackStageOptions o;
  o.max_player_speed_mps = 0;
  const auto bad = TrackStage::Create(o);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("max_player_speed_mps"), std::string::npos);
  o = {};
  o.speed_smoothing_ms = -1;
  EXPECT_NE(o.Validate().error().message.find("smoothing_window_ms"), std::string::npos);
}

TEST(TrackStage, AGivenCameraMotionMovesThePredictionsAndIsKept) {
  // The camera pans: every box moves 25 px left per frame, more than a box
  // is wide, on a textureless image (the stage's own estimate finds
  // nothing). With the motion given (the calibrate stage's flow fit) the
  // three players keep one identity each, in every frame; without it they
  // do not.
  auto run = [](bool give_motion) {
    auto stage = TrackStage::Create(TrackStageOptions{});
    EXPECT_TRUE(stage);
    std::set<track_id_t> ids;
    size_t rows = 0;
    for (int f = 0; f < 12; ++f) {
      FrameWork w = Frame(0, Camera());
      w.frame.index = f;
      w.frame.time_ms = f * 40.0;
      w.homography.reset();
      w.region.reset();
      for (auto& p : w.people) p.box.x_px -= 25.0 * f;
      const cv::Matx23d pan(1, 0, -25, 0, 1, 0);
      if (give_motion && f > 0) w.camera_motion = pan;
      EXPECT_TRUE((*stage)->Process(w));
      if (give_motion && f > 0) {
        EXPECT_TRUE(w.camera_motion && (*w.camera_motion)(0, 2) == -25.0);  // Kept as given.
      }
      for (const auto& r : w.rows) ids.insert(r.track_id);
      rows += w.rows.size();
    }
    return std::pair(ids.size(), rows);
  };
  const auto [ids, rows] = run(true);
  EXPECT_EQ(ids, 3u);
  EXPECT_EQ(rows, 36u);
  const auto [ids_without, rows_without] = run(false);
  EXPECT_TRUE(ids_without > 3 || rows_without < 36) << ids_without << " " << rows_without;
}

}  // namespace
}  // namespace touchline
