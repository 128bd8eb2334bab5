#include "touchline/pose/biomechanics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace touchline {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

struct Seen {
  Point2 p;
  double score;
};

std::optional<Seen> Get(const PoseKeypoints& pose, CocoKeypoint k, double min_score) {
  const Keypoint& kp = pose[k];
  if (!(kp.score >= min_score) || !std::isfinite(kp.x_px) || !std::isfinite(kp.y_px))
    return std::nullopt;
  return Seen{{kp.x_px, kp.y_px}, kp.score};
}

Point2 Mid(Point2 a, Point2 b) { return {0.5 * (a.x + b.x), 0.5 * (a.y + b.y)}; }
double Norm(Point2 v) { return std::hypot(v.x, v.y); }

// Signed angle from u to v on screen (y down: positive is clockwise as seen).
double SignedAngleDeg(Point2 u, Point2 v) {
  return std::atan2(u.x * v.y - u.y * v.x, u.x * v.x + u.y * v.y) * kDeg;
}

std::optional<Measure> KneeFlexion(const PoseKeypoints& pose, CocoKeypoint hip, CocoKeypoint knee,
                                   CocoKeypoint ankle, double min_score) {
  const auto h = Get(pose, hip, min_score), k = Get(pose, knee, min_score),
             a = Get(pose, ankle, min_score);
  if (!h || !k || !a) return std::nullopt;
  const auto inner = JointAngleDeg(h->p, k->p, a->p);
  if (!inner) return std::nullopt;
  return Measure{180.0 - *inner, h->score * k->score * a->score};
}

}  // namespace

std::optional<double> JointAngleDeg(Point2 a, Point2 vertex, Point2 b) {
  const Point2 u{a.x - vertex.x, a.y - vertex.y}, v{b.x - vertex.x, b.y - vertex.y};
  if (Norm(u) <= 0 || Norm(v) <= 0) return std::nullopt;
  return std::abs(SignedAngleDeg(u, v));
}

PoseAngles ComputePoseAngles(const PoseKeypoints& pose, const BiomechanicsOptions& o) {
  const double s = o.min_keypoint_score;
  using K = CocoKeypoint;
  PoseAngles out;
  out.knee_flexion_left_deg = KneeFlexion(pose, K::kLeftHip, K::kLeftKnee, K::kLeftAnkle, s);
  out.knee_flexion_right_deg = KneeFlexion(pose, K::kRightHip, K::kRightKnee, K::kRightAnkle, s);

  const auto ls = Get(pose, K::kLeftShoulder, s), rs = Get(pose, K::kRightShoulder, s);
  const auto lh = Get(pose, K::kLeftHip, s), rh = Get(pose, K::kRightHip, s);
  std::optional<Point2> mid_shoulder, mid_hip;
  double shoulder_conf = 0, hip_conf = 0;
  if (ls && rs) {
    mid_shoulder = Mid(ls->p, rs->p);
    shoulder_conf = ls->score * rs->score;
  }
  if (lh && rh) {
    mid_hip = Mid(lh->p, rh->p);
    hip_conf = lh->score * rh->score;
  }
  if (mid_shoulder && mid_hip) {
    const Point2 trunk_up{mid_shoulder->x - mid_hip->x, mid_shoulder->y - mid_hip->y};
    const double torso = Norm(trunk_up);
    if (torso > 0) {
      out.trunk_lean_deg =
          Measure{std::abs(SignedAngleDeg({0, -1}, trunk_up)), shoulder_conf * hip_conf};
      const Point2 trunk_down{-trunk_up.x, -trunk_up.y};
      auto arm = [&](K shoulder, K elbow) -> std::optional<Measure> {
        const auto sh = Get(pose, shoulder, s), el = Get(pose, elbow, s);
        if (!sh || !el) return std::nullopt;
        const Point2 upper{el->p.x - sh->p.x, el->p.y - sh->p.y};
        if (Norm(upper) <= 0) return std::nullopt;
        return Measure{SignedAngleDeg(trunk_down, upper),
                       sh->score * el->score * shoulder_conf * hip_conf};
      };
      out.arm_angle_left_deg = arm(K::kLeftShoulder, K::kLeftElbow);
      out.arm_angle_right_deg = arm(K::kRightShoulder, K::kRightElbow);
      // Lateral axis: shoulder and hip lines (left -> right), each used when
      // long enough against the torso, weighted by confidence and length.
      Point2 sum{0, 0};
      double weight = 0, conf = 0;
      for (const auto& [l, r, c] :
           {std::tuple{ls, rs, shoulder_conf}, std::tuple{lh, rh, hip_conf}}) {
        if (!l || !r) continue;
        const Point2 line{r->p.x - l->p.x, r->p.y - l->p.y};
        const double len = Norm(line);
        if (len < o.min_line_to_torso * torso) continue;
        sum.x += c * line.x;
        sum.y += c * line.y;
        weight += c;
        // Confidence falls as the line shortens towards side-on (direction
        // noise grows as 1 / length).
        conf = std::max(conf, c * std::min(1.0, len / (0.5 * torso)));
      }
      if (weight > 0 && Norm(sum) > 0) {
        const double n = Norm(sum);
        out.right_axis_px = Point2{sum.x / n, sum.y / n};
        out.right_axis_confidence = conf;
      }
    }
  }
  if (ls && rs && (rs->p.x != ls->p.x || rs->p.y != ls->p.y)) {
    out.shoulder_line_deg =
        Measure{std::atan2(rs->p.y - ls->p.y, rs->p.x - ls->p.x) * kDeg, ls->score * rs->score};
  }
  const auto la = Get(pose, K::kLeftAnkle, s), ra = Get(pose, K::kRightAnkle, s);
  if (la && ra && pose.box.h_px > 0) {
    out.ankle_separation =
        Point2{(la->p.x - ra->p.x) / pose.box.h_px, (la->p.y - ra->p.y) / pose.box.h_px};
    out.ankle_confidence = la->score * ra->score;
  }
  return out;
}

