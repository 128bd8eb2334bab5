// MOT txt (ground truth, tracker output, public detections) and seqinfo.ini.
#include "fuzz_target.h"
#include "touchline/io/mot.h"

namespace {
void Run(std::string_view data) {
  (void)touchline::ParseMot(data, "fuzz.txt");
  (void)touchline::ParseSeqInfo(data, "seqinfo.ini");
}
}  // namespace
TOUCHLINE_FUZZ_TARGET(mot, Run);
