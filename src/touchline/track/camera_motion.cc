#include "touchline/track/camera_motion.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace touchline {
namespace {

Result<cv::Mat> ShrunkGray(const cv::Mat& image, double downscale, std::string_view what) {
  if (image.empty()) return InvalidArgument(fmt::format("camera motion: {} image is empty", what));
  if (image.depth() != CV_8U || (image.channels() != 1 && image.channels() != 3)) {
    return InvalidArgument(fmt::format("camera motion: {} image must be 8-bit gray or BGR", what));
  }
  cv::Mat gray;
  if (image.channels() == 3) {
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
  } else {
    gray = image;
  }
  if (downscale == 1.0) return gray.clone();
  cv::Mat small;
  cv::resize(gray, small, cv::Size(), 1.0 / downscale, 1.0 / downscale, cv::INTER_AREA);
  return small;
}

// Motion between already shrunk gray frames; boxes in full-resolution pixels.
// `carried` (may be null) are corners of `prev` to follow instead of finding
// new ones when enough of them lie on the background; on return it holds
// the inliers where they landed in `cur` (empty: find afresh next time).
Result<CameraMotionEstimate> EstimateShrunk(const cv::Mat& prev, const cv::Mat& cur, const std::vector<Box>& boxes,
                                            const CameraMotionOptions& o, double factor,
                                            std::vector<cv::Point2f>* carried = nullptr) {
  if (prev.size() != cur.size()) {
    return InvalidArgument(fmt::format("camera motion: frame size changed from {}x{} to {}x{} (shrunk)", prev.cols,
                                       prev.rows, cur.cols, cur.rows));
  }
  CameraMotionEstimate est;
  cv::Mat mask(prev.size(), CV_8U, cv::Scalar(0));
  const int bx = static_cast<int>(std::round(prev.cols * o.border_fraction));
  const int by = static_cast<int>(std::round(prev.rows * o.border_fraction));
  if (prev.cols - 2 * bx <= 0 || prev.rows - 2 * by <= 0) return est;
  mask(cv::Rect(bx, by, prev.cols - 2 * bx, prev.rows - 2 * by)).setTo(255);
  const double s = 1.0 / factor;
  for (const Box& b : boxes) {
    const double mx = b.w_px * o.box_margin, my = b.h_px * o.box_margin;
    cv::Rect r(static_cast<int>(std::floor((b.x_px - mx) * s)), static_cast<int>(std::floor((b.y_px - my) * s)),
               static_cast<int>(std::ceil((b.w_px + 2 * mx) * s)) + 1,
               static_cast<int>(std::ceil((b.h_px + 2 * my) * s)) + 1);
    r &= cv::Rect(0, 0, mask.cols, mask.rows);
    if (r.area() > 0) mask(r).setTo(0);
  }
  std::vector<cv::Point2f> from;
  if (carried != nullptr) {
    // The carried corners that are still on the background of `prev`.
    for (const cv::Point2f& p : *carried) {
      const int x = static_cast<int>(p.x), y = static_cast<int>(p.y);
      if (x >= 0 && y >= 0 && x < mask.cols && y < mask.rows && mask.at<unsigned char>(y, x)) from.push_back(p);
    }
    carried->clear();
    if (static_cast<double>(from.size()) < o.refill_fraction * o.max_corners) from.clear();
  }
  if (from.empty()) {
    cv::goodFeaturesToTrack(prev, from, o.max_corners, o.quality_level, o.min_distance_px, mask, 3, false, 0.04);
  }
  if (static_cast<int>(from.size()) < o.min_inliers) return est;
  std::vector<cv::Point2f> to;
  std::vector<unsigned char> status;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(prev, cur, from, to, status, err);
  std::vector<cv::Point2f> a, b;
  for (size_t i = 0; i < from.size(); ++i) {
    if (status[i]) {
      a.push_back(from[i]);
      b.push_back(to[i]);
    }
  }
  est.tracked_points = static_cast<int>(a.size());
  if (est.tracked_points < o.min_inliers) return est;
  std::vector<unsigned char> inlier_mask;
  cv::Mat m = cv::estimateAffinePartial2D(a, b, inlier_mask, cv::RANSAC, o.ransac_threshold_px);
  if (m.empty()) return est;
  est.inliers = cv::countNonZero(inlier_mask);
  if (est.inliers < o.min_inliers) return est;
  if (carried != nullptr && o.refill_fraction < 1.0) {
    for (size_t i = 0; i < b.size(); ++i) {
      if (inlier_mask[i]) carried->push_back(b[i]);
    }
  }
  // Shrinking is x_small = s x, so the full-resolution transform keeps the
  // linear part and scales the translation back up.
  est.image_from_previous = cv::Matx23d(m.at<double>(0, 0), m.at<double>(0, 1), m.at<double>(0, 2) * factor,
                                        m.at<double>(1, 0), m.at<double>(1, 1), m.at<double>(1, 2) * factor);
  est.valid = true;
  return est;
}

}  // namespace

