#include "touchline/pipeline/ball_tracking_eval.h"

#include <gtest/gtest.h>

#include "touchline/testing/test_data.h"

namespace touchline {
namespace {

// The SoccerTrack sample (750 frames, the ball in every one) in two halves:
// the floors below were chosen on frames 1-375 with seed 1 (greedy recall
// 0.584 / precision 0.961, kalman 0.811 / 0.813) and are checked on frames
// 376-750 with seed 2, data and noise the defaults were not tuned on.
BallEvalReport RunBoth(long long first, long long last, std::uint64_t seed) {
  SoccerTrackBallEvalOptions o;
  o.bbdf_path = testing::RequireData("soccertrack-samples/sample_bbdf.csv").string();
  o.first_frame = first;
  o.last_frame = last;
  o.seed = seed;
  o.ball.miss_rate = 0.2;
  o.ball.jitter_px = 1.0;
  o.ball.seed = seed * 2 + 1;
  o.players.miss_rate = 0.1;
  o.players.seed = seed * 2 + 2;
  BallTrackerOptions greedy, kalman;
  greedy.kind = BallTrackerKind::kGreedy;
  kalman.kind = BallTrackerKind::kKalman;
  auto r = EvaluateBallTrackersOnSoccerTrack(o, {{"greedy", greedy}, {"kalman", kalman}});
  EXPECT_TRUE(r.has_value()) << r.error().ToString();
  return r ? *r : BallEvalReport{};
}

TEST(BallTrackingEval, KalmanBeatsGreedyRecallOnHeldOutSoccerTrackFrames) {
  const BallEvalReport r = RunBoth(376, 750, 2);
  ASSERT_EQ(r.trackers.size(), 2u);
  const auto& greedy = r.trackers[0];
  const auto& kalman = r.trackers[1];
  EXPECT_EQ(greedy.truth_frames, 375);
  EXPECT_EQ(kalman.frames, 375);
  // The detections alone find the ball in fewer frames than either floor.
  EXPECT_LT(r.detection_recall, 0.7);
  EXPECT_GE(kalman.recall, 0.75);
  EXPECT_GE(kalman.recall, greedy.recall + 0.15);
  EXPECT_GE(kalman.precision, 0.75);
  EXPECT_GT(kalman.predicted_true_positives, 0);  // Gap filling contributes.
  // The greedy tracker only outputs detections.
  EXPECT_EQ(greedy.predicted_outputs, 0);
}

TEST(BallTrackingEval, BadInputNamesTheProblem) {
  SoccerTrackBallEvalOptions o;
  BallTrackerOptions k;
  auto none = EvaluateBallTrackersOnSoccerTrack(o, {{"kalman", k}});
  ASSERT_FALSE(none.has_value());
  EXPECT_NE(none.error().message.find("bbdf"), std::string::npos);
  o.bbdf_path = "/nonexistent/bbdf.csv";
  auto missing = EvaluateBallTrackersOnSoccerTrack(o, {{"kalman", k}});
  ASSERT_FALSE(missing.has_value());
  EXPECT_NE(missing.error().message.find("/nonexistent/bbdf.csv"), std::string::npos);
  o.bbdf_path = testing::RequireData("soccertrack-samples/sample_bbdf.csv").string();
  o.first_frame = 800;
  o.last_frame = 900;
  auto empty = EvaluateBallTrackersOnSoccerTrack(o, {{"kalman", k}});
  ASSERT_FALSE(empty.has_value());
  EXPECT_NE(empty.error().message.find("no ball"), std::string::npos);
  o.first_frame = 10;
  o.last_frame = 5;
  EXPECT_FALSE(EvaluateBallTrackersOnSoccerTrack(o, {{"kalman", k}}).has_value());
  o.last_frame = 0;
  o.occlusion_miss_rate = 2;
  auto bad = EvaluateBallTrackersOnSoccerTrack(o, {{"kalman", k}});
  ASSERT_FALSE(bad.has_value());
  EXPECT_NE(bad.error().message.find("occlusion_miss_rate"), std::string::npos);
}

}  // namespace
}  // namespace touchline
