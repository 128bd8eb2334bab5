// Readers of providers' tracking beyond Metrica (event_tracking.h) into the
// events module's model: DFL / Sportec positional XML with its match
// information XML, and TRACAB's .dat text with its XML metadata. Both convert
// the provider's centred, y-up coordinates (Sportec metres, TRACAB
// centimetres) to Touchline's pitch frame (doc/concepts.md): x = xc + L/2,
// y = W/2 - yc. Times are frame number / frame rate, the provider's clock.
// Malformed input and metadata that does not belong to the tracking are
// errors naming the file and line.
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

}  // namespace touchline::io
