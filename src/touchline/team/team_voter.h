// Per-track majority voting over team decisions, so that a player's team does
// not flicker when one frame's colour is spoilt by blur, occlusion or shadow.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <unordered_map>

#include "touchline/math/state_io.h"
#include "touchline/team/team_classifier.h"
#include "touchline/util/ids.h"
#include "touchline/util/status.h"

namespace touchline {

struct TeamVoterOptions {
  // Total vote weight a track needs before it gets a label at all (about 3
  // frames of confident colour); until then Get() returns nullopt.
  double min_weight = 2.0;
  // A track's label changes only when another class's weight exceeds the
  // current one's by this factor (hysteresis against flicker between two
  // near-equal classes).
  double switch_ratio = 1.5;

  Status Validate() const;
};

struct TeamVote {
  TeamClass team_class = TeamClass::kUnknown;
  double share = 0;         // Weight of the winning class over all weight, 0..1.
  double total_weight = 0;
};

// State: votes per live track. Memory is bounded by the number of live
// tracks as long as the caller Forget()s removed tracks.
class TeamVoter {
 public:
  explicit TeamVoter(TeamVoterOptions options = {});
  // Adds one decision with a weight (e.g. its confidence); kUnknown and
  // non-positive weights are ignored.
  void Add(track_id_t track_id, TeamClass team_class, double weight = 1.0);
  std::optional<TeamVote> Get(track_id_t track_id) const;
  void Forget(track_id_t track_id);
  void Clear();
  std::size_t size() const { return tracks_.size(); }
  // The tallies, for a checkpoint (math/state_io.h).
  void SaveState(StateWriter& out) const {
    out.Section("team_voter");
    out.PodMap(tracks_);
  }
  Status LoadState(StateReader& in) {
    in.Section("team_voter");
    in.PodMap(&tracks_);
    return in.status();
  }

 private:
  static constexpr int kClasses = 5;  // Every TeamClass but kUnknown.
  struct Tally {
    std::array<double, kClasses> weight{};
    int current = -1;
  };
  TeamVoterOptions options_;
  std::unordered_map<track_id_t, Tally> tracks_;
};

}  // namespace touchline
