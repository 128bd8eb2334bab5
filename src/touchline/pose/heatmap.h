// Keypoint heatmap decoding: the peak of one keypoint's heatmap, refined to
// sub-pixel precision. Top-down pose models (SimpleBaseline, Xiao et al. 2018;
// HRNet, Sun et al. 2019; GluonCV/Ultralight SimplePose) output one heatmap
// per keypoint at a quarter of the input resolution, so the refinement is
// worth a few pixels on a player.
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <string_view>

#include "touchline/util/status.h"

namespace touchline {

enum class HeatmapDecoding {
  // Integer argmax only.
  kArgmax,
  // Argmax shifted a quarter cell towards the higher neighbour on each axis
  // (the SimpleBaseline/HRNet test-time convention).
  kQuarterOffset,
  // Distribution-aware refinement (DARK: Zhang et al., CVPR 2020): smooth the
  // heatmap with a Gaussian, take the log, and move the argmax by one Newton
  // step of the second-order Taylor expansion (offset = -H^-1 g).
  kDark,
};
std::string_view ToString(HeatmapDecoding d);
Result<HeatmapDecoding> HeatmapDecodingFromString(std::string_view text);

struct HeatmapPeak {
  double x = 0;  // Heatmap cell units: cell (i, j) has centre (i, j).
  double y = 0;
  double score = 0;  // Heatmap value at the integer argmax.
};

// Peak of one CV_32F heatmap. `dark_sigma` is the Gaussian used by kDark (in
// cells; 2 matches the sigma the models are trained with at 64x48). Returns
// nullopt for an empty heatmap or one that is not finite.
std::optional<HeatmapPeak> DecodeHeatmap(const cv::Mat& heatmap, HeatmapDecoding decoding,
                                         double dark_sigma = 2.0);

}  // namespace touchline
