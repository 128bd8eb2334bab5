// `touchline batch` (doc/cli.md, "batch"; doc/scale.md): a season of
// matches, one analyze run each, on this machine or on a Slurm cluster.
#include <fmt/format.h>

#include <csignal>
#include <iostream>

#include "touchline/batch/batch.h"
#include "touchline/exe/command.h"
#include "touchline/util/log.h"
#include "touchline/util/strings.h"

namespace touchline::exe {
namespace {

// SIGINT/SIGTERM: the handler records the signal; the local runner asks the
// running analyze processes to finish (they end "interrupted", and a re-run
// resumes them); the Slurm follower stops following (the jobs keep running).
StopFlag g_batch_stop{0};

extern "C" void RequestBatchStop(int signal_number) {
  g_batch_stop.store(signal_number, std::memory_order_relaxed);
}

int RunBatch(const std::vector<std::string>& args) {
  batch::BatchOptions o;
  std::string manifest, out;
  bool json = false, no_follow = false;
  long long run_task = -1;
  FlagParser parser(
      "touchline batch MANIFEST --out ROOT [--runner local|slurm] [--jobs N] "
      "[--threads-per-match T] [--max-attempts N] [--dry-run] [--json] [Slurm: --cpus-per-task C "
      "--mem M --time T --partition P --account A --sbatch-arg X --poll-s S --no-follow]",
      "Analyses every match of a manifest (CSV id,video[,calibration][,options] or JSON) into "
      "ROOT/<id>/ with `touchline analyze`, skipping matches already complete with unchanged "
      "inputs, retrying failed ones, and rebuilds ROOT/season.csv. Local runner: N matches at "
      "once on this machine. Slurm runner: one job-array task per match through sbatch, "
      "followed with squeue. Exit 0 when every match is complete.");
  parser.AddPositional("MANIFEST", &manifest, "manifest CSV (with header) or JSON");
  parser.AddString("out", &out, "batch root: one folder per match, season.csv", true);
  parser.AddString("runner", &o.runner, "local (this machine) or slurm (sbatch) [local]");
  parser.AddInt("jobs", &o.jobs,
                "local: matches at once (default: cores / threads-per-match); slurm: most array "
                "tasks running at once (default: no limit)");
  parser.AddInt("threads-per-match", &o.threads_per_match,
                "OpenCV threads of each analyze run (local default: cores / jobs; slurm: "
                "the task's cpus)");
  parser.AddInt("max-attempts", &o.max_attempts,
                "a match that failed this many times is not retried [3]");
  parser.AddBool("dry-run", &o.dry_run,
                 "print what would run (and the Slurm job script) and run nothing");
  parser.AddBool("json", &json, "print the report as JSON on stdout");
  parser.AddInt("cpus-per-task", &o.slurm.cpus_per_task, "slurm: --cpus-per-task of each task [2]");
  parser.AddString("mem", &o.slurm.memory, "slurm: --mem of each task [4G]");
  parser.AddString("time", &o.slurm.time_limit, "slurm: --time limit of each task (e.g. 04:00:00)");
  parser.AddString("partition", &o.slurm.partition, "slurm: --partition");
  parser.AddString("account", &o.slurm.account, "slurm: --account");
  parser.AddStringList("sbatch-arg", &o.slurm.extra,
                       "slurm: another #SBATCH line, e.g. --qos=low (repeatable)");
  parser.AddDouble("poll-s", &o.slurm.poll_interval_s, "slurm: seconds between squeue polls [5]");
  parser.AddBool("no-follow", &no_follow, "slurm: submit and return without waiting");
  parser.AddInt64("run-task", &run_task,
                  "internal (the Slurm job script): run only the match at this 0-based manifest "
                  "row");
  int exit_code = kExitOk;
  if (!ParseFlagsOrExit(parser, args, &exit_code)) return exit_code;
  o.manifest = manifest;
  o.root = out;
  o.slurm.follow = !no_follow;
  if (auto s = o.Validate(); !s) {
    std::cerr << "error: " << s.error().message << "\n";
    return kExitUsage;
  }
  if (run_task >= 0) {
    auto m = batch::ReadManifest(o.manifest);
    if (!m) return ReportError(m.error());
    const int threads = o.threads_per_match > 0 ? o.threads_per_match : 1;
    auto r = batch::RunMatchTask(*m, static_cast<size_t>(run_task),
                                 std::filesystem::absolute(o.root), o, threads);
    if (!r) return ReportError(r.error());
    LogInfo("batch: {}: {}{}{}", r->id, r->state, r->reason.empty() ? "" : ": ", r->reason);
    return r->state == "complete" || r->state == "skipped" ? kExitOk : kExitError;
  }
  struct sigaction action = {};
  action.sa_handler = RequestBatchStop;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND | SA_RESTART;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  auto report =
      o.runner == "slurm" ? batch::RunSlurm(o, &g_batch_stop) : batch::RunLocal(o, &g_batch_stop);
  if (!report) return ReportError(report.error());
  if (o.dry_run && o.runner == "slurm") {
    if (json) {
      Json j = report->ToJson();
      j["slurm_script"] = report->slurm_script;
      std::cout << j.dump(2) << "\n";
    } else if (report->slurm_script.empty()) {
      std::cout << "# nothing to submit: every match is complete or given up\n";
    } else {
      std::cout << report->slurm_script;
    }
    return kExitOk;
  }
  if (json) {
    std::cout << report->ToJson().dump(2) << "\n";
  } else {
    for (const auto& m : report->matches) {
      std::cout << fmt::format(
          "{}\t{}\t{}\t{}\n", m.id, m.state, m.reason,
          m.slurm_log.empty() ? m.log.string() : m.log.string() + " " + m.slurm_log.string());
    }
    if (!report->season_csv.empty()) std::cout << "season\t" << report->season_csv.string() << "\n";
  }
  if (o.dry_run) return kExitOk;
  if (g_batch_stop.load() != 0) return 128 + g_batch_stop.load();
  return report->all_complete || (o.runner == "slurm" && no_follow) ? kExitOk : kExitError;
}

}  // namespace

TL_REGISTER_COMMAND("batch", "analyse a season of matches (local or Slurm), resumable; season.csv",
                    RunBatch);

}  // namespace touchline::exe
