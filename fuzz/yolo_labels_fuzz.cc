// YOLO label files (`eval detection`, training data) and pitch-keypoint
// labels (`eval calibration`).
#include "fuzz_target.h"
#include "touchline/detect/yolo_dataset.h"
#include "touchline/metrics/calibration_eval.h"

namespace {
void Run(std::string_view data) {
  (void)touchline::ReadYoloLabels(touchline::fuzz::WriteScratchFile("frame.txt", data), 4);
  (void)touchline::ParseKeypointLabel(data, "frame.txt", cv::Size(1920, 1080));
}
}  // namespace
TOUCHLINE_FUZZ_TARGET(yolo_labels, Run);
