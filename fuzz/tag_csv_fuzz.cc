// Touchline tag CSV (`tags import --format csv`) and roster CSV (`tags roster`).
#include "fuzz_target.h"
#include "touchline/tagging/tag_commands.h"
#include "touchline/tagging/tag_io.h"

namespace {
void Run(std::string_view data) {
  (void)touchline::tagging::ParseTagCsv(data, "tags.csv");
  (void)touchline::tagging::ParseRosterCsv(data, "roster.csv");
}
}  // namespace
TOUCHLINE_FUZZ_TARGET(tag_csv, Run);
