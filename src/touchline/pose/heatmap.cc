#include "touchline/pose/heatmap.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace touchline {

std::string_view ToString(HeatmapDecoding d) {
  switch (d) {
    case HeatmapDecoding::kArgmax:
      return "argmax";
    case HeatmapDecoding::kQuarterOffset:
      return "quarter";
    case HeatmapDecoding::kDark:
      return "dark";
  }
  return "?";
}

Result<HeatmapDecoding> HeatmapDecodingFromString(std::string_view text) {
  for (auto d :
       {HeatmapDecoding::kArgmax, HeatmapDecoding::kQuarterOffset, HeatmapDecoding::kDark}) {
    if (ToString(d) == text) return d;
  }
  return InvalidArgument(
      fmt::format("unknown heatmap decoding '{}' (argmax, quarter, dark)", text));
}

std::optional<HeatmapPeak> DecodeHeatmap(const cv::Mat& heatmap, HeatmapDecoding decoding,
                                         double dark_sigma) {
  if (heatmap.empty() || heatmap.type() != CV_32F || heatmap.channels() != 1) return std::nullopt;
  if (!cv::checkRange(heatmap)) return std::nullopt;
  double max_value = 0;
  cv::Point max_loc;
  cv::minMaxLoc(heatmap, nullptr, &max_value, nullptr, &max_loc);
  HeatmapPeak peak{static_cast<double>(max_loc.x), static_cast<double>(max_loc.y), max_value};
  const int w = heatmap.cols, h = heatmap.rows;
  const int x = max_loc.x, y = max_loc.y;
  if (decoding == HeatmapDecoding::kQuarterOffset) {
    if (x > 0 && x < w - 1) {
      const float d = heatmap.at<float>(y, x + 1) - heatmap.at<float>(y, x - 1);
      peak.x += d > 0 ? 0.25 : (d < 0 ? -0.25 : 0.0);
    }
    if (y > 0 && y < h - 1) {
      const float d = heatmap.at<float>(y + 1, x) - heatmap.at<float>(y - 1, x);
      peak.y += d > 0 ? 0.25 : (d < 0 ? -0.25 : 0.0);
    }
  } else if (decoding == HeatmapDecoding::kDark) {
    if (x < 1 || y < 1 || x > w - 2 || y > h - 2)
      return peak;  // No neighbourhood: keep the argmax.
    cv::Mat smooth;
    const int k = 2 * static_cast<int>(std::ceil(3 * dark_sigma)) + 1;
    cv::GaussianBlur(heatmap, smooth, cv::Size(k, k), dark_sigma, dark_sigma, cv::BORDER_CONSTANT);
    // Keep the peak height (blurring lowers it) so the log is well scaled.
    double smooth_max = 0;
    cv::minMaxLoc(smooth, nullptr, &smooth_max);
    if (smooth_max <= 0) return peak;
    smooth *= max_value / smooth_max;
    auto L = [&](int xx, int yy) {
      return std::log(std::max(1e-10, static_cast<double>(smooth.at<float>(yy, xx))));
    };
    const double dx = 0.5 * (L(x + 1, y) - L(x - 1, y));
    const double dy = 0.5 * (L(x, y + 1) - L(x, y - 1));
    const double dxx = L(x + 1, y) - 2 * L(x, y) + L(x - 1, y);
    const double dyy = L(x, y + 1) - 2 * L(x, y) + L(x, y - 1);
    const double dxy =
        0.25 * (L(x + 1, y + 1) - L(x + 1, y - 1) - L(x - 1, y + 1) + L(x - 1, y - 1));
    const double det = dxx * dyy - dxy * dxy;
    // A maximum has a negative definite Hessian; otherwise the quadratic
    // model says nothing about where the peak is.
    if (dxx < 0 && det > 1e-12) {
      const double ox = -(dyy * dx - dxy * dy) / det;
      const double oy = -(-dxy * dx + dxx * dy) / det;
      // One cell at most: a larger step means the model does not fit.
      if (std::abs(ox) <= 1.0 && std::abs(oy) <= 1.0) {
        peak.x += ox;
        peak.y += oy;
      }
    }
  }
  return peak;
}

}  // namespace touchline
