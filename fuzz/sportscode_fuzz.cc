// Sportscode XML (`tags import --format sportscode`).
#include "fuzz_target.h"
#include "touchline/tagging/tag_io.h"

namespace {
void Run(std::string_view data) { (void)touchline::tagging::ParseSportscodeXml(data, "code.xml"); }
}  // namespace
TOUCHLINE_FUZZ_TARGET(sportscode, Run);
