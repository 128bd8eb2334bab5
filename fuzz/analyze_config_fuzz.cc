// analyze config JSON (`analyze --config`).
#include "fuzz_target.h"
#include "touchline/pipeline/analyze_options.h"
#include "touchline/util/json.h"

namespace {
void Run(std::string_view data) {
  auto json = touchline::ParseJson(data, "config.json");
  if (!json) return;
  touchline::AnalyzeOptions options;
  if (touchline::ApplyAnalyzeConfig(*json, "config.json", &options)) {
    options.ApplyModeDefaults();
    (void)options.Validate();
  }
}
}  // namespace
TOUCHLINE_FUZZ_TARGET(analyze_config, Run);
