#include "touchline/pipeline/stage.h"

#include <opencv2/imgproc.hpp>

namespace touchline {

std::vector<Box> FrameWork::PeopleBoxes() const {
  std::vector<Box> boxes;
  boxes.reserve(people.size());
  for (const auto& d : people) boxes.push_back(d.box);
  return boxes;
}

cv::Mat WarmUpFrame(cv::Size size, int shift_px) {
  cv::Mat noise(size.height, size.width + shift_px, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(noise, noise, cv::Size(0, 0), 1.5);
  return noise(cv::Rect(shift_px, 0, size.width, size.height)).clone();
}

cv::Mat WarmUpGray(cv::Size size, int shift_px) {
  cv::Mat gray;
  cv::cvtColor(WarmUpFrame(size, shift_px), gray, cv::COLOR_BGR2GRAY);
  return gray;
}

const cv::Mat& FrameWork::Gray() {
  if (gray.empty() && !frame.image.empty()) cv::cvtColor(frame.image, gray, cv::COLOR_BGR2GRAY);
  return gray;
}

}  // namespace touchline
