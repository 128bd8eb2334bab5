// Readers of the calibration datasets' own files, behind `touchline eval
// calibration` (metrics/calibration_eval.h) and `calibrate`: YOLOv8-pose
// labels of the 32 pitch keypoints, the World Cup 2014 (UoT) ground-truth
// homographies and CVAT 1.1 point files of pitch positions. Formats in
// doc/formats.md; errors name the file and line (or element).
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "touchline/calib/homography_estimation.h"
#include "touchline/util/status.h"

namespace touchline {

// One pitch-keypoints label: visible points in original pixels.
struct KeypointLabel {
  std::string image_name;  // Label file stem.
  std::vector<Correspondence> points;
};
// Parses "0 cx cy w h" + 32 x "x y v" (normalised); points with v > 0 are
// kept, scaled to `original_size_px`. The error names file and line.
Result<KeypointLabel> ParseKeypointLabel(std::string_view text, std::string_view source,
                                         cv::Size original_size_px);

// The SCCvSD/UoT template (yards, 115 x 74, origin top-left, y down) in
// Touchline pitch metres: x_m = 0.9144 x_yd, y_m = 68 - 0.9144 (74 - y_yd),
// as SCCvSD's template_to_image_homography_uot places it on its 105 x 68 m
// model (checked on 16.jpg: the projected lines fall on the painted ones).
cv::Matx33d PitchFromWorldCupTemplate();

// Reads "<split>_homographies.csv" (image_name, h11..h33: template -> image).
struct GroundTruthHomography {
  std::string image_name;
  cv::Matx33d image_from_template;
};
Result<std::vector<GroundTruthHomography>> ReadWorldCupHomographies(
    const std::filesystem::path& csv_path);

// One CVAT camera file: the labelled pixel/pitch pairs and the image size.
struct CvatPoints {
  std::string name;  // File stem.
  cv::Size image_size_px;
  std::vector<Correspondence> points;
  std::vector<std::string> duplicates;  // Labels given more than once (all copies dropped).
};
Result<CvatPoints> ReadCvatPoints(const std::filesystem::path& xml_path);

}  // namespace touchline
