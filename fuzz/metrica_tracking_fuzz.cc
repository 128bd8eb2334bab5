// Metrica tracking: the two-file CSV (home, away) and FIFA EPTS (text +
// metadata XML). An input holds both parts, split at the first "\n====\n".
#include "fuzz_target.h"
#include "touchline/io/event_tracking.h"

namespace {
void Run(std::string_view data) {
  const auto [first, second] = touchline::fuzz::SplitInput(data, "\n====\n");
  (void)touchline::io::ParseMetricaCsv(first, second, "home.csv", "away.csv");
  (void)touchline::io::ParseMetricaEpts(second, first, "tracking.txt", "metadata.xml");
}
}  // namespace
TOUCHLINE_FUZZ_TARGET(metrica_tracking, Run);
