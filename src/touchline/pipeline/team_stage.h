// Team stage: which team each player track plays for. On detected frames
// the torso colour of each person (team/torso_color.h) is measured; until
// the team colours are known, the colours of people on the field of play
// are gathered and, once there are fit_samples of them over fit_min_frames
// frames, clustered into two teams and the others (team/team_classifier.h).
// After that each matched row's colour is classified (a goalkeeper goes to
// the team whose players are nearer his goal) and voted per track
// (team/team_voter.h); every player row gets its track's current vote as
// role and team letter.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "touchline/math/state_io.h"
#include "touchline/pipeline/stage.h"
#include "touchline/team/team_classifier.h"
#include "touchline/team/team_voter.h"
#include "touchline/team/torso_color.h"

namespace touchline {

struct TeamStageOptions {
  TorsoColorOptions torso;
  TeamClusterOptions team;
  TeamVoterOptions voter;
  // Torso colours gathered before the team colours are fitted (about 10
  // frames of a wide shot), and frames over which they are spread.
  int fit_samples = 120;
  int fit_min_frames = 8;
  double pitch_length_m = 105.0;
  double pitch_width_m = 68.0;
  Status Validate() const;
};

class TeamStage : public Stage {
 public:
  explicit TeamStage(const TeamStageOptions& options) : options_(options), voter_(options.voter) {}
  std::string_view Name() const override { return "team"; }
  // Sets role and team of work.rows (the player rows of the track stage).
  Status Process(FrameWork& work) override;
  // Keeps everything across a cut: the kits do not change, and track ids
  // are never reused.

  // Runs the colour path once on a small synthetic frame (a grass field with
  // one figure), nothing kept: OpenCV builds its L*a*b* conversion tables
  // on the first conversion (about 100 ms), which a live feed would see as
  // a stall of its first frame. Real time calls it before the feed starts.
  void WarmUp() const;

  // The team colours, once fitted.
  const std::optional<TeamModel>& model() const { return model_; }
  // True for the one frame at which the model was fitted.
  bool fitted_now() const { return fitted_now_; }
  // The stage's state for a checkpoint (math/state_io.h; analyze --resume).
  void SaveState(StateWriter& out) const;
  Status LoadState(StateReader& in);

 private:
  TeamStageOptions options_;
  TeamVoter voter_;
  std::optional<TeamModel> model_;
  std::vector<LabColor> samples_;
  int sample_frames_ = 0;
  bool fitted_now_ = false;
  std::array<std::optional<double>, 2> team_mean_x_;
};

}  // namespace touchline
