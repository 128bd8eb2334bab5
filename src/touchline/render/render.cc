#include "touchline/render/render.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

namespace touchline {

cv::Scalar RenderStyle::ColorOf(Role role, std::optional<int> team) const {
  if (role == Role::kBall) return ball_bgr;
  if (role == Role::kReferee) return referee_bgr;
  if (team && (*team == 0 || *team == 1)) return team_bgr[*team];
  return unknown_bgr;
}

Status RadarOptions::Validate() const {
  if (!(pixels_per_metre > 0.5 && pixels_per_metre <= 50)) {
    return InvalidArgument("radar.pixels_per_metre must be in (0.5, 50]");
  }
  if (!(margin_m >= 0 && margin_m <= 30)) return InvalidArgument("radar.margin_m must be in [0, 30]");
  if (!(player_radius_m > 0)) return InvalidArgument("radar.player_radius_m must be > 0");
  return OkStatus();
}

cv::Size RadarSize(const PitchModel& pitch, const RadarOptions& o) {
  // Even sizes: most video encoders (yuv420p) need them.
  auto even = [](double v) { return 2 * static_cast<int>(std::ceil(v / 2)); };
  return {even((pitch.length_m() + 2 * o.margin_m) * o.pixels_per_metre),
          even((pitch.width_m() + 2 * o.margin_m) * o.pixels_per_metre)};
}

cv::Point2d RadarFromPitch(const cv::Point2d& p, const RadarOptions& o) {
  return {(p.x + o.margin_m) * o.pixels_per_metre, (p.y + o.margin_m) * o.pixels_per_metre};
}

namespace {

// Clamped: points projected near the horizon can be astronomically far
// away, and OpenCV clips lines itself.
cv::Point ToPixel(const cv::Point2d& p) {
  constexpr double kLimit = 1e6;
  return {static_cast<int>(std::lround(std::clamp(p.x, -kLimit, kLimit))),
          static_cast<int>(std::lround(std::clamp(p.y, -kLimit, kLimit)))};
}

// Black or white text, whichever reads on the fill colour.
cv::Scalar TextOn(const cv::Scalar& fill) {
  const double luma = 0.114 * fill[0] + 0.587 * fill[1] + 0.299 * fill[2];
  return luma > 140 ? cv::Scalar(0, 0, 0) : cv::Scalar(255, 255, 255);
}

}  // namespace

cv::Mat RenderRadar(const PitchModel& pitch, const std::vector<RenderObject>& objects,
                    const std::vector<cv::Point2d>& view_polygon_m, const RenderStyle& style,
                    const RadarOptions& o) {
  cv::Mat radar(RadarSize(pitch, o), CV_8UC3, style.grass_bgr);
  if (view_polygon_m.size() >= 3) {
    std::vector<cv::Point> poly;
    for (const auto& p : view_polygon_m) poly.push_back(ToPixel(RadarFromPitch(p, o)));
    cv::Mat layer = radar.clone();
    cv::fillConvexPoly(layer, poly, style.grass_bgr * 1.35, cv::LINE_AA);
    cv::addWeighted(layer, 0.6, radar, 0.4, 0, radar);
  }
  if (auto markings = SampleMarkings(pitch, 0.5)) {
    for (const auto& m : *markings) {
      std::vector<cv::Point> pts;
      for (const auto& p : m.points_m) pts.push_back(ToPixel(RadarFromPitch(p, o)));
      if (pts.size() == 1) {
        cv::circle(radar, pts[0], 2, style.line_bgr, cv::FILLED, cv::LINE_AA);
      } else {
        cv::polylines(radar, pts, m.closed, style.line_bgr, 1, cv::LINE_AA);
      }
    }
  }
  const int r = std::max(3, static_cast<int>(std::lround(o.player_radius_m * o.pixels_per_metre)));
  // The ball last, on top of the players around it.
  for (int pass = 0; pass < 2; ++pass) {
    for (const auto& obj : objects) {
      if (!obj.pitch_m || (obj.role == Role::kBall) != (pass == 1)) continue;
      const cv::Point c = ToPixel(RadarFromPitch({obj.pitch_m->x, obj.pitch_m->y}, o));
      const cv::Scalar fill = style.ColorOf(obj.role, obj.team);
      if (obj.role == Role::kBall) {
        cv::circle(radar, c, std::max(2, r / 2), fill, cv::FILLED, cv::LINE_AA);
        cv::circle(radar, c, std::max(2, r / 2), cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
        continue;
      }
      if (obj.visible) {
        cv::circle(radar, c, r, fill, cv::FILLED, cv::LINE_AA);
      } else {
        cv::circle(radar, c, r, fill, 2, cv::LINE_AA);
      }
      // Goalkeepers get a double ring so they stand out from their team.
      const int ring = obj.role == Role::kGoalkeeper ? 2 : 1;
      cv::circle(radar, c, r, cv::Scalar(0, 0, 0), ring, cv::LINE_AA);
      if (o.draw_ids && obj.track_id != kInvalidTrackId) {
        const std::string id = std::to_string(obj.track_id);
        int base = 0;
        const cv::Size ts = cv::getTextSize(id, cv::FONT_HERSHEY_SIMPLEX, 0.3, 1, &base);
        cv::putText(radar, id, {c.x - ts.width / 2, c.y + ts.height / 2}, cv::FONT_HERSHEY_SIMPLEX,
                    0.3, obj.visible ? TextOn(fill) : cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
      }
    }
  }
  return radar;
}

void DrawAnnotations(cv::Mat& frame, const std::vector<RenderObject>& objects,
                     const RenderStyle& style, const AnnotateOptions& o) {
  for (const auto& obj : objects) {
    const cv::Scalar color = style.ColorOf(obj.role, obj.team);
    if (o.draw_trails && obj.trail_px.size() >= 2) {
      std::vector<cv::Point> pts;
      for (const auto& p : obj.trail_px) pts.push_back(ToPixel({p.x, p.y}));
      cv::polylines(frame, pts, false, color, 1, cv::LINE_AA);
    }
    if (obj.role == Role::kBall) {
      // A downward triangle above the ball: the ball itself stays visible.
      const Point2 c = obj.box.Center();
      const double top = obj.box.y_px - 4;
      std::vector<cv::Point> tri = {ToPixel({c.x - 6, top - 10}), ToPixel({c.x + 6, top - 10}),
                                    ToPixel({c.x, top})};
      cv::fillConvexPoly(frame, tri, color, cv::LINE_AA);
      cv::polylines(frame, tri, true, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
      continue;
    }
    const cv::Rect rect(ToPixel({obj.box.x_px, obj.box.y_px}),
                        ToPixel({obj.box.Right(), obj.box.Bottom()}));
    cv::rectangle(frame, rect, color, obj.visible ? o.box_thickness_px : 1, cv::LINE_AA);
    if (o.draw_ids && obj.track_id != kInvalidTrackId) {
      const std::string id = std::to_string(obj.track_id);
      int base = 0;
      const cv::Size ts = cv::getTextSize(id, cv::FONT_HERSHEY_SIMPLEX, o.font_scale, 1, &base);
      const cv::Rect label(rect.x, rect.y - ts.height - 4, ts.width + 4, ts.height + 4);
      cv::rectangle(frame, label, color, cv::FILLED);
      cv::putText(frame, id, {label.x + 2, label.y + ts.height + 1}, cv::FONT_HERSHEY_SIMPLEX,
                  o.font_scale, TextOn(color), 1, cv::LINE_AA);
    }
  }
}

void DrawPitchOverlay(cv::Mat& frame, const PitchModel& pitch, const Homography& homography,
                      const cv::Scalar& bgr, int thickness_px) {
  auto markings = SampleMarkings(pitch, 0.5);
  if (!markings) return;
  for (const auto& m : *markings) {
    std::optional<cv::Point2d> prev;
    std::optional<cv::Point2d> first;
    for (const auto& p : m.points_m) {
      const auto q = ProjectToImage(homography, p);
      if (q && prev) cv::line(frame, ToPixel(*prev), ToPixel(*q), bgr, thickness_px, cv::LINE_AA);
      if (q && m.points_m.size() == 1) cv::circle(frame, ToPixel(*q), 2, bgr, cv::FILLED);
      if (!first) first = q;
      prev = q;
    }
    if (m.closed && first && prev) {
      cv::line(frame, ToPixel(*prev), ToPixel(*first), bgr, thickness_px, cv::LINE_AA);
    }
  }
}

}  // namespace touchline

namespace touchline {

void DrawSkeleton(cv::Mat& frame, const PoseKeypoints& pose, const cv::Scalar& bgr, double min_score) {
  auto pt = [&](int k) {
    const Keypoint& kp = pose.keypoints[static_cast<size_t>(k)];
    // Keypoints are continuous pixel coordinates (centres at +0.5); OpenCV
    // draws at pixel indices.
    return cv::Point2d(kp.x_px - 0.5, kp.y_px - 0.5);
  };
  auto seen = [&](int k) { return pose.keypoints[static_cast<size_t>(k)].score >= min_score; };
  const int thickness = pose.reliable ? 2 : 1;
  for (const auto& [a, b] : CocoSkeleton()) {
    if (!seen(a) || !seen(b)) continue;
    if (pose.reliable) {
      cv::line(frame, pt(a), pt(b), bgr, thickness, cv::LINE_AA);
    } else {
      // Dotted: every other 3 px stretch of the limb.
      const cv::Point2d pa = pt(a), pb = pt(b);
      const double len = cv::norm(pb - pa);
      const int steps = std::max(1, static_cast<int>(len / 3));
      for (int i = 0; i < steps; i += 2) {
        const cv::Point2d p0 = pa + (pb - pa) * (static_cast<double>(i) / steps);
        const cv::Point2d p1 = pa + (pb - pa) * (std::min(i + 1.0, static_cast<double>(steps)) / steps);
        cv::line(frame, p0, p1, bgr, 1, cv::LINE_AA);
      }
    }
  }
  for (int k = 0; k < kNumCocoKeypoints; ++k) {
    if (seen(k)) cv::circle(frame, pt(k), pose.reliable ? 2 : 1, cv::Scalar(255, 255, 255), cv::FILLED, cv::LINE_AA);
  }
}

}  // namespace touchline
