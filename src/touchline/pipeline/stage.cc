#include "touchline/pipeline/stage.h"

#include <opencv2/imgproc.hpp>

namespace touchline {

std::vector<Box> FrameWork::PeopleBoxes() const {
  std::vector<Box> boxes;
  boxes.reserve(people.size());
  for (const auto& d : people) boxes.push_back(d.box);
  return boxes;
}

const cv::Mat& FrameWork::Gray() {
  if (gray.empty() && !frame.image.empty()) cv::cvtColor(frame.image, gray, cv::COLOR_BGR2GRAY);
  return gray;
}

}  // namespace touchline
