// pose.csv (`analyze --pose` output, read by the pose API and `pose` commands).
#include "fuzz_target.h"
#include "touchline/pose/pose_table.h"

namespace {
void Run(std::string_view data) { (void)touchline::ParsePoseCsv(data, "pose.csv"); }
}  // namespace
TOUCHLINE_FUZZ_TARGET(pose_csv, Run);
