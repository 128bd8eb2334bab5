// YOLO label files (`eval detection`, training data) and pitch-keypoint
// labels (`eval calibration`).
#include "fuzz_target.h"
#include "touchline/detect/yolo_dataset.h"
#include "touchline/io/calibration_labels.h"

namespace {
void Run(std::string_view data) {
  (void)touchline::ReadYoloLabels(touchline::fuzz::WriteScratchFile("frame.txt", data), 4);
  (void)touchline::ParseKeypointLabel(data, "frame.txt", cv::Size(1920, 1080));
}
}  // namespace
TOUCHLINE_FUZZ_TARGET(yolo_labels, Run);
