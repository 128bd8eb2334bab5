#include "touchline/track/ball_tracker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "touchline/detect/detector.h"

namespace touchline {
namespace {

Detection Ball(double cx, double cy, float score = 0.8f) {
  return {Box::FromCenter(cx, cy, 6, 6), score, Role::kBall, 0};
}
Detection Person(double foot_x, double foot_y, double h = 60) {
  return {Box{foot_x - 10, foot_y - h, 20, h}, 0.9f, Role::kPlayer, 0};
}

std::optional<TrackingRow> Step(BallTracker& t, int frame, const std::vector<Detection>& balls,
                                const std::vector<Detection>& people = {}) {
  BallFrame f;
  f.frame = frame;
  f.time_ms = frame * 40.0;
  f.balls = balls;
  f.people = people;
  auto r = t.Update(f);
  EXPECT_TRUE(r.has_value()) << r.error().ToString();
  return r ? *r : std::nullopt;
}

std::unique_ptr<BallTracker> Kalman(KalmanBallOptions o = {}, Detector* window = nullptr) {
  BallTrackerOptions opt;
  opt.kind = BallTrackerKind::kKalman;
  opt.kalman = o;
  auto t = CreateBallTracker(opt, window);
  EXPECT_TRUE(t.has_value());
  return std::move(*t);
}

TEST(GreedyBallTracker, NearestPlausibleDetectionAndNewTrackAfterAJump) {
  GreedyBallOptions o;  // max_jump_px 120.
  auto t = MakeGreedyBallTracker(o);
  auto a = Step(*t, 0, {Ball(100, 100, 0.5f), Ball(400, 100, 0.9f)});
  ASSERT_TRUE(a);
  EXPECT_NEAR(a->foot_px.x, 400, 1e-9);  // Not active: the best score.
  EXPECT_EQ(a->track_id, kFirstBallTrackId);
  auto b = Step(*t, 1, {Ball(100, 100, 0.9f), Ball(410, 100, 0.3f)});
  ASSERT_TRUE(b);
  EXPECT_NEAR(b->foot_px.x, 410, 1e-9);  // Active: the nearest within reach.
  EXPECT_EQ(b->track_id, kFirstBallTrackId);
  // Nothing in reach: no ball this frame, same track continues later.
  EXPECT_FALSE(Step(*t, 2, {Ball(700, 100)}));
  // After max_lost_ms (500 ms) without a ball the far detection starts a new track.
  auto c = Step(*t, 20, {Ball(700, 100)});
  ASSERT_TRUE(c);
  EXPECT_EQ(c->track_id, kFirstBallTrackId + 1);
}

TEST(KalmanBallTracker, ConstantVelocityGapIsFilledWithinBoundsAndMarkedPredicted) {
  auto t = Kalman();
  // 10 px per 40 ms frame to the right (250 px/s), frames 0..9 seen, 10..14 missed.
  for (int f = 0; f < 10; ++f) Step(*t, f, {Ball(100 + 10.0 * f, 200)});
  for (int f = 10; f < 15; ++f) {
    auto r = Step(*t, f, {});
    ASSERT_TRUE(r) << f;
    EXPECT_FALSE(r->visible);
    // Friction slows it a little; within a few pixels of the straight line.
    EXPECT_NEAR(r->foot_px.x, 100 + 10.0 * f, 4.0) << f;
    EXPECT_NEAR(r->foot_px.y, 200, 1.0);
  }
  auto back = Step(*t, 15, {Ball(250, 200)});
  ASSERT_TRUE(back);
  EXPECT_TRUE(back->visible);
  EXPECT_EQ(back->track_id, kFirstBallTrackId);
  // Gap filling is bounded: nothing after max_predict_ms (600 ms = 15 frames).
  KalmanBallOptions o;
  int predicted = 0;
  for (int f = 16; f < 40; ++f) predicted += Step(*t, f, {}).has_value();
  EXPECT_EQ(predicted, static_cast<int>(o.max_predict_ms / 40.0));
}

TEST(KalmanBallTracker, NoTeleportingAndAmbiguityKeepsTheConsistentTrack) {
  auto t = Kalman();
  for (int f = 0; f < 10; ++f) Step(*t, f, {Ball(100 + 10.0 * f, 200)});
  // A higher-scored false ball far away appears in every frame from now on,
  // next to the true one: the output stays on the true trajectory.
  for (int f = 10; f < 20; ++f) {
    auto r = Step(*t, f, {Ball(900, 600, 0.95f), Ball(100 + 10.0 * f, 200, 0.6f)});
    ASSERT_TRUE(r);
    EXPECT_NEAR(r->foot_px.x, 100 + 10.0 * f, 1e-6) << f;
  }
  // A lone detection 800 px away 40 ms after the ball (20000 px/s) is not
  // the ball: the output is the prediction.
  t = Kalman();
  for (int f = 0; f < 20; ++f) Step(*t, f, {Ball(100 + 10.0 * f, 200)});
  auto r = Step(*t, 20, {Ball(900, 600, 0.95f)});
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->visible);
  EXPECT_NEAR(r->foot_px.x, 300, 5.0);
}

TEST(KalmanBallTracker, AFixedLookAlikeLosesToTheMovingBall) {
  auto t = Kalman();
  // A look-alike at (500, 400) detected in every frame with a high score; the
  // ball moving 6 px per frame, missed every third frame. Both start together.
  int on_ball = 0, late_frames = 0;
  for (int f = 0; f < 100; ++f) {
    std::vector<Detection> balls = {Ball(500, 400, 0.9f)};
    const double x = 100 + 6.0 * f;
    if (f % 3 != 2) balls.push_back(Ball(x, 200, 0.6f));
    auto r = Step(*t, f, balls);
    if (f < 50 || !r) continue;  // After the look-alike has sat still for 1 s.
    ++late_frames;
    on_ball += std::abs(r->foot_px.x - x) < 8 && std::abs(r->foot_px.y - 200) < 8;
  }
  EXPECT_EQ(late_frames, 50);
  EXPECT_GE(on_ball, 48);
}

TEST(KalmanBallTracker, BallHiddenAtAPlayersFeetFollowsThePlayer) {
  auto t = Kalman();
  // The ball rolls slowly to a player's feet (the player at x 200, foot y 260).
  for (int f = 0; f < 10; ++f) Step(*t, f, {Ball(150 + 5.0 * f, 255)}, {Person(200, 260)});
  // Hidden: the player dribbles it away at 8 px per frame for 30 frames (1.2 s,
  // past max_predict_ms but within possession_max_ms).
  for (int f = 10; f < 40; ++f) {
    const double foot_x = 200 + 8.0 * (f - 9);
    auto r = Step(*t, f, {}, {Person(foot_x, 260)});
    ASSERT_TRUE(r) << f;
    EXPECT_FALSE(r->visible);
    EXPECT_NEAR(r->foot_px.x, foot_x - 5.0, 6.0) << f;  // At the offset where it was lost.
  }
}

TEST(KalmanBallTracker, PitchSpeedFromTheHomography) {
  auto t = Kalman();
  // 10 px per metre, origin at the image origin: 10 px per 40 ms = 25 m/s.
  auto hr = Homography::FromImageFromPitch(cv::Matx33d(10, 0, 0, 0, 10, 0, 0, 0, 1));
  ASSERT_TRUE(hr.has_value());
  const Homography h = *hr;
  std::optional<TrackingRow> last;
  for (int f = 0; f < 12; ++f) {
    BallFrame bf;
    bf.frame = f;
    bf.time_ms = f * 40.0;
    const std::vector<Detection> balls = {Ball(100 + 10.0 * f, 200)};
    bf.balls = balls;
    bf.homography = h;
    auto r = t->Update(bf);
    ASSERT_TRUE(r.has_value());
    last = *r;
  }
  ASSERT_TRUE(last && last->speed_mps && last->x_m);
  EXPECT_NEAR(*last->x_m, (100 + 110.0) / 10.0, 1e-6);
  EXPECT_NEAR(*last->speed_mps, 25.0, 1.5);
}

// A window detector that sees the ball at a fixed frame position (given in
// frame pixels through the crop it is shown).
class FakeWindowDetector final : public Detector {
 public:
  explicit FakeWindowDetector(const cv::Mat* frame, Point2 ball) : frame_(frame), ball_(ball) {}
  Result<std::vector<Detection>> Detect(const cv::Mat& crop) override {
    ++calls;
    // Where is the crop in the frame? (it is a view into it)
    cv::Size whole;
    cv::Point ofs;
    crop.locateROI(whole, ofs);
    const double x = ball_.x - ofs.x, y = ball_.y - ofs.y;
    if (x < 0 || y < 0 || x >= crop.cols || y >= crop.rows) return std::vector<Detection>{};
    return std::vector<Detection>{Ball(x, y, 0.7f)};
  }
  const ModelCard& Card() const override { return card_; }
  ModelLayout Layout() const override { return ModelLayout::kYolox; }
  cv::Size InputSize() const override { return {320, 320}; }
  const DetectorTiming& LastTiming() const override { return timing_; }
  int calls = 0;
  Point2 ball_;

