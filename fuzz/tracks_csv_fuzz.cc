// tracks.csv (`analyze` output, read by `stats`, `events`, the server).
#include "fuzz_target.h"
#include "touchline/io/event_tracking.h"
#include "touchline/track/tracking_table.h"

namespace {
void Run(std::string_view data) {
  (void)touchline::ParseTrackingCsv(data, "tracks.csv");
  (void)touchline::io::ParseTouchlineTracks(data, "tracks.csv");
}
}  // namespace
TOUCHLINE_FUZZ_TARGET(tracks_csv, Run);