double CameraMotionDownscale(const CameraMotionOptions& options, int width) {
  if (options.max_width_px <= 0 || width <= 0) return options.downscale;
  return std::max(options.downscale, static_cast<double>(width) / options.max_width_px);
}

Status CameraMotionOptions::Validate() const {
  auto bad = [](std::string_view field, double v, std::string_view bound) {
    return InvalidArgument(fmt::format("camera motion option {} = {}: must be {}", field, v, bound));
  };
  if (!(downscale >= 1.0) || !std::isfinite(downscale)) return bad("downscale", downscale, ">= 1");
  if (max_width_px < 0) return bad("max_width_px", max_width_px, ">= 0 (0: no cap)");
  if (max_corners < 1) return bad("max_corners", max_corners, ">= 1");
  if (!(quality_level > 0 && quality_level < 1)) return bad("quality_level", quality_level, "in (0, 1)");
  if (!(min_distance_px >= 0) || !std::isfinite(min_distance_px)) return bad("min_distance_px", min_distance_px, ">= 0");
  if (!(box_margin >= 0 && box_margin <= 1)) return bad("box_margin", box_margin, "in [0, 1]");
  if (!(border_fraction >= 0 && border_fraction < 0.5)) return bad("border_fraction", border_fraction, "in [0, 0.5)");
  if (!(ransac_threshold_px > 0) || !std::isfinite(ransac_threshold_px)) {
    return bad("ransac_threshold_px", ransac_threshold_px, "> 0");
  }
  if (min_inliers < 3) return bad("min_inliers", min_inliers, ">= 3");
  if (!(refill_fraction >= 0 && refill_fraction <= 1)) return bad("refill_fraction", refill_fraction, "in [0, 1]");
  return OkStatus();
}

Result<CameraMotionEstimate> EstimateCameraMotion(const cv::Mat& previous, const cv::Mat& current,
                                                  const std::vector<Box>& previous_boxes,
                                                  const CameraMotionOptions& options) {
  TL_RETURN_IF_ERROR(options.Validate());
  if (previous.size() != current.size()) {
    return InvalidArgument(fmt::format("camera motion: frame size changed from {}x{} to {}x{}", previous.cols,
                                       previous.rows, current.cols, current.rows));
  }
  const double factor = CameraMotionDownscale(options, current.cols);
  TL_ASSIGN_OR_RETURN(cv::Mat prev, ShrunkGray(previous, factor, "previous"));
  TL_ASSIGN_OR_RETURN(cv::Mat cur, ShrunkGray(current, factor, "current"));
  try {
    return EstimateShrunk(prev, cur, previous_boxes, options, factor);
  } catch (const cv::Exception& e) {
    return InternalError(fmt::format("camera motion: OpenCV: {}", e.what()));
  }
}

Result<CameraMotionEstimate> CameraMotionTracker::Process(const cv::Mat& frame, const std::vector<Box>& boxes) {
  TL_RETURN_IF_ERROR(options_.Validate());
  const double factor = CameraMotionDownscale(options_, frame.cols);
  TL_ASSIGN_OR_RETURN(cv::Mat cur, ShrunkGray(frame, factor, "current"));
  CameraMotionEstimate est;
  if (!previous_.empty()) {
    try {
      TL_ASSIGN_OR_RETURN(est, EstimateShrunk(previous_, cur, previous_boxes_, options_, factor, &corners_));
    } catch (const cv::Exception& e) {
      return InternalError(fmt::format("camera motion: OpenCV: {}", e.what()));
    }
  }
  if (previous_.size() != cur.size()) corners_.clear();
  previous_ = cur;
  previous_boxes_ = boxes;
  return est;
}

}  // namespace touchline