std::optional<Point2> PitchDirectionAt(const Homography& h, Point2 image_px, Point2 direction_px) {
  const double n = Norm(direction_px);
  if (!(n > 0)) return std::nullopt;
  // Central difference over +-1 px along the direction: the Jacobian of
  // pitch_from_image applied to it.
  const Point2 d{direction_px.x / n, direction_px.y / n};
  const auto a = ProjectToPitch(h, {image_px.x - d.x, image_px.y - d.y});
  const auto b = ProjectToPitch(h, {image_px.x + d.x, image_px.y + d.y});
  if (!a || !b) return std::nullopt;
  const Point2 v{b->x - a->x, b->y - a->y};
  const double m = Norm(v);
  if (!(m > 0)) return std::nullopt;
  return Point2{v.x / m, v.y / m};
}

namespace {

std::optional<PitchHeading> HeadingFromRight(const Homography& h, Point2 at_px, Point2 right_px,
                                             double conf) {
  const auto r = PitchDirectionAt(h, at_px, right_px);
  if (!r) return std::nullopt;
  // facing = (-z) x r with z into the ground = (r_y, -r_x).
  return PitchHeading{std::atan2(-r->x, r->y) * kDeg, conf};
}

}  // namespace

std::optional<PitchHeading> BodyFacingOnPitch(const PoseKeypoints& pose, const PoseAngles& angles,
                                              const Homography& h) {
  if (!angles.right_axis_px) return std::nullopt;
  return HeadingFromRight(h, pose.box.FootPoint(), *angles.right_axis_px,
                          angles.right_axis_confidence);
}

std::optional<PitchHeading> HeadFacingOnPitch(const PoseKeypoints& pose, const Homography& h,
                                              const BiomechanicsOptions& o) {
  using K = CocoKeypoint;
  const double s = o.min_keypoint_score;
  const auto nose = Get(pose, K::kNose, s), le = Get(pose, K::kLeftEar, s),
             re = Get(pose, K::kRightEar, s);
  const Point2 foot = pose.box.FootPoint();
  if (le && re) {
    const Point2 line{re->p.x - le->p.x, re->p.y - le->p.y};
    const double len = Norm(line);
    // Ears far enough apart: the face is towards or away from the camera
    // and the ear line is the head's lateral axis.
    if (len >= 0.04 * pose.box.h_px && len > 0) {
      return HeadingFromRight(h, foot, line, le->score * re->score);
    }
  }
  const auto ear = le ? le : re;
  if (nose && ear) {
    // Profile: the nose is in front of the ear.
    const Point2 forward{nose->p.x - ear->p.x, nose->p.y - ear->p.y};
    if (Norm(forward) <= 0) return std::nullopt;
    const auto f = PitchDirectionAt(h, foot, forward);
    if (!f) return std::nullopt;
    return PitchHeading{std::atan2(f->y, f->x) * kDeg, nose->score * ear->score};
  }
  return std::nullopt;
}

}  // namespace touchline
