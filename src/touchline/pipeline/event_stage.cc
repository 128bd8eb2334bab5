#include "touchline/pipeline/event_stage.h"

#include "touchline/events/rule_engine.h"
#include "touchline/io/event_tracking.h"
#include "touchline/util/file.h"

namespace touchline {

Result<EventStageSummary> RunEventStage(const std::filesystem::path& dir, double pitch_length_m,
                                        double pitch_width_m) {
  io::TouchlineTracksOptions options;
  options.pitch_length_m = pitch_length_m;
  options.pitch_width_m = pitch_width_m;
  TL_ASSIGN_OR_RETURN(auto tracking, io::ReadTouchlineTracks(dir / "tracks.csv", options));
  // The tracks.csv beside events.json: `dir` is analyze's staging folder,
  // gone once the outputs are published (and different in every run).
  tracking.source = "tracks.csv";
  EventStageSummary summary;
  for (const auto& f : tracking.frames) summary.frames_with_ball += f.ball.has_value();
  if (summary.frames_with_ball == 0) return summary;
  TL_ASSIGN_OR_RETURN(auto detected, events::DetectEventsByRules(tracking));
  TL_RETURN_IF_ERROR(WriteFileAtomic(
      dir / "events.json", events::FormatEventsJson(detected.events, detected.spans, &tracking)));
  TL_RETURN_IF_ERROR(WriteFileAtomic(dir / "events.csv", events::FormatEventsCsv(detected.events)));
  summary.written = true;
  summary.events = static_cast<int>(detected.events.size());
  return summary;
}

}  // namespace touchline
