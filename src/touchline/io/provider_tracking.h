// Readers of providers' tracking beyond Metrica (event_tracking.h) into the
// events module's model: DFL / Sportec positional XML with its match
// information XML, TRACAB's .dat text with its XML metadata, SkillCorner v3
// JSON lines with their meta data JSON, and PFF FC JSON lines with their
// metadata and rosters JSON. All convert the provider's centred, y-up
// coordinates (metres; TRACAB centimetres) to Touchline's pitch frame (doc/concepts.md): x = xc +
// L/2, y = W/2 - yc. Times are frame number / frame rate, the provider's clock. Malformed input and
// metadata that does not belong to the tracking are errors naming the file and line.
#pragma once

#include <filesystem>
#include <string_view>

#include "touchline/events/tracking_data.h"
#include "touchline/util/status.h"

namespace touchline::io {

// DFL (Sportec Solutions) positions: <PutDataRequest><Positions> with one
// <FrameSet GameSection TeamId PersonId> per person and half, <Frame N X Y>
// in metres from the centre spot, y up (kloppy: origin centre, y bottom to
// top). The
// match information XML (<MatchInformation>) gives the pitch size
// (Environment PitchX / PitchY), the teams (Role home / guest) and players
// (PlayingPosition "TW" = goalkeeper). DFL data is 25 Hz and numbers frames
// from 10000 in the first half and 100000 in the second, so time_s = N / 25
// (kloppy's period starts 400 s and 4000 s for the sample). The metadata
// states no attacking direction: it is inferred (InferAttackDirections).
// FrameSets of TeamId "referee" are skipped; the ball's BallStatus and
// BallPossession are not kept (the model has no place for them).
inline constexpr double kSportecFrameRate = 25;
Result<events::TrackingData> ReadSportecTracking(const std::filesystem::path& positions,
                                                 const std::filesystem::path& metadata);
Result<events::TrackingData> ParseSportecTracking(std::string_view positions_xml,
                                                  std::string_view metadata_xml,
                                                  std::string_view positions_source,
                                                  std::string_view metadata_source);

// TRACAB .dat: one line per frame, "frame:team,target,jersey,x,y,speed;...;:
// ballx,bally,ballz,speed,owner,state[,...];:" in centimetres from the centre
// spot, y up. Team 1 is home, 0 away; referees (3) and unassigned targets
// (4, -1) are skipped. The XML metadata (<TracabMetaData> or <OptaMetaData>
// with a <match iFrameRateFps fPitchXSizeMeters fPitchYSizeMeters> and its
// <period iStartFrame iEndFrame> elements; HomeTeam / AwayTeam players with
// PlayerId and JerseyNo when present) gives the pitch, rate and periods.
// Frames outside every period (half time) are skipped. Players are found by
// team and jersey; without a roster their id is "home_<jersey>". TRACAB
// marks no goalkeepers: the deepest player of each team is taken as one, as
// for Metrica CSV. Directions are inferred.
Result<events::TrackingData> ReadTracabDat(const std::filesystem::path& tracking,
                                           const std::filesystem::path& metadata);
Result<events::TrackingData> ParseTracabDat(std::string_view tracking_text,
                                            std::string_view metadata_xml,
                                            std::string_view tracking_source,
                                            std::string_view metadata_source);

// SkillCorner v3 tracking: JSON lines {"frame", "timestamp", "period",
// "ball_data": {"x", "y", "z"}, "player_data": [{"x", "y", "player_id"}]}
// in metres from the centre spot, y up (kloppy: origin centre, y bottom to
// top), with the match's meta data JSON ("pitch_length", "pitch_width",
// "home_team"/"away_team" ids, "players" with "id", "team_id" and
// "player_role" acronym "GK", "home_team_side" per period:
// "left_to_right" / "right_to_left", taken as stated). SkillCorner is 10 Hz:
// time_s = frame / 10 (kloppy's period starts for the fixture: 1 s and
// 6097.7 s); the "timestamp" field is not used. Frames whose period is null
// (before kick-off, half time) are skipped; a null ball is missing.
inline constexpr double kSkillCornerFrameRate = 10;
Result<events::TrackingData> ReadSkillCornerTracking(const std::filesystem::path& tracking,
                                                     const std::filesystem::path& metadata);
Result<events::TrackingData> ParseSkillCornerTracking(std::string_view tracking_jsonl,
                                                      std::string_view metadata_json,
                                                      std::string_view tracking_source,
                                                      std::string_view metadata_source);

// PFF FC tracking: JSON lines {"frameNum", "period", "videoTimeMs",
// "homePlayersSmoothed"/"awayPlayersSmoothed": [{"jerseyNum", "x", "y"}],
// "ballsSmoothed": {"x", "y", "z"} or null} in metres from the centre spot,
// y up (the smoothed positions, as kloppy reads them), with the metadata
// JSON ([{"homeTeam": {"id"}, "awayTeam", "stadium": {"pitches": [{"length",
// "width"}]}, "homeTeamStartLeft", "homeTeamStartLeftExtraTime"}]) and the
// rosters JSON ([{"player": {"id", "nickname"}, "shirtNumber",
// "positionGroupType" ("GK" = goalkeeper), "team": {"id"}}]). time_s is
// videoTimeMs / 1000 (PFF's video clock, increasing across periods).
// Directions are stated: home attacks left to right in period 1 when
// homeTeamStartLeft (period 3 by homeTeamStartLeftExtraTime) and the other
// way in the period after. A null period or ball: skipped / missing.
Result<events::TrackingData> ReadPffTracking(const std::filesystem::path& tracking,
                                             const std::filesystem::path& metadata,
                                             const std::filesystem::path& rosters);
Result<events::TrackingData> ParsePffTracking(std::string_view tracking_jsonl,
                                              std::string_view metadata_json,
                                              std::string_view rosters_json,
                                              std::string_view tracking_source,
                                              std::string_view metadata_source,
                                              std::string_view rosters_source);

}  // namespace touchline::io
