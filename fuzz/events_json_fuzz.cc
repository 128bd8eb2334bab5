// events.json (`analyze`/`events` output, `tags import --format touchline-events`).
#include "fuzz_target.h"
#include "touchline/events/event.h"
#include "touchline/tagging/event_tags.h"

namespace {
void Run(std::string_view data) {
  (void)touchline::events::ParseEventsJson(data, "events.json");
  (void)touchline::tagging::ParseTouchlineEventsAsTags(data, "events.json");
}
}  // namespace
TOUCHLINE_FUZZ_TARGET(events_json, Run);
