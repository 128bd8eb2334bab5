// pose.csv: one row per person per frame with the 17 COCO keypoints, as
// `touchline analyze --pose` writes it and the web UI overlay reads it
// (columns in doc/formats.md).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "touchline/pose/keypoints.h"
#include "touchline/util/status.h"

namespace touchline {

// Column names in file order: frame, time_ms, track_id, box_x_px, box_y_px,
// box_w_px, box_h_px, score, reliable, then <keypoint>_x_px, <keypoint>_y_px,
// <keypoint>_score for the 17 keypoints in COCO order.
const std::vector<std::string>& PoseCsvColumns();

std::string FormatPoseCsvHeader();
std::string FormatPoseCsvRow(const PoseKeypoints& pose);

// Reads pose.csv; errors name the file, line and column. Keypoint scores
// must lie in [0, 1].
Result<std::vector<PoseKeypoints>> ParsePoseCsv(std::string_view text,
                                                std::string source = "<string>");
Result<std::vector<PoseKeypoints>> ReadPoseCsv(const std::filesystem::path& path);

}  // namespace touchline