 private:
  const cv::Mat* frame_;
  ModelCard card_;
  DetectorTiming timing_;
};

TEST(KalmanBallTracker, DetectionWindowFindsTheBallTheFrameDetectorMissed) {
  cv::Mat frame(1080, 1920, CV_8UC3, cv::Scalar(40, 120, 40));
  FakeWindowDetector window(&frame, {0, 0});
  auto t = Kalman({}, &window);
  auto step = [&](int f, const std::vector<Detection>& balls) {
    BallFrame bf;
    bf.frame = f;
    bf.time_ms = f * 40.0;
    bf.balls = balls;
    bf.image = &frame;
    auto r = t->Update(bf);
    EXPECT_TRUE(r.has_value());
    return r ? *r : std::nullopt;
  };
  for (int f = 0; f < 5; ++f) step(f, {Ball(1000 + 10.0 * f, 500)});
  EXPECT_EQ(window.calls, 0);  // The frame detections fit: no window.
  window.ball_ = {1050, 500};
  auto r = step(5, {});
  EXPECT_EQ(window.calls, 1);
  EXPECT_EQ(t->WindowPasses(), 1);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->visible);
  EXPECT_NEAR(r->foot_px.x, 1050, 1e-6);  // Mapped back from the crop.
  EXPECT_NEAR(r->foot_px.y, 500, 1e-6);
}

