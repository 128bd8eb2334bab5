// Metrica event data, CSV and JSON: as tags (`tags import --format
// metrica-csv|metrica-json`) and as reference events (`eval events`).
#include "fuzz_target.h"
#include "touchline/events/metrica_events.h"
#include "touchline/tagging/tag_io.h"

namespace {
void Run(std::string_view data) {
  touchline::tagging::MetricaImportOptions options;
  (void)touchline::tagging::ParseMetricaEventsCsv(data, "events.csv", options);
  (void)touchline::tagging::ParseMetricaEventsJson(data, "events.json", options);
  options.map_to_builtin = false;
  (void)touchline::tagging::ParseMetricaEventsCsv(data, "events.csv", options);
  (void)touchline::events::ParseMetricaEventsJson(data, "events.json");
  (void)touchline::events::ParseMetricaEventsCsv(data, "events.csv");
}
}  // namespace
TOUCHLINE_FUZZ_TARGET(metrica_events, Run);
