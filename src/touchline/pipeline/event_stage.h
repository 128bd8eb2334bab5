// The events stage of `touchline analyze` (post-match): the rule engine
// (events/rule_engine.h) over the run's refined tracks.csv, writing
// events.json and events.csv beside it when the ball was tracked on the
// pitch (doc/events.md, doc/formats.md).
#pragma once

#include <filesystem>

#include "touchline/util/status.h"

namespace touchline {

struct EventStageSummary {
  bool written = false;  // false: no ball with a pitch position in tracks.csv.
  int events = 0;
  int frames_with_ball = 0;
};

// Reads DIR/tracks.csv (pitch size as given) and writes DIR/events.json and
// DIR/events.csv. A tracks.csv the events model refuses is an error naming it.
Result<EventStageSummary> RunEventStage(const std::filesystem::path& dir, double pitch_length_m,
                                        double pitch_width_m);

}  // namespace touchline
