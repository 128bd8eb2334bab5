// Readers of tracking data into the events module's model (events/
// tracking_data.h): FIFA EPTS as Metrica Sports writes it (raw text plus its
// metadata XML), Metrica's CSV pair (home and away files), and Touchline's
// own tracks.csv. Every reader converts to Touchline's pitch frame
// (doc/concepts.md), fills speeds and attacking directions, and reports
// malformed input with file, line and field.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "touchline/events/tracking_data.h"
#include "touchline/util/status.h"

namespace touchline::io {

// kSportecXml, kTracabDat, kSkillCorner and kPff are read by provider_tracking.h.
enum class TrackingFormat {
  kMetricaEpts,
  kMetricaCsv,
  kTouchlineTracks,
  kSportecXml,
  kTracabDat,
  kSkillCorner,
  kPff
};
// "metrica-epts", "metrica-csv", "touchline", "sportec", "tracab", "skillcorner", "pff"
std::string_view ToString(TrackingFormat format);
Result<TrackingFormat> TrackingFormatFromString(std::string_view name);

// Guesses the format from the start of `path`: "frame:x,y;..." is EPTS, the
// same with a ball part "x,y,z,speed,H|A,Alive|Dead" is TRACAB .dat, a
// Metrica CSV starts with ",,,Home" or ",,,Away", a tracks.csv with its
// header, DFL positions are XML with <PutDataRequest> and <Positions>,
// SkillCorner JSON lines name "ball_data" and "player_data", PFF's
// "gameRefId" and "homePlayers". The
// error says what was seen.
Result<TrackingFormat> SniffTrackingFormat(const std::filesystem::path& path);

// EPTS metadata: pitch size, frame rate, periods, teams, players, and the
// data format specification (which channel is in which register).
// `tracking` is the raw text file.
Result<events::TrackingData> ReadMetricaEpts(const std::filesystem::path& tracking,
                                             const std::filesystem::path& metadata);
Result<events::TrackingData> ParseMetricaEpts(std::string_view tracking_text,
                                              std::string_view metadata_xml,
                                              std::string_view tracking_source,
                                              std::string_view metadata_source);

// Metrica CSV: one file per team (three header rows: team, jersey, column
// names; then Period, Frame, Time [s], x/y pairs, Ball x/y), coordinates
// 0..1 from the top left. Goalkeepers are not marked in the files: the
// player of each team whose mean x is nearest a goal line is taken as one.
struct MetricaCsvOptions {
  double pitch_length_m = 105;  // Metrica's sample data is 105 x 68 m (their README).
  double pitch_width_m = 68;
  Status Validate() const;
};
Result<events::TrackingData> ReadMetricaCsv(const std::filesystem::path& home,
                                            const std::filesystem::path& away,
                                            const MetricaCsvOptions& options = {});
Result<events::TrackingData> ParseMetricaCsv(std::string_view home_text, std::string_view away_text,
                                             std::string_view home_source,
                                             std::string_view away_source,
                                             const MetricaCsvOptions& options = {});

// Touchline's tracks.csv (`touchline analyze`): players with team A (home)
// or B (away) and a pitch position; the ball's row; rows without pitch
// position, referees and players without a team are skipped. Pitch size is
// not in the file, so it comes from the options.
struct TouchlineTracksOptions {
  double pitch_length_m = 105;
  double pitch_width_m = 68;
  Status Validate() const;
};
Result<events::TrackingData> ReadTouchlineTracks(const std::filesystem::path& path,
                                                 const TouchlineTracksOptions& options = {});
Result<events::TrackingData> ParseTouchlineTracks(std::string_view text, std::string_view source,
                                                  const TouchlineTracksOptions& options = {});

// Goalkeepers for sources that do not mark them (Metrica CSV, TRACAB): the
// player of each team whose mean x within each period is farthest from
// halfway, averaged over the periods.
void InferGoalkeepers(events::TrackingData& data);

// Reads `path` in `format` (sniffed when empty). EPTS, Sportec, TRACAB,
// SkillCorner and PFF (its metadata JSON; the rosters are the file of that
// name with "metadata" replaced by "rosters")
// need `metadata` (EPTS defaults to metadata.xml beside the tracking);
// Metrica CSV takes the home file as `path` and the away file as `metadata`
// (or finds "..._away.csv" / "Away" beside a "..._home.csv" / "Home" file).
Result<events::TrackingData> ReadTrackingForEvents(
    const std::filesystem::path& path, const std::optional<std::filesystem::path>& metadata,
    std::optional<TrackingFormat> format);

}  // namespace touchline::io
