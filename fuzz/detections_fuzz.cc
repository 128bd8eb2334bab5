// detections.jsonl (`touchline detect` output, `track --detections` input).
#include "fuzz_target.h"
#include "touchline/detect/detections_file.h"

namespace {
void Run(std::string_view data) {
  (void)touchline::ReadDetectionsFile(touchline::fuzz::WriteScratchFile("detections.jsonl", data));
}
}  // namespace
TOUCHLINE_FUZZ_TARGET(detections, Run);
