#include "touchline/pipeline/ball_stage.h"

#include <gtest/gtest.h>

#include "touchline/pipeline/analyze_options.h"

namespace touchline {
namespace {

FrameWork Frame(int f, std::vector<Detection> balls) {
  FrameWork w;
  w.frame.index = f;
  w.frame.time_ms = f * 40.0;
  w.frame.image = cv::Mat(240, 320, CV_8UC3, cv::Scalar(50, 140, 60));
  w.balls = std::move(balls);
  return w;
}

Detection Ball(double x, double y, float score = 0.7f) {
  return {Box::FromCenter(x, y, 5, 5), score, Role::kBall, 32};
}

TEST(BallStage, NominalOneTrackFollowsTheBallAndACutStartsANewOne) {
  BallStageOptions o;
  ASSERT_TRUE(o.Validate());
  BallStage stage(MakeGreedyBallTracker(o.tracker.greedy));
  track_id_t id = kInvalidTrackId;
  for (int f = 0; f < 5; ++f) {
    // The ball rolls 6 px a frame; a second, weaker ball-like blob far away.
    FrameWork w = Frame(f, {Ball(100 + 6 * f, 120), Ball(300, 20, 0.3f)});
    w.rows.push_back(TrackingRow{});  // A player row stays first.
    ASSERT_TRUE(stage.Process(w));
    ASSERT_EQ(w.rows.size(), 2u);
    const TrackingRow& ball = w.rows.back();
    EXPECT_EQ(ball.role, Role::kBall);
    EXPECT_EQ(ball.frame, f);
    EXPECT_GE(ball.track_id, kFirstBallTrackId);  // Never a player's id.
    EXPECT_NEAR(ball.foot_px.x, 100 + 6 * f, 1e-9);
    if (f == 0) id = ball.track_id;
    EXPECT_EQ(ball.track_id, id);
  }
  FrameWork none = Frame(5, {});
  ASSERT_TRUE(stage.Process(none));
  EXPECT_TRUE(none.rows.empty());  // The baseline tracker does not predict.
  stage.OnCut();
  FrameWork after = Frame(6, {Ball(136, 120)});
  ASSERT_TRUE(stage.Process(after));
  ASSERT_EQ(after.rows.size(), 1u);
  EXPECT_GT(after.rows[0].track_id, id);
}

TEST(BallStage, InvalidInputNamesTheField) {
  BallStageOptions o;
  o.tracker.kind = BallTrackerKind::kGreedy;
  o.tracker.greedy.max_lost_ms = 0;
  ASSERT_FALSE(o.Validate());
  EXPECT_NE(o.Validate().error().message.find("max_lost"), std::string::npos)
      << o.Validate().error().message;
}

TEST(BallStage, AnalyzeConfigPicksTheTrackerAndTheWindow) {
  AnalyzeOptions o;
  EXPECT_EQ(o.ball_tracker, BallTrackerKind::kKalman);  // The default.
  EXPECT_TRUE(o.ball_window);
  ASSERT_TRUE(ApplyAnalyzeConfig(Json::parse(R"({"ball_tracker": "greedy", "ball_window": false})"),
                                 "cfg.json", &o));
  EXPECT_EQ(o.ball_tracker, BallTrackerKind::kGreedy);
  EXPECT_FALSE(o.ball_window);
  auto bad = ApplyAnalyzeConfig(Json::parse(R"({"ball_tracker": "nearest"})"), "cfg.json", &o);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("ball_tracker"), std::string::npos) << bad.error().message;
  EXPECT_EQ(o.ball_tracker, BallTrackerKind::kGreedy);  // Unchanged.
}

}  // namespace
}  // namespace touchline
