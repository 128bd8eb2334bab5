// A seeded synthetic match: plausible tracking (22 players who hold a shape
// and follow the play, a ball that is carried, passed, intercepted, shot,
// saved, scored and sent out) together with its ground-truth events, for
// testing and scoring event detectors on the rare events a short real clip
// lacks (goals, shots, corners, throw-ins, goal kicks; section 23.6's long
// tail). Frames are 25 Hz on a 105 x 68 m pitch; home attacks left to right
// in period 1. The generator is a toy: realistic event sequences, not
// realistic football.
#pragma once

#include <cstdint>
#include <vector>

#include "touchline/events/event.h"
#include "touchline/events/tracking_data.h"
#include "touchline/util/status.h"

namespace touchline::events {

struct SyntheticMatchOptions {
  std::uint64_t seed = 1;  // Same seed, same match.
  double minutes = 5;      // Length of play to generate (match clock).
  // Probabilities of the action that ends a carry (the rest are passes).
  double shot_probability_in_range = 0.35;  // Within 28 m of the goal.
  double interception_probability = 0.12;   // A pass cut out by an opponent.
  double out_probability = 0.08;            // A pass or clearance that goes out.
  Status Validate() const;
};

struct SyntheticMatch {
  TrackingData tracking;
  std::vector<Event> events;  // Ground truth, source kGroundTruth, in time order.
};

Result<SyntheticMatch> GenerateSyntheticMatch(const SyntheticMatchOptions& options);

}  // namespace touchline::events