TEST(KalmanBallTracker, BadInputIsAnErrorNamingIt) {
  auto t = Kalman();
  Step(*t, 5, {Ball(10, 10)});
  BallFrame back;
  back.time_ms = 0;  // Before frame 5's 200 ms.
  auto r = t->Update(back);
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("before the previous frame"), std::string::npos)
      << r.error().message;
  const std::vector<Detection> nan = {Ball(std::nan(""), 10)};
  BallFrame bad;
  bad.time_ms = 400;
  bad.balls = nan;
  auto r2 = t->Update(bad);
  ASSERT_FALSE(r2.has_value());
  EXPECT_NE(r2.error().message.find("non-finite"), std::string::npos);
}

TEST(BallTrackerOptions, ValidateNamesTheField) {
  BallTrackerOptions o;
  o.kalman.max_hypotheses = 0;
  auto s = o.Validate();
  ASSERT_FALSE(s.has_value());
  EXPECT_NE(s.error().message.find("max_hypotheses"), std::string::npos);
  o = {};
  o.kalman.max_predict_ms = 5000;  // > max_lost_ms.
  s = o.Validate();
  ASSERT_FALSE(s.has_value());
  EXPECT_NE(s.error().message.find("max_predict_ms"), std::string::npos);
  o = {};
  o.kalman.window_width_px = 300;
  EXPECT_FALSE(o.Validate().has_value());
  o = {};
  o.kind = BallTrackerKind::kGreedy;
  o.greedy.max_jump_px = -1;
  s = o.Validate();
  ASSERT_FALSE(s.has_value());
  EXPECT_NE(s.error().message.find("max_jump_px"), std::string::npos);
  EXPECT_FALSE(CreateBallTracker(o).has_value());
  EXPECT_EQ(BallTrackerKindFromString("kalman"), BallTrackerKind::kKalman);
  EXPECT_EQ(BallTrackerKindFromString("greedy"), BallTrackerKind::kGreedy);
  EXPECT_FALSE(BallTrackerKindFromString("nearest"));
}

}  // namespace
}  // namespace touchline
