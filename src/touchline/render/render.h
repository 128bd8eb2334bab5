// Drawing for people: the 2-D radar (a top-down pitch with players in team
// colours, referees apart, the ball and track ids), annotated broadcast frames
// (boxes in team colours, ids, the ball, short trails) and the pitch markings
// projected into a frame through a homography (to check a calibration by eye).
#pragma once

#include <array>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "touchline/detect/detection.h"
#include "touchline/geometry/homography.h"
#include "touchline/geometry/pitch_model.h"
#include "touchline/math/box.h"
#include "touchline/pose/keypoints.h"
#include "touchline/util/ids.h"
#include "touchline/util/status.h"

namespace touchline {

// Colours (BGR) shared by the radar and the annotated frames, so one player
// looks the same in both.
struct RenderStyle {
  std::array<cv::Scalar, 2> team_bgr = {cv::Scalar(255, 255, 255), cv::Scalar(60, 60, 220)};
  cv::Scalar referee_bgr = cv::Scalar(0, 215, 255);  // Yellow: officials stand apart.
  cv::Scalar unknown_bgr = cv::Scalar(160, 160, 160);
  cv::Scalar ball_bgr = cv::Scalar(0, 128, 255);     // Orange, visible on grass and white lines.
  cv::Scalar line_bgr = cv::Scalar(255, 255, 255);
  cv::Scalar grass_bgr = cv::Scalar(60, 130, 60);

  // Colour of an object from its role and team (0 = A, 1 = B).
  cv::Scalar ColorOf(Role role, std::optional<int> team) const;
};

// One object to draw.
struct RenderObject {
  track_id_t track_id = kInvalidTrackId;
  Role role = Role::kUnknown;
  std::optional<int> team;          // 0 = A, 1 = B.
  Box box;                          // Image pixels (annotated frames).
  std::optional<Point2> pitch_m;    // Pitch position (radar); objects without one are not on the radar.
  bool visible = true;              // False: predicted/filled position (drawn hollow/dashed).
  std::vector<Point2> trail_px;     // Recent foot points, oldest first (annotated frames).
};

struct RadarOptions {
  double pixels_per_metre = 6.0;  // 105 x 68 m -> 630 x 408 px plus margins.
  double margin_m = 4.0;          // Run-off drawn around the lines.
  double player_radius_m = 1.0;
  bool draw_ids = true;

  Status Validate() const;
};

// Radar image size for a pitch.
cv::Size RadarSize(const PitchModel& pitch, const RadarOptions& options);
// Pitch metres -> radar pixel.
cv::Point2d RadarFromPitch(const cv::Point2d& pitch_m, const RadarOptions& options);

// Top-down pitch with every marking, the camera's view on the pitch
// (`view_polygon_m`, e.g. the homography's validity region; drawn lighter)
// and the objects at their pitch positions.
cv::Mat RenderRadar(const PitchModel& pitch, const std::vector<RenderObject>& objects,
                    const std::vector<cv::Point2d>& view_polygon_m, const RenderStyle& style,
                    const RadarOptions& options = {});

struct AnnotateOptions {
  int box_thickness_px = 2;
  bool draw_ids = true;
  bool draw_trails = true;
  double font_scale = 0.45;
};

// Draws boxes (team colours), ids, the ball marker and trails onto `frame`.
void DrawAnnotations(cv::Mat& frame, const std::vector<RenderObject>& objects,
                     const RenderStyle& style, const AnnotateOptions& options = {});

// Draws a pose's limbs (the COCO skeleton) and joints where both ends score
// at least min_score: solid lines for reliable poses, thin dotted ones for
// poses of people below the reliable height (doc/biomechanics.md).
void DrawSkeleton(cv::Mat& frame, const PoseKeypoints& pose, const cv::Scalar& bgr, double min_score = 0.3);

// Draws the pitch markings projected through `homography` onto `frame`
// (segments whose ends fall behind the camera are skipped).
void DrawPitchOverlay(cv::Mat& frame, const PitchModel& pitch, const Homography& homography,
                      const cv::Scalar& bgr, int thickness_px = 1);

}  // namespace touchline
