// CVAT XML point annotations (`eval calibration` on SoccerTrack cameras).
#include "fuzz_target.h"
#include "touchline/io/calibration_labels.h"

namespace {
void Run(std::string_view data) {
  (void)touchline::ReadCvatPoints(touchline::fuzz::WriteScratchFile("camera.xml", data));
}
}  // namespace
TOUCHLINE_FUZZ_TARGET(cvat, Run);
