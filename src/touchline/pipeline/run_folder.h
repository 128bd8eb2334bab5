// The output folder of one `touchline analyze` run. A run never writes into
// --out directly: it writes into a fresh staging folder inside it and, when
// it ends (complete, failed after its first frame, or interrupted), moves
// the finished files into --out by rename, so --out never mixes two runs and
// never holds a half-written file. A folder holding the outputs of another
// run is refused unless overwriting, which replaces exactly analyze's output
// files and nothing else of the user's. Two runs into one folder at the same
// time are refused (an advisory lock on the folder). doc/cli.md, "analyze".
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "touchline/util/status.h"

namespace touchline {

// Every file name `analyze` may write in its output folder (add new outputs
// here): a folder holding any of them holds another run's outputs.
const std::vector<std::string>& AnalyzeOutputFiles();

// Prefix of staging folders: DIR/.touchline-staging-<pid>-<random>.
inline constexpr std::string_view kStagingPrefix = ".touchline-staging-";

class RunFolder {
 public:
  // Creates `out_dir` when missing, locks it, refuses it when it holds
  // analyze outputs and `overwrite` is off, and creates the staging folder.
  // Staging folders left by runs that were killed are kept (they may hold
  // the only copy of hours of work) and named in a warning.
  static Result<RunFolder> Open(const std::filesystem::path& out_dir, bool overwrite);
  // For `analyze --resume`: creates and locks `out_dir` like Open but
  // neither refuses its outputs nor creates a staging folder; the caller
  // picks the run to continue and calls UseStaging or CreateStaging.
  static Result<RunFolder> OpenForResume(const std::filesystem::path& out_dir);
  // Staging folders left by earlier runs (found by Open or OpenForResume).
  const std::vector<std::filesystem::path>& left_staging() const { return left_staging_; }
  // Continues in a staging folder an earlier run left.
  void UseStaging(const std::filesystem::path& dir) { staging_dir_ = dir; }
  Status CreateStaging();
  // Publish replaces the earlier run's outputs (a resumed interrupted run).
  void set_overwrite(bool overwrite) { overwrite_ = overwrite; }

  RunFolder(RunFolder&& other) noexcept;
  RunFolder& operator=(RunFolder&&) = delete;
  RunFolder(const RunFolder&) = delete;
  ~RunFolder();

  const std::filesystem::path& out_dir() const { return out_dir_; }
  const std::filesystem::path& staging_dir() const { return staging_dir_; }

  // Moves every file of the staging folder into the output folder by rename
  // (summary.json last, so a reader that sees it sees the rest), drops
  // intermediate "*.part" files, and removes the staging folder. With
  // overwrite, analyze outputs of the earlier run that this run did not
  // write are removed first, so the folder holds one run. On an error the
  // staging folder is kept and the message names it.
  Status Publish();
  // Removes the staging folder (a run that failed before its first frame
  // has nothing worth keeping), and the output folder when this run created
  // it and it is empty again.
  void Discard();

 private:
  RunFolder() = default;
  static Result<RunFolder> OpenImpl(const std::filesystem::path& out_dir, bool overwrite,
                                    bool resume);

  std::filesystem::path out_dir_, staging_dir_;
  bool overwrite_ = false;
  bool created_out_dir_ = false;
  int lock_fd_ = -1;  // The output folder, open and flock()ed for the run.
  std::vector<std::filesystem::path> left_staging_;
};

}  // namespace touchline
