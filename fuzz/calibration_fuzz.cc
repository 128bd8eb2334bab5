// calib.json (`--calibration`) and the points file of `touchline calibrate`.
#include "fuzz_target.h"
#include "touchline/calib/calibration_file.h"
#include "touchline/util/json.h"

namespace {
void Run(std::string_view data) {
  auto json = touchline::ParseJson(data, "calib.json");
  if (!json) return;
  (void)touchline::CalibrationFromJson(*json, "calib.json");
  (void)touchline::ParseCorrespondences(*json, "points.json");
}
}  // namespace
TOUCHLINE_FUZZ_TARGET(calibration, Run);
