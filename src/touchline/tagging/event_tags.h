// Detected events (events.json of `touchline events`, events/event.h) as
// tags of the analyst `auto`, so the web UI shows the detector as a lane and
// the agreement tools judge it like any analyst. Codes: passes, carries and
// shots take the built-in schema's codes (attacking.pass.<type>,
// attacking.dribble.carry, attacking.shot.open_play/set_piece); every other
// event is events.<type> (events.recovery, events.throw_in, ...). The table
// is in doc/formats.md.
#pragma once

#include <string_view>
#include <vector>

#include "touchline/events/event.h"
#include "touchline/tagging/tag_io.h"
#include "touchline/util/status.h"

namespace touchline::tagging {

// The analyst the detector's tags belong to.
inline constexpr std::string_view kAutoAnalyst = "auto";

// One tag per event: start/end from start_s/end_s, team "A" (home) or "B"
// (away) as in tracks.csv, players [player, receiver], the start position,
// outcome and pass type as qualifiers, confidence and engine in the notes.
std::vector<ImportedTag> TagsFromEvents(const std::vector<events::Event>& events);

// Parses events.json text; errors name the file and the event.
Result<std::vector<ImportedTag>> ParseTouchlineEventsAsTags(std::string_view text,
                                                            std::string_view source);

}  // namespace touchline::tagging
