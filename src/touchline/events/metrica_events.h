// Metrica Sports event data in provider terms: the JSON of the sample games
// ({"data": [{"type": {"name"}, "subtypes", "start": {"frame", "time", "x",
// "y"}, "end", "team", "from", "to", "period"}, ...]}) and the CSV (Team,
// Type, Subtype, Period, Start Frame, Start Time [s], ...). One parser for
// both users: reference events for scoring detectors (`eval events`) and
// `tags import --format metrica-json|metrica-csv` (tagging maps them to
// codes). Also the mapping between Touchline's event vocabulary and
// Metrica's (doc/events.md).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "touchline/events/event.h"
#include "touchline/util/status.h"

namespace touchline::events {

struct MetricaEvent {
  std::string where;    // Where it was read, for messages: "file: data[i]" or "file:line".
  int index = 0;        // Metrica's own 1-based index (the row number in a CSV).
  std::string type;     // "PASS", "CARRY", "BALL LOST", ...
  std::string subtype;  // Subtypes joined with "-" ("GROUND-WON"); empty when none.
  std::string team;     // Team name ("Team A").
  int period = 1;
  long long start_frame = 0, end_frame = 0;
  double start_s = 0, end_s = 0;
  std::string from, to;                                  // Player names.
  std::optional<double> start_x, start_y, end_x, end_y;  // Metrica's 0..1, from the top left.
};

// Errors name the file and the event (data[i]) or line, and the field.
Result<std::vector<MetricaEvent>> ParseMetricaEventsJson(std::string_view text,
                                                         std::string_view source);
Result<std::vector<MetricaEvent>> ReadMetricaEventsJsonFile(const std::filesystem::path& path);
// The CSV: columns Team, Type, Subtype, Period, Start Time [s], End Time [s],
// From, To, Start X, Start Y, End X, End Y are required, Start Frame and End
// Frame are read when present; empty or NaN coordinates are absent.
Result<std::vector<MetricaEvent>> ParseMetricaEventsCsv(std::string_view text,
                                                        std::string_view source);

// The eight Metrica types scored by `touchline eval events`.
const std::vector<std::string>& MetricaScoredTypes();

// Metrica type for a Touchline event, or nullopt when Metrica has none
// (goal: Metrica logs it as a SHOT subtype). Mapping in doc/events.md:
// pass/success -> PASS, pass/failure -> BALL LOST, carry -> CARRY, recovery
// and interception -> RECOVERY, ball_lost -> BALL LOST, challenge ->
// CHALLENGE, shot -> SHOT, ball_out -> BALL OUT, restarts -> SET PIECE.
std::optional<std::string> MetricaTypeOf(const Event& event);

}  // namespace touchline::events
