// `touchline batch`: a season of matches, one `analyze` run per match into
// ROOT/<id>/, on this machine (local runner) or on a Slurm cluster (one
// job-array task per match). doc/scale.md explains the set-up, doc/cli.md
// the flags, doc/formats.md the manifest, batch.json and season.csv.
//
// Each match is one unit of work with its state in ROOT/<id>/batch.json
// (written atomically): a match counts as finished only when batch.json
// says "complete" with the same input fingerprint (video, calibration,
// options) AND analyze's summary.json says "complete"; analyze itself never
// publishes a half-written folder (pipeline/run_folder.h). So a re-run skips
// finished matches, re-runs changed, interrupted and killed ones, and
// retries failed ones until they have failed max_attempts times.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "touchline/batch/manifest.h"
#include "touchline/pipeline/run_status.h"
#include "touchline/util/json.h"
#include "touchline/util/status.h"

namespace touchline::batch {

// Resources of each array task (sbatch flags); empty: the cluster default.
struct SlurmOptions {
  int cpus_per_task = 2;
  std::string memory = "4G";       // --mem
  std::string time_limit;          // --time, e.g. "04:00:00"
  std::string partition;           // --partition
  std::string account;             // --account
  std::vector<std::string> extra;  // Further "#SBATCH" flags, e.g. "--qos=low".
  double poll_interval_s = 5;      // How often squeue is asked while following.
  bool follow = true;              // Wait for the tasks and report them; off: submit and return.
};

struct BatchOptions {
  std::filesystem::path manifest;
  std::filesystem::path root;       // ROOT: one folder per match, season.csv.
  std::string runner = "local";     // "local" or "slurm".
  int jobs = 0;                     // Matches at once (local; Slurm: array %limit); 0: auto.
  int threads_per_match = 0;        // OpenCV threads per analyze run; 0: auto.
  int max_attempts = 3;             // A match that failed this often is not retried.
  bool dry_run = false;             // Print the plan (and the Slurm script); run nothing.
  std::filesystem::path touchline;  // The binary; empty: this process's own.
  SlurmOptions slurm;

  Status Validate() const;
};

// What a run (or --dry-run) does with one match.
enum class MatchAction { kSkip, kRun, kGiveUp };
std::string_view ToString(MatchAction action);

struct MatchPlan {
  ManifestMatch match;
  MatchAction action = MatchAction::kRun;
  std::string reason;  // "complete, inputs unchanged", "new", "inputs changed", ...
  Json fingerprint;
};

// Per-match outcome of a batch run.
struct MatchReport {
  std::string id;
  std::string state;  // complete, failed, interrupted, running, pending, skipped, gave-up.
  int attempts = 0;
  int failures = 0;
  double wall_s = 0;
  std::string reason;               // Why it failed or was skipped.
  std::filesystem::path log;        // ROOT/<id>/analyze.log
  std::filesystem::path slurm_log;  // Slurm runner: the array task's output file.
};

struct BatchReport {
  std::vector<MatchReport> matches;
  int ran = 0, skipped = 0, failed = 0;
  std::filesystem::path season_csv;
  std::string slurm_job_id;   // Slurm runner.
  std::string slurm_script;   // Slurm runner: the job script (also with --dry-run).
  bool all_complete = false;  // Every match of the manifest is complete.
  Json ToJson() const;
};

// The input fingerprint of a match: video and calibration (path, size,
// modification time, FNV-1a of the first MiB), and the options.
Json Fingerprint(const ManifestMatch& match);

// Decides, from ROOT/<id>/batch.json and summary.json, what to do with each match.
std::vector<MatchPlan> PlanBatch(const Manifest& manifest, const std::filesystem::path& root,
                                 int max_attempts);

// Runs one match (the unit of work of both runners; the Slurm array task
// calls this through `touchline batch --run-task I`): takes ROOT/<id>/'s
// batch lock (another process running it: kFailedPrecondition), skips it
// when finished, otherwise records the attempt, runs `touchline analyze`
// with its output appended to ROOT/<id>/analyze.log and `threads` OpenCV
// threads, and records how it ended. `on_start` (may be empty) is called
// with the pid of the analyze process once it runs.
Result<MatchReport> RunMatchTask(const Manifest& manifest, size_t index,
                                 const std::filesystem::path& root, const BatchOptions& options,
                                 int threads, const std::function<void(pid_t)>& on_start = {});

// Rebuilds ROOT/season.csv from every match's summary.json (one row per
// match and player; a match without complete outputs gets one row with its
// state and empty figures). Written atomically.
Result<std::filesystem::path> WriteSeasonTable(const Manifest& manifest,
                                               const std::filesystem::path& root);

// The state of every match as recorded in ROOT/<id>/batch.json.
std::vector<MatchReport> ReadReports(const Manifest& manifest, const std::filesystem::path& root);

// The local runner: `jobs` matches at once, each with `threads_per_match`
// OpenCV threads. `stop` (may be null) is read between matches and while
// waiting: when set, running analyze processes get SIGTERM (they finish as
// "interrupted") and nothing new starts.
Result<BatchReport> RunLocal(const BatchOptions& options, const StopFlag* stop = nullptr);

// The Slurm runner: writes the job-array script (one task per match to
// run), submits it with sbatch, follows it with squeue (and sacct or
// scontrol for finished tasks), and reports each match. dry_run: only the
// script (in the report) and the plan.
Result<BatchReport> RunSlurm(const BatchOptions& options, const StopFlag* stop = nullptr);

// The job script for the matches `indices` of the manifest.
std::string SlurmScript(const BatchOptions& options, const Manifest& manifest,
                        const std::vector<size_t>& indices);

// Cores this process may use (sched_getaffinity).
int AvailableCores();

}  // namespace touchline::batch
