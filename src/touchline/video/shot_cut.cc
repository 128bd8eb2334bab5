#include "touchline/video/shot_cut.h"

#include <algorithm>
#include <numeric>
#include <opencv2/imgproc.hpp>

namespace touchline {

Status ShotCutOptions::Validate() const {
  if (structure_width_px < 8) return InvalidArgument("shot_cut.structure_width_px must be >= 8");
  if (hue_bins < 2 || saturation_bins < 2) {
    return InvalidArgument("shot_cut.hue_bins and shot_cut.saturation_bins must be >= 2");
  }
  if (!(high_threshold > 0 && high_threshold <= 1)) {
    return InvalidArgument("shot_cut.high_threshold must be in (0, 1]");
  }
  if (!(low_threshold > 0 && low_threshold <= high_threshold)) {
    return InvalidArgument("shot_cut.low_threshold must be in (0, high_threshold]");
  }
  if (!(adaptive_ratio >= 1)) return InvalidArgument("shot_cut.adaptive_ratio must be >= 1");
  if (window_frames < 1) return InvalidArgument("shot_cut.window_frames must be >= 1");
  if (min_shot_frames < 0) return InvalidArgument("shot_cut.min_shot_frames must be >= 0");
  return OkStatus();
}

ShotCutDetector::ShotCutDetector(ShotCutOptions options) : options_(options) {}

void ShotCutDetector::Reset() {
  previous_hist_.release();
  previous_gray_.release();
  recent_.clear();
  frames_since_cut_ = 0;
}

Result<ShotCutMeasure> ShotCutDetector::Push(const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    return InvalidArgument("shot-cut detection needs a non-empty 8-bit BGR frame");
  }
  // The histogram uses a larger image than the structure: colours of small
  // regions (a scoreboard, the ball) should count little, but not vanish.
  // Both come from one area-averaged reduction of the frame (the structure
  // image is reduced again from it): a 1080p frame is read once, not twice.
  // The reduction is by a whole factor (at most 256 px wide), which is
  // OpenCV's fast area path: 1920x1080 -> 240x135 takes a third of the
  // time of 256x144. A power-of-two factor is taken as halvings (the same
  // block means, up to rounding), which OpenCV does fastest: 1.8 -> 0.8 ms
  // for 1920x1080 -> 240x135 (bench/RESULTS.md, seventh session).
  cv::Mat small, gray, hsv, hist, mid;
  const int factor = (bgr.cols + 255) / 256;
  const cv::Size target(std::max(1, bgr.cols / factor), std::max(1, bgr.rows / factor));
  mid = bgr;
  int left = factor;
  while (left % 2 == 0 && mid.cols % 2 == 0 && mid.rows % 2 == 0) {
    cv::Mat half;
    cv::resize(mid, half, cv::Size(mid.cols / 2, mid.rows / 2), 0, 0, cv::INTER_AREA);
    mid = half;
    left /= 2;
  }
  if (mid.size() != target) {
    cv::Mat reduced;
    cv::resize(mid, reduced, target, 0, 0, cv::INTER_AREA);
    mid = reduced;
  }
  const double scale = static_cast<double>(options_.structure_width_px) / bgr.cols;
  const int h = std::max(8, static_cast<int>(bgr.rows * scale + 0.5));
  cv::resize(mid, small, cv::Size(options_.structure_width_px, h), 0, 0, cv::INTER_AREA);
  cv::cvtColor(small, gray, cv::COLOR_BGR2GRAY);
  gray.convertTo(gray, CV_32F);
  cv::GaussianBlur(gray, gray, cv::Size(3, 3), 0);
  cv::cvtColor(mid, hsv, cv::COLOR_BGR2HSV);
  const int channels[] = {0, 1};
  const int sizes[] = {options_.hue_bins, options_.saturation_bins};
  const float hue_range[] = {0, 180}, sat_range[] = {0, 256};
  const float* ranges[] = {hue_range, sat_range};
  cv::calcHist(&hsv, 1, channels, cv::Mat(), hist, 2, sizes, ranges);
  cv::normalize(hist, hist, 1, 0, cv::NORM_L1);

  ShotCutMeasure m;
  if (!previous_hist_.empty()) {
    m.histogram_distance =
        std::clamp(cv::compareHist(previous_hist_, hist, cv::HISTCMP_BHATTACHARYYA), 0.0, 1.0);
    cv::Mat ncc;
    if (previous_gray_.size() == gray.size()) {
      cv::matchTemplate(previous_gray_, gray, ncc, cv::TM_CCOEFF_NORMED);
      m.structure_distance = std::clamp(1.0 - static_cast<double>(ncc.at<float>(0, 0)), 0.0, 1.0);
    } else {
      m.structure_distance = 1.0;  // The frame size changed: a new source.
    }
    m.score = 0.5 * m.histogram_distance + 0.5 * m.structure_distance;
    const double mean = recent_.empty()
                            ? 0.0
                            : std::accumulate(recent_.begin(), recent_.end(), 0.0) / recent_.size();
    const bool strong = m.score > options_.high_threshold;
    const bool relative = m.score > options_.low_threshold &&
                          m.score > options_.adaptive_ratio * std::max(mean, 0.01);
    m.cut = (strong || relative) && frames_since_cut_ >= options_.min_shot_frames;
  }
  ++frames_since_cut_;
  if (m.cut) {
    frames_since_cut_ = 0;
    recent_.clear();  // The new shot's own motion sets the new baseline.
  } else if (!previous_hist_.empty()) {
    recent_.push_back(m.score);
    if (static_cast<int>(recent_.size()) > options_.window_frames) recent_.pop_front();
  }
  previous_hist_ = hist;
  previous_gray_ = gray;
  return m;
}

}  // namespace touchline
