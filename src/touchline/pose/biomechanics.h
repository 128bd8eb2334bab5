// Football biomechanics from 2-D pose (the chapter's section 23.5): joint and
// segment angles of one pose, the facing direction on the pitch, and per
// player summaries over time (arm swing, stride frequency, the posture
// fatigue index). Every figure is defined, with its unit and failure cases,
// in doc/biomechanics.md; every figure carries a confidence (the product of
// the scores of the keypoints it uses) and is absent when a keypoint it
// needs scores below BiomechanicsOptions::min_keypoint_score.
//
// All angles are measured in the image plane unless the name says pitch:
// a 2-D pose cannot recover depth, so angles of limbs that point towards the
// camera are foreshortened (doc/biomechanics.md, failure cases).
#pragma once

#include <optional>
#include <vector>

#include "touchline/geometry/homography.h"
#include "touchline/math/box.h"
#include "touchline/pose/keypoints.h"

namespace touchline {

struct BiomechanicsOptions {
  // Keypoints below this score are treated as not seen (0.3 is the score
  // above which the shared model's keypoints land on the joint on the DFL
  // frames we looked at; COCO's visibility rescoring uses 0.2).
  double min_keypoint_score = 0.3;
  // The shoulder (or hip) line must be at least this long, as a fraction of
  // the torso length, to give an orientation: a player seen exactly side-on
  // has both shoulders on top of each other and the line's direction is
  // noise.
  double min_line_to_torso = 0.15;
};

// A measured value and its confidence in [0, 1].
struct Measure {
  double value = 0;
  double confidence = 0;
};

// Figures of one pose in one frame.
struct PoseAngles {
  // Knee flexion: 180 deg minus the angle at the knee between thigh
  // (knee->hip) and shank (knee->ankle); 0 = straight leg.
  std::optional<Measure> knee_flexion_left_deg, knee_flexion_right_deg;
  // Trunk lean: angle between the trunk (mid-hip -> mid-shoulder) and the
  // image vertical (up), 0 = upright, always >= 0.
  std::optional<Measure> trunk_lean_deg;
  // Upper-arm angle: signed angle from the trunk's downward axis (mid-
  // shoulder -> mid-hip) to the upper arm (shoulder -> elbow), in
  // (-180, 180], positive clockwise on screen. Its swing over time gives the
  // arm swing amplitude.
  std::optional<Measure> arm_angle_left_deg, arm_angle_right_deg;
  // The chapter's theta_body: direction of the shoulder line from the left
  // to the right shoulder, atan2(dy, dx) on screen (y down), in (-180, 180].
  std::optional<Measure> shoulder_line_deg;
  // Combined body lateral axis on screen (unit vector pointing to the
  // player's right): shoulder and hip lines weighted by their confidence.
  std::optional<Point2> right_axis_px;
  double right_axis_confidence = 0;
  // Ankle separation: left minus right ankle, in body heights (box height),
  // along the screen x axis (the stride signal of a player running across
  // the screen) and y axis.
  std::optional<Point2> ankle_separation;
  double ankle_confidence = 0;
};

PoseAngles ComputePoseAngles(const PoseKeypoints& pose, const BiomechanicsOptions& options = {});

// Angle at `vertex` between the rays to a and b, degrees in [0, 180]; nullopt
// when a ray has zero length.
std::optional<double> JointAngleDeg(Point2 a, Point2 vertex, Point2 b);

// A direction on the pitch: heading in degrees, atan2(dy, dx) in Touchline's
// pitch frame (doc/concepts.md): 0 = towards the right goal (+x), 90 =
// towards the near touchline (+y), in (-180, 180].
struct PitchHeading {
  double heading_deg = 0;
  double confidence = 0;
};

// Where the body faces on the pitch. The body's right axis on screen is
// mapped to the pitch through the homography's local linearisation at the
// foot point (the shoulder line is treated as if it lay on the ground below
// the player: exact for a distant camera, biased for a steep close one),
// and the facing direction is up x right, i.e. (-z) x r in the pitch frame
// whose z points into the ground: (r_y, -r_x). The pose model's left/right
// labels resolve front from back (a player seen from behind has the left
// shoulder on screen-left). nullopt without a usable right axis or when the
// foot point is above the horizon.
std::optional<PitchHeading> BodyFacingOnPitch(const PoseKeypoints& pose, const PoseAngles& angles,
                                              const Homography& h);
// Where the head faces: the ear midpoint -> nose direction when the face is
// in profile (one ear or both ears and the nose), else the ear line like the
// body; mapped to the pitch as above.
std::optional<PitchHeading> HeadFacingOnPitch(const PoseKeypoints& pose, const Homography& h,
                                              const BiomechanicsOptions& options = {});

// Maps a short screen direction at an image point to a pitch direction
// (unit vector) through the homography's Jacobian there.
std::optional<Point2> PitchDirectionAt(const Homography& h, Point2 image_px, Point2 direction_px);

}  // namespace touchline
