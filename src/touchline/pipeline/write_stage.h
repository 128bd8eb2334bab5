// Write stage: every frame's record goes to frames.csv (io/tracking_outputs.h), and its
// rows either straight to the final outputs with the player statistics
// accumulated as they go (real time: tracks.csv, mot_results.txt,
// soccernet_gsr.json) or to tracks_pass1.csv for the post-match passes
// (post_process.h). Memory does not grow with the match.
#pragma once

#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "touchline/math/state_io.h"
#include "touchline/io/tracking_outputs.h"
#include "touchline/pipeline/player_stats.h"
#include "touchline/pipeline/stage.h"

namespace touchline {

// Where the row files of the post-match pass one stood at a checkpoint.
struct WriteOffsets {
  uint64_t frames_bytes = 0;  // frames.csv
  uint64_t raw_bytes = 0;     // tracks_pass1.csv
};

struct WriteStageOptions {
  std::filesystem::path dir;  // Output folder (exists).
  // Rows straight into the final outputs (real time); false: pass one's
  // tracks_pass1.csv.
  bool final_outputs = false;
  std::string video_name;  // For soccernet_gsr.json.
  double pitch_length_m = 105.0;
  double pitch_width_m = 68.0;
  StatsOptions stats;
  // Resuming from a checkpoint (post-match only): the files are cut back to
  // these sizes and appended to, instead of started afresh.
  std::optional<WriteOffsets> resume_at;
  Status Validate() const;
};

class WriteStage : public Stage {
 public:
  static Result<std::unique_ptr<WriteStage>> Open(const WriteStageOptions& options);
  std::string_view Name() const override { return "write"; }
  Status Process(FrameWork& work) override;
  // Completes the files; errors name the file.
  Status Close();
  // Flushes the row files to the disk (fsync) and says how long they are,
  // for a checkpoint; the state (rows, last record) goes with SaveState.
  // Post-match only (real time writes the final outputs as it goes).
  Result<WriteOffsets> Sync();
  void SaveState(StateWriter& out) const;
  Status LoadState(StateReader& in);

  // The record of the last frame written (for the renderer).
  const FrameRecord& last_record() const { return record_; }
  long long rows_written() const;
  std::map<track_id_t, PlayerStats>& players() { return players_; }
  std::filesystem::path raw_tracks_path() const { return options_.dir / "tracks_pass1.csv"; }
  std::filesystem::path frames_path() const { return options_.dir / "frames.csv"; }

 private:
  explicit WriteStage(WriteStageOptions options) : options_(std::move(options)) {}
  WriteStageOptions options_;
  std::ofstream frames_;
  std::ofstream raw_;
  std::optional<OutputWriter> writer_;
  long long raw_rows_ = 0;
  bool closed_ = false;
  FrameRecord record_;
  std::map<track_id_t, PlayerStats> players_;
};

}  // namespace touchline
