// YOLO data.yaml (the subset Touchline reads).
#include "fuzz_target.h"
#include "touchline/detect/yolo_dataset.h"

namespace {
void Run(std::string_view data) { (void)touchline::ParseYoloDataYaml(data, "data.yaml"); }
}  // namespace
TOUCHLINE_FUZZ_TARGET(yolo_yaml, Run);
