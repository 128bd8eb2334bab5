#include "touchline/pose/biomechanics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "touchline/geometry/camera.h"

namespace touchline {
namespace {

constexpr double kPi = std::numbers::pi;
using K = CocoKeypoint;

double Rad(double deg) { return deg * kPi / 180; }

// Heading difference in (-180, 180].
double AngleDiff(double a, double b) {
  double d = std::fmod(a - b, 360.0);
  if (d > 180) d -= 360;
  if (d <= -180) d += 360;
  return d;
}

PoseKeypoints Flat(std::initializer_list<std::pair<K, Point2>> points, Box box = {0, 0, 100, 200}) {
  PoseKeypoints p;
  p.box = box;
  p.reliable = true;
  for (auto& kp : p.keypoints) kp = {0, 0, 0};
  for (const auto& [k, pt] : points) p[k] = {pt.x, pt.y, 0.9};
  return p;
}

// A standing 2-D skeleton on screen (y down), then rotated about the
// mid-hip by `rotate_deg` (clockwise on screen) and optionally mirrored
// about x = 0 (which swaps which side is left on screen, not the labels).
PoseKeypoints Standing(double knee_flexion_deg, double rotate_deg, bool mirror) {
  // Hips at y = 0, shoulders 50 px above, thigh 45 px down, shank bent by
  // knee_flexion_deg backwards from the thigh's line.
  const double f = Rad(knee_flexion_deg);
  std::vector<std::pair<K, Point2>> pts = {
      {K::kNose, {0, -70}},
      {K::kLeftShoulder, {15, -50}},
      {K::kRightShoulder, {-15, -50}},
      {K::kLeftElbow, {18, -25}},
      {K::kRightElbow, {-25, -30}},
      {K::kLeftHip, {10, 0}},
      {K::kRightHip, {-10, 0}},
      {K::kLeftKnee, {10, 45}},
      {K::kRightKnee, {-10, 45}},
      {K::kLeftAnkle, {10 + 45 * std::sin(f), 45 + 45 * std::cos(f)}},
      {K::kRightAnkle, {-10 - 45 * std::sin(f), 45 + 45 * std::cos(f)}},
  };
  const double r = Rad(rotate_deg);
  PoseKeypoints p = Flat({});
  for (auto& [k, pt] : pts) {
    Point2 q{pt.x * std::cos(r) - pt.y * std::sin(r), pt.x * std::sin(r) + pt.y * std::cos(r)};
    if (mirror) q.x = -q.x;
    p[k] = {q.x + 200, q.y + 200, 0.9};
  }
  return p;
}

TEST(JointAngleDeg, Nominal) {
  EXPECT_NEAR(*JointAngleDeg({1, 0}, {0, 0}, {0, 1}), 90, 1e-12);
  EXPECT_NEAR(*JointAngleDeg({1, 0}, {0, 0}, {-1, 0}), 180, 1e-12);
  EXPECT_NEAR(*JointAngleDeg({1, 0}, {0, 0}, {1, 1}), 45, 1e-12);
  EXPECT_FALSE(JointAngleDeg({0, 0}, {0, 0}, {1, 1}));
}

TEST(ComputePoseAngles, KneeFlexionTrunkLeanUnderRotationAndMirroring) {
  for (double knee : {0.0, 25.0, 60.0, 95.0}) {
    for (double rot : {0.0, 12.0, -30.0}) {
      for (bool mirror : {false, true}) {
        const PoseAngles a = ComputePoseAngles(Standing(knee, rot, mirror));
        ASSERT_TRUE(a.knee_flexion_left_deg && a.knee_flexion_right_deg);
        EXPECT_NEAR(a.knee_flexion_left_deg->value, knee, 1e-9) << rot << mirror;
        EXPECT_NEAR(a.knee_flexion_right_deg->value, knee, 1e-9);
        ASSERT_TRUE(a.trunk_lean_deg);
        EXPECT_NEAR(a.trunk_lean_deg->value, std::abs(rot), 1e-9);
        EXPECT_NEAR(a.knee_flexion_left_deg->confidence, 0.9 * 0.9 * 0.9, 1e-12);
        // Upper-arm angles keep their size and swap sign with a mirror.
        const PoseAngles plain = ComputePoseAngles(Standing(knee, rot, false));
        ASSERT_TRUE(a.arm_angle_left_deg && plain.arm_angle_left_deg);
        EXPECT_NEAR(a.arm_angle_left_deg->value,
                    mirror ? -plain.arm_angle_left_deg->value : plain.arm_angle_left_deg->value,
                    1e-9);
      }
    }
  }
}

TEST(ComputePoseAngles, ArmAngleFromTheTrunk) {
  // Left upper arm straight down along the trunk: 0; right arm raised to
  // the horizontal (to screen-left): 90 deg from the downward trunk.
  const PoseKeypoints p = Flat({{K::kLeftShoulder, {120, 100}},
                                {K::kRightShoulder, {80, 100}},
                                {K::kLeftHip, {115, 160}},
                                {K::kRightHip, {85, 160}},
                                {K::kLeftElbow, {120, 130}},
                                {K::kRightElbow, {50, 100}}});
  const PoseAngles a = ComputePoseAngles(p);
  ASSERT_TRUE(a.arm_angle_left_deg && a.arm_angle_right_deg);
  EXPECT_NEAR(a.arm_angle_left_deg->value, 0, 1e-9);
  EXPECT_NEAR(std::abs(a.arm_angle_right_deg->value), 90, 1e-9);
  ASSERT_TRUE(a.shoulder_line_deg);
  EXPECT_NEAR(a.shoulder_line_deg->value, 180,
              1e-9);  // Left -> right shoulder points to screen-left.
}

TEST(ComputePoseAngles, LowScoresAndMissingJoints) {
  PoseKeypoints p = Standing(30, 0, false);
  p[K::kLeftKnee].score = 0.1;
  const PoseAngles a = ComputePoseAngles(p);
  EXPECT_FALSE(a.knee_flexion_left_deg);
  EXPECT_TRUE(a.knee_flexion_right_deg);
  p[K::kLeftHip].score = 0;
  const PoseAngles b = ComputePoseAngles(p);
  EXPECT_FALSE(b.trunk_lean_deg);
  EXPECT_FALSE(b.arm_angle_left_deg);
  // Coincident joints give no angle rather than NaN.
  PoseKeypoints c = Standing(30, 0, false);
  c[K::kLeftKnee] = c[K::kLeftHip];
  EXPECT_FALSE(ComputePoseAngles(c).knee_flexion_left_deg);
}

// A 3-D body at `at` on the pitch facing `heading_deg`, seen by a broadcast
// camera: the pose a perfect 2-D model would output.
PoseKeypoints Render(const Camera& cam, Point2 at, double heading_deg, bool swap_labels = false) {
  const double h = Rad(heading_deg);
  const Point2 f{std::cos(h), std::sin(h)};
  const Point2 r{-f.y, f.x};  // facing = (r_y, -r_x), doc/concepts.md frame (z into the ground).
  auto joint = [&](double lateral, double forward, double height) {
    const cv::Point3d p(at.x + lateral * r.x + forward * f.x, at.y + lateral * r.y + forward * f.y,
                        -height);
    return *ProjectPoint(cam, p);
  };
  struct J {
    K k;
    double lateral, forward, height;
  };
  const std::vector<J> joints = {
      {K::kNose, 0, 0.1, 1.62},          {K::kLeftEar, -0.08, 0, 1.65},
      {K::kRightEar, 0.08, 0, 1.65},     {K::kLeftShoulder, -0.2, 0, 1.45},
      {K::kRightShoulder, 0.2, 0, 1.45}, {K::kLeftHip, -0.13, 0, 0.95},
      {K::kRightHip, 0.13, 0, 0.95},     {K::kLeftKnee, -0.12, 0.03, 0.5},
      {K::kRightKnee, 0.12, 0.03, 0.5},  {K::kLeftAnkle, -0.12, 0, 0.08},
      {K::kRightAnkle, 0.12, 0, 0.08}};
  PoseKeypoints p = Flat({});
  double x0 = 1e9, y0 = 1e9, x1 = -1e9, y1 = -1e9;
  for (const auto& j : joints) {
    const cv::Point2d q = joint(j.lateral, j.forward, j.height);
    K k = j.k;
    if (swap_labels && k != K::kNose) k = static_cast<K>(FlippedKeypointIndex(static_cast<int>(k)));
    p[k] = {q.x, q.y, 0.9};
    x0 = std::min(x0, q.x);
    y0 = std::min(y0, q.y);
    x1 = std::max(x1, q.x);
    y1 = std::max(y1, q.y);
  }
  const cv::Point2d foot = joint(0, 0, 0);
  p.box = Box{x0 - 3, y0 - 5, x1 - x0 + 6, foot.y - (y0 - 5)};
  return p;
}

TEST(BodyFacingOnPitch, RecoversTheHeadingOfRenderedBodies) {
  // Main camera 35 m behind the near touchline, 18 m up, looking at the
  // centre spot; bodies at three places on the pitch, all headings.
  auto cam = LookAtCamera({1920, 1080}, 1600, {52.5, 68 + 35, -18}, {52.5, 34, 0});
  ASSERT_TRUE(cam);
  auto h = HomographyFromCamera(*cam);
  ASSERT_TRUE(h);
  int found = 0, total = 0;
  for (Point2 at : {Point2{52.5, 34}, Point2{20, 50}, Point2{90, 15}}) {
    for (double heading = -180; heading < 180; heading += 15) {
      ++total;
      const PoseKeypoints p = Render(*cam, at, heading);
      const PoseAngles a = ComputePoseAngles(p);
      const auto facing = BodyFacingOnPitch(p, a, *h);
      if (!facing) continue;  // Side-on: the shoulder line is too short.
      ++found;
      // The shoulder line is 1.45 m up, not on the ground: a few degrees.
      EXPECT_LT(std::abs(AngleDiff(facing->heading_deg, heading)), 8.0)
          << at.x << "," << at.y << " " << heading;
      // Swapped left/right labels (what a model that confuses front and
      // back outputs) give the opposite heading.
      const PoseKeypoints swapped = Render(*cam, at, heading, true);
      const auto back = BodyFacingOnPitch(swapped, ComputePoseAngles(swapped), *h);
      ASSERT_TRUE(back);
      EXPECT_LT(std::abs(AngleDiff(back->heading_deg, heading + 180)), 8.0);
    }
  }
  // Only headings within a few degrees of side-on may be refused.
  EXPECT_GE(found, total * 3 / 4);
}

TEST(HeadFacingOnPitch, ProfileAndFrontalHeads) {
  auto cam = LookAtCamera({1920, 1080}, 1600, {52.5, 68 + 35, -18}, {52.5, 34, 0});
  auto h = HomographyFromCamera(*cam);
  ASSERT_TRUE(h);
  // Facing the camera (+y) and away: the ear line works.
  for (double heading : {90.0, -90.0, 45.0}) {
    const PoseKeypoints p = Render(*cam, {40, 40}, heading);
    const auto head = HeadFacingOnPitch(p, *h);
    ASSERT_TRUE(head);
    EXPECT_LT(std::abs(AngleDiff(head->heading_deg, heading)), 10.0) << heading;
  }
  // Profile, looking towards the right goal: one ear hidden.
  PoseKeypoints side = Render(*cam, {40, 40}, 0);
  side[K::kLeftEar].score = 0;
  const auto head = HeadFacingOnPitch(side, *h);
  ASSERT_TRUE(head);
  EXPECT_LT(std::abs(AngleDiff(head->heading_deg, 0)), 15.0);
  side[K::kNose].score = 0;
  side[K::kRightEar].score = 0;
  EXPECT_FALSE(HeadFacingOnPitch(side, *h));
}

TEST(PitchDirectionAt, AboveTheHorizon) {
  auto cam = LookAtCamera({1920, 1080}, 1600, {52.5, 68 + 35, -18}, {52.5, 34, 0});
  auto h = HomographyFromCamera(*cam);
  ASSERT_TRUE(h);
  // The top of the frame of this camera is far above the horizon? Find a
  // pixel above it: go up until the projection fails.
  std::optional<Point2> sky;
  for (double y = 540; y > -5000; y -= 50) {
    if (!ProjectToPitch(*h, {960, y})) {
      sky = Point2{960, y - 100};
      break;
    }
  }
  ASSERT_TRUE(sky);
  EXPECT_FALSE(PitchDirectionAt(*h, *sky, {1, 0}));
  EXPECT_FALSE(PitchDirectionAt(*h, {960, 900}, {0, 0}));
}

}  // namespace
}  // namespace touchline
