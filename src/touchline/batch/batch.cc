#include "touchline/batch/batch.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sched.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "touchline/batch/internal/child_process.h"
#include "touchline/util/csv.h"
#include "touchline/util/file.h"
#include "touchline/util/log.h"
#include "touchline/util/strings.h"

namespace touchline::batch {

namespace fs = std::filesystem;

namespace {

constexpr const char* kRecordFile = "batch.json";
constexpr const char* kLogFile = "analyze.log";
constexpr const char* kLockFile = ".batch.lock";

std::string NowUtc() {
  auto now = std::chrono::system_clock::now();
  std::time_t t = std::chrono::system_clock::to_time_t(now);
  std::tm tm{};
  gmtime_r(&t, &tm);
  return fmt::format("{:04d}-{:02d}-{:02d}T{:02d}:{:02d}:{:02d}Z", tm.tm_year + 1900, tm.tm_mon + 1,
                     tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec);
}

std::string HostName() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "";
  return buf;
}

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// FNV-1a over the first `limit` bytes of a file.
std::string PrefixHash(const fs::path& path, std::size_t limit) {
  std::ifstream in(path, std::ios::binary);
  std::uint64_t h = 1469598103934665603ull;
  std::vector<char> buf(64 * 1024);
  std::size_t left = limit;
  while (in && left > 0) {
    in.read(buf.data(), static_cast<std::streamsize>(std::min(left, buf.size())));
    std::streamsize n = in.gcount();
    if (n <= 0) break;
    for (std::streamsize i = 0; i < n; ++i) {
      h ^= static_cast<unsigned char>(buf[static_cast<size_t>(i)]);
      h *= 1099511628211ull;
    }
    left -= static_cast<std::size_t>(n);
  }
  return fmt::format("{:016x}", h);
}

Json FileFingerprint(const fs::path& path) {
  if (path.empty()) return nullptr;
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  const auto mtime = fs::last_write_time(path, ec);
  return Json{{"path", path.string()},
              {"size", ec ? 0 : static_cast<long long>(size)},
              {"mtime_ns",
               static_cast<long long>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                          std::chrono::file_clock::to_sys(mtime).time_since_epoch())
                                          .count())},
              {"fnv1a_first_mib", PrefixHash(path, 1 << 20)}};
}

fs::path MatchDir(const fs::path& root, const ManifestMatch& m) { return root / m.id; }

std::optional<Json> ReadJsonFile(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return std::nullopt;
  auto text = ReadFileToString(path);
  if (!text) return std::nullopt;
  auto j = ParseJson(*text, path.string());
  if (!j || !j->is_object()) return std::nullopt;
  return *j;
}

// summary.json's "status" ("complete", "failed", "interrupted"), or "".
std::string SummaryStatus(const fs::path& dir) {
  auto j = ReadJsonFile(dir / "summary.json");
  if (!j) return "";
  auto it = j->find("status");
  return it != j->end() && it->is_string() ? it->get<std::string>() : "";
}

Status WriteRecord(const fs::path& dir, const Json& record) {
  return WriteFileAtomic(dir / kRecordFile, record.dump(2) + "\n");
}

int IntOr(const Json& j, const char* key, int fallback) {
  auto it = j.find(key);
  return it != j.end() && it->is_number_integer() ? it->get<int>() : fallback;
}

std::string StringOr(const Json& j, const char* key) {
  auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : "";
}

// The last line of a log that says why analyze stopped ("error: ..."), or
// its last non-empty line.
std::string LastError(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last, last_error;
  while (std::getline(in, line)) {
    std::string t(Trim(line));
    if (t.empty()) continue;
    last = t;
    if (StartsWith(t, "error:")) last_error = t;
  }
  return last_error.empty() ? last : last_error;
}

std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

fs::path SelfExe() {
  std::error_code ec;
  auto p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path("touchline") : p;
}

}  // namespace

std::string_view ToString(MatchAction action) {
  switch (action) {
    case MatchAction::kSkip:
      return "skip";
    case MatchAction::kRun:
      return "run";
    case MatchAction::kGiveUp:
      return "give-up";
  }
  return "run";
}

int AvailableCores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

Status BatchOptions::Validate() const {
  if (manifest.empty()) return InvalidArgument("MANIFEST: required");
  if (root.empty()) return InvalidArgument("--out: the batch root folder is required");
  if (runner != "local" && runner != "slurm")
    return InvalidArgument(fmt::format("--runner: expected local or slurm, got '{}'", runner));
  if (jobs < 0) return InvalidArgument(fmt::format("--jobs: must be >= 1, got {}", jobs));
  if (threads_per_match < 0)
    return InvalidArgument(
        fmt::format("--threads-per-match: must be >= 1, got {}", threads_per_match));
  if (max_attempts < 1)
    return InvalidArgument(fmt::format("--max-attempts: must be >= 1, got {}", max_attempts));
  if (runner == "local") {
    const int cores = AvailableCores();
    const int j = jobs > 0 ? jobs : 1;
    const int t = threads_per_match > 0 ? threads_per_match : 1;
    if (j * t > cores) {
      return InvalidArgument(fmt::format(
          "--jobs {} x --threads-per-match {} = {} threads, more than the {} cores here "
          "(N x threads must be <= cores)",
          j, t, j * t, cores));
    }
  }
  if (runner == "slurm") {
    if (slurm.cpus_per_task < 1)
      return InvalidArgument(
          fmt::format("--cpus-per-task: must be >= 1, got {}", slurm.cpus_per_task));
    if (!(slurm.poll_interval_s > 0)) return InvalidArgument("--poll-s: must be > 0");
    for (const auto* v : {&slurm.memory, &slurm.time_limit, &slurm.partition, &slurm.account}) {
      if (v->find_first_of("\n\r '\"") != std::string::npos)
        return InvalidArgument(fmt::format("Slurm option '{}': no spaces, quotes or newlines", *v));
    }
  }
  return OkStatus();
}

Json Fingerprint(const ManifestMatch& m) {
  return Json{{"video", FileFingerprint(m.video)},
              {"calibration", FileFingerprint(m.calibration)},
              {"options", m.options}};
}

std::vector<MatchPlan> PlanBatch(const Manifest& manifest, const fs::path& root, int max_attempts) {
  std::vector<MatchPlan> plans;
  for (const auto& m : manifest.matches) {
    MatchPlan p;
    p.match = m;
    p.fingerprint = Fingerprint(m);
    const fs::path dir = MatchDir(root, m);
    auto record = ReadJsonFile(dir / kRecordFile);
    const std::string summary = SummaryStatus(dir);
    if (!record) {
      p.action = MatchAction::kRun;
      p.reason = summary.empty() ? "new" : "outputs not made by batch";
    } else {
      const std::string state = StringOr(*record, "state");
      const bool same_inputs = (*record)["fingerprint"] == p.fingerprint;
      const int failures = IntOr(*record, "failures", 0);
      if (state == "complete" && summary == "complete" && same_inputs) {
        p.action = MatchAction::kSkip;
        p.reason = "complete, inputs unchanged";
      } else if (!same_inputs) {
        p.action = MatchAction::kRun;
        p.reason = "inputs changed";
      } else if (state == "failed" && failures >= max_attempts) {
        p.action = MatchAction::kGiveUp;
        p.reason = fmt::format("failed {} times (--max-attempts {}): {}", failures, max_attempts,
                               StringOr(*record, "reason"));
      } else if (state == "failed") {
        p.action = MatchAction::kRun;
        p.reason = fmt::format("retry after {} failure{}", failures, failures == 1 ? "" : "s");
      } else if (state == "running") {
        p.action = MatchAction::kRun;
        p.reason = "an earlier run was killed";
      } else {
        p.action = MatchAction::kRun;
        p.reason = state.empty() ? "no state" : state;
      }
    }
    plans.push_back(std::move(p));
  }
  return plans;
}

Result<MatchReport> RunMatchTask(const Manifest& manifest, size_t index, const fs::path& root,
                                 const BatchOptions& options, int threads,
                                 const std::function<void(pid_t)>& on_start) {
  if (index >= manifest.matches.size()) {
    return InvalidArgument(fmt::format("--run-task {}: the manifest has {} matches (0..{})", index,
                                       manifest.matches.size(), manifest.matches.size() - 1));
  }
  const ManifestMatch& m = manifest.matches[index];
  const fs::path dir = MatchDir(root, m);
  TL_RETURN_IF_ERROR(EnsureDirectory(dir));
  MatchReport report;
  report.id = m.id;
  report.log = dir / kLogFile;
  // One process per match at a time (a local run and a Slurm task, or two
  // batch runs, never run the same match together).
  int lock_fd = open((dir / kLockFile).c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd < 0) return IoError(fmt::format("cannot open '{}'", (dir / kLockFile).string()));
  struct LockGuard {
    int fd;
    ~LockGuard() { close(fd); }
  } guard{lock_fd};
  if (flock(lock_fd, LOCK_EX | LOCK_NB) != 0) {
    return FailedPrecondition(fmt::format(
        "match '{}': another process is running it ({} is locked)", m.id, dir.string()));
  }
  // Decide under the lock, so two runners never both run it.
  const MatchPlan plan =
      PlanBatch(Manifest{manifest.path, {m}}, root, options.max_attempts).front();
  Json record = ReadJsonFile(dir / kRecordFile).value_or(Json::object());
  report.attempts = IntOr(record, "attempts", 0);
  report.failures = IntOr(record, "failures", 0);
  if (plan.action != MatchAction::kRun) {
    report.state = plan.action == MatchAction::kSkip ? "skipped" : "gave-up";
    report.reason = plan.reason;
    return report;
  }
  // A batch that was killed leaves its analyze process finishing (it gets
  // SIGTERM and writes an "interrupted" summary); wait for it, or it would
  // refuse the new run (analyze locks its folder).
  if (StringOr(record, "state") == "running" && StringOr(record, "host") == HostName()) {
    const auto old_pid = static_cast<pid_t>(record.value("analyze_pid", 0LL));
    if (old_pid > 0 && old_pid != getpid()) {
      for (int i = 0; i < 1200 && kill(old_pid, 0) == 0; ++i) {
        if (i == 0)
          LogInfo("batch: {}: waiting for the analyze of a killed run (pid {}) to finish", m.id,
                  old_pid);
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
      if (kill(old_pid, 0) == 0) {
        return FailedPrecondition(fmt::format(
            "match '{}': the analyze process of an earlier, killed batch (pid {}) is still "
            "running after 120 s; wait for it or stop it",
            m.id, old_pid));
      }
    }
  }
  if (record["fingerprint"] != plan.fingerprint) report.failures = 0;  // New inputs, new count.
  ++report.attempts;
  record = Json{{"id", m.id},
                {"state", "running"},
                {"fingerprint", plan.fingerprint},
                {"attempts", report.attempts},
                {"failures", report.failures},
                {"started_at", NowUtc()},
                {"host", HostName()},
                {"pid", static_cast<long long>(getpid())},
                {"threads", threads},
                {"log", report.log.string()},
                {"why", plan.reason}};
  if (const char* job = std::getenv("SLURM_JOB_ID")) record["slurm_job_id"] = job;
  TL_RETURN_IF_ERROR(WriteRecord(dir, record));

  std::vector<std::string> argv = {
      options.touchline.empty() ? SelfExe().string() : options.touchline.string(),
      "analyze",
      m.video.string(),
      "--out",
      dir.string(),
      "--overwrite"};
  if (!m.calibration.empty()) {
    argv.push_back("--calibration");
    argv.push_back(m.calibration.string());
  }
  argv.insert(argv.end(), m.options.begin(), m.options.end());
  {
    std::ofstream log(report.log, std::ios::app);
    log << fmt::format(
        "=== touchline batch: match {} attempt {} on {} at {} ({} threads)\n=== {}\n", m.id,
        report.attempts, HostName(), NowUtc(), threads, Join(argv, " "));
  }
  const std::string t = std::to_string(std::max(1, threads));
  const double t0 = Now();
  TL_ASSIGN_OR_RETURN(pid_t pid, internal::StartLogged(argv,
                                                       {{"OPENCV_FOR_THREADS_NUM", t},
                                                        {"OMP_NUM_THREADS", t},
                                                        {"OPENBLAS_NUM_THREADS", "1"}},
                                                       report.log));
  record["analyze_pid"] = static_cast<long long>(pid);
  TL_RETURN_IF_ERROR(WriteRecord(dir, record));
  if (on_start) on_start(pid);
  const int exit_code = internal::WaitChild(pid);
  report.wall_s = Now() - t0;
  const std::string summary = SummaryStatus(dir);
  if (exit_code == 0 && summary == "complete") {
    report.state = "complete";
  } else if (summary == "interrupted" || exit_code > 128) {
    report.state = "interrupted";
    report.reason = summary == "interrupted" ? "interrupted (summary.json says so)"
                                             : fmt::format("killed by signal {}", exit_code - 128);
  } else {
    report.state = "failed";
    ++report.failures;
    report.reason = fmt::format("analyze exited with {}: {}", exit_code, LastError(report.log));
  }
  record["state"] = report.state;
  record["failures"] = report.failures;
  record["exit_code"] = exit_code;
  record["ended_at"] = NowUtc();
  record["wall_s"] = report.wall_s;
  record["reason"] = report.reason;
  record["summary_status"] = summary;
  TL_RETURN_IF_ERROR(WriteRecord(dir, record));
  return report;
}

std::vector<MatchReport> ReadReports(const Manifest& manifest, const fs::path& root) {
  std::vector<MatchReport> out;
  for (const auto& m : manifest.matches) {
    MatchReport r;
    r.id = m.id;
    r.log = MatchDir(root, m) / kLogFile;
    auto record = ReadJsonFile(MatchDir(root, m) / kRecordFile);
    if (!record) {
      r.state = "pending";
    } else {
      r.state = StringOr(*record, "state");
      r.attempts = IntOr(*record, "attempts", 0);
      r.failures = IntOr(*record, "failures", 0);
      r.reason = StringOr(*record, "reason");
      auto w = record->find("wall_s");
      if (w != record->end() && w->is_number()) r.wall_s = w->get<double>();
      if (r.state == "complete" && SummaryStatus(MatchDir(root, m)) != "complete") {
        r.state = "failed";
        r.reason = "summary.json is missing or not complete";
      }
    }
    out.push_back(std::move(r));
  }
  return out;
}

Result<fs::path> WriteSeasonTable(const Manifest& manifest, const fs::path& root) {
  std::string csv = CsvLine({"match", "status", "track_id", "team", "role", "distance_m",
                             "top_speed_mps", "sprints", "minutes_on_pitch", "minutes_calibrated"});
  const auto reports = ReadReports(manifest, root);
  for (size_t i = 0; i < manifest.matches.size(); ++i) {
    const auto& m = manifest.matches[i];
    std::string state = reports[i].state;
    auto summary = ReadJsonFile(MatchDir(root, m) / "summary.json");
    if (state != "complete" || !summary) {
      csv += CsvLine({m.id, state.empty() ? "pending" : state, "", "", "", "", "", "", "", ""});
      continue;
    }
    const Json& s = *summary;
    const double frames = s.value("frames", 0.0);
    const double duration_s = s.value("duration_s", 0.0);
    const double frame_s = frames > 0 ? duration_s / frames : 0;
    const double calibrated_min = s.value("calibrated_frames", 0.0) * frame_s / 60.0;
    auto players = s.find("players");
    if (players == s.end() || !players->is_array() || players->empty()) {
      csv += CsvLine(
          {m.id, "complete", "", "", "", "", "", "", "", fmt::format("{:.3f}", calibrated_min)});
      continue;
    }
    for (const auto& p : *players) {
      auto num = [&](const char* key) {
        return p.contains(key) && p[key].is_number() ? p[key].get<double>() : 0.0;
      };
      csv += CsvLine(
          {m.id, "complete", fmt::format("{}", static_cast<long long>(num("track_id"))),
           p.contains("team") && p["team"].is_string() ? p["team"].get<std::string>() : "",
           p.contains("role") && p["role"].is_string() ? p["role"].get<std::string>() : "",
           fmt::format("{:.2f}", num("distance_m")), fmt::format("{:.2f}", num("top_speed_mps")),
           fmt::format("{}", static_cast<long long>(num("sprints"))),
           fmt::format("{:.3f}", num("frames_on_pitch") * frame_s / 60.0),
           fmt::format("{:.3f}", calibrated_min)});
    }
  }
  TL_RETURN_IF_ERROR(EnsureDirectory(root));
  const fs::path path = root / "season.csv";
  TL_RETURN_IF_ERROR(WriteFileAtomic(path, csv));
  return path;
}

Json BatchReport::ToJson() const {
  Json list = Json::array();
  for (const auto& m : matches) {
    Json j = {{"id", m.id},
              {"state", m.state},
              {"attempts", m.attempts},
              {"failures", m.failures},
              {"wall_s", m.wall_s},
              {"reason", m.reason},
              {"log", m.log.string()}};
    if (!m.slurm_log.empty()) j["slurm_log"] = m.slurm_log.string();
    list.push_back(j);
  }
  Json j = {{"matches", list},
            {"ran", ran},
            {"skipped", skipped},
            {"failed", failed},
            {"all_complete", all_complete},
            {"season_csv", season_csv.string()}};
  if (!slurm_job_id.empty()) j["slurm_job_id"] = slurm_job_id;
  return j;
}

namespace {

void Summarise(const Manifest& manifest, const fs::path& root, BatchReport* report) {
  report->all_complete = true;
  report->failed = 0;
  for (const auto& r : ReadReports(manifest, root)) {
    if (r.state != "complete") report->all_complete = false;
    if (r.state == "failed") ++report->failed;
  }
}

}  // namespace

Result<BatchReport> RunLocal(const BatchOptions& options, const StopFlag* stop) {
  TL_RETURN_IF_ERROR(options.Validate());
  TL_ASSIGN_OR_RETURN(Manifest manifest, ReadManifest(options.manifest));
  const fs::path root = fs::absolute(options.root).lexically_normal();
  const int cores = AvailableCores();
  const int threads = options.threads_per_match > 0
                          ? options.threads_per_match
                          : std::max(1, cores / std::max(1, options.jobs > 0 ? options.jobs : 1));
  const int jobs = options.jobs > 0 ? options.jobs : std::max(1, cores / threads);
  auto plans = PlanBatch(manifest, root, options.max_attempts);
  BatchReport report;
  std::vector<size_t> todo;
  for (size_t i = 0; i < plans.size(); ++i) {
    LogInfo("batch: {}: {} ({})", plans[i].match.id, ToString(plans[i].action), plans[i].reason);
    if (plans[i].action == MatchAction::kRun) todo.push_back(i);
  }
  if (options.dry_run) {
    for (const auto& p : plans) {
      MatchReport r;
      r.id = p.match.id;
      r.state = std::string(ToString(p.action));
      r.reason = p.reason;
      r.log = root / p.match.id / kLogFile;
      report.matches.push_back(r);
    }
    return report;
  }
  TL_RETURN_IF_ERROR(EnsureDirectory(root));
  LogInfo("batch: {} of {} matches to run, {} at once with {} threads each ({} cores)", todo.size(),
          plans.size(), jobs, threads, cores);
  std::mutex mutex;
  std::set<pid_t> running;
  std::map<size_t, MatchReport> done;
  std::optional<Error> infrastructure_error;
  std::atomic<size_t> next{0};
  std::atomic<int> started{0};
  auto stopping = [&] { return stop && stop->load() != 0; };
  auto worker = [&] {
    while (!stopping()) {
      const size_t k = next.fetch_add(1);
      if (k >= todo.size()) return;
      const size_t i = todo[k];
      const int n = ++started;
      LogInfo("batch: [{}/{}] {}: running ({})", n, todo.size(), manifest.matches[i].id,
              plans[i].reason);
      pid_t my_pid = -1;
      auto r = RunMatchTask(manifest, i, root, options, threads, [&](pid_t pid) {
        std::lock_guard lock(mutex);
        my_pid = pid;
        running.insert(pid);
        if (stopping()) kill(pid, SIGTERM);
      });
      std::lock_guard lock(mutex);
      running.erase(my_pid);
      if (!r) {
        LogWarning("batch: {}: {}", manifest.matches[i].id, r.error().ToString());
        if (!infrastructure_error) infrastructure_error = r.error();
        continue;
      }
      if (r->state == "complete") {
        LogInfo("batch: {}: complete in {:.1f} s", r->id, r->wall_s);
      } else {
        LogWarning("batch: {}: {} after {:.1f} s: {} (log: {})", r->id, r->state, r->wall_s,
                   r->reason, r->log.string());
      }
      done[i] = *r;
    }
  };
  std::vector<std::thread> pool;
  std::atomic<int> workers_done{0};
  const int workers = std::min<int>(jobs, static_cast<int>(todo.size()));
  for (int w = 0; w < workers; ++w) {
    pool.emplace_back([&] {
      worker();
      ++workers_done;
    });
  }
  // Forward a stop request to the running analyze processes (they finish
  // as "interrupted"); the workers then take nothing new.
  bool forwarded = false;
  while (workers_done.load() < workers) {
    if (stopping() && !forwarded) {
      std::lock_guard lock(mutex);
      for (pid_t pid : running) kill(pid, SIGTERM);
      forwarded = true;
      LogWarning("batch: stopping: asked {} running analyze process(es) to finish", running.size());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  for (auto& t : pool) t.join();
  for (size_t i = 0; i < plans.size(); ++i) {
    MatchReport r;
    if (auto it = done.find(i); it != done.end()) {
      r = it->second;
      ++report.ran;
    } else if (plans[i].action == MatchAction::kSkip) {
      r = ReadReports(Manifest{manifest.path, {manifest.matches[i]}}, root).front();
      r.state = "complete";
      r.reason = plans[i].reason;
      ++report.skipped;
    } else {
      r = ReadReports(Manifest{manifest.path, {manifest.matches[i]}}, root).front();
      if (plans[i].action == MatchAction::kGiveUp) {
        r.state = "gave-up";
        r.reason = plans[i].reason;
      }
    }
    report.matches.push_back(r);
  }
  TL_ASSIGN_OR_RETURN(report.season_csv, WriteSeasonTable(manifest, root));
  Summarise(manifest, root, &report);
  if (infrastructure_error) return std::unexpected(*infrastructure_error);
  return report;
}

std::string SlurmScript(const BatchOptions& options, const Manifest& manifest,
                        const std::vector<size_t>& indices) {
  const fs::path root = fs::absolute(options.root).lexically_normal();
  const fs::path exe = options.touchline.empty() ? SelfExe() : fs::absolute(options.touchline);
  std::vector<std::string> ids;
  for (size_t i : indices) ids.push_back(std::to_string(i));
  std::string array = Join(ids, ",");
  if (options.jobs > 0) array += fmt::format("%{}", options.jobs);
  std::string s = "#!/bin/bash\n";
  s += "# touchline batch: one array task per match (task id = the match's 0-based row in the\n";
  s += "# manifest). Written by `touchline batch --runner slurm`; resubmitting it is safe:\n";
  s += "# a task whose match is already complete does nothing.\n";
  s += fmt::format("#SBATCH --job-name=touchline-batch\n");
  s += fmt::format("#SBATCH --array={}\n", array);
  s += fmt::format("#SBATCH --cpus-per-task={}\n", options.slurm.cpus_per_task);
  s += "#SBATCH --ntasks=1\n";
  if (!options.slurm.memory.empty()) s += fmt::format("#SBATCH --mem={}\n", options.slurm.memory);
  if (!options.slurm.time_limit.empty())
    s += fmt::format("#SBATCH --time={}\n", options.slurm.time_limit);
  if (!options.slurm.partition.empty())
    s += fmt::format("#SBATCH --partition={}\n", options.slurm.partition);
  if (!options.slurm.account.empty())
    s += fmt::format("#SBATCH --account={}\n", options.slurm.account);
  for (const auto& e : options.slurm.extra) s += fmt::format("#SBATCH {}\n", e);
  s += fmt::format("#SBATCH --output={}\n", (root / ".batch" / "slurm-%A_%a.log").string());
  s += "set -euo pipefail\n";
  s += "# The match's own log is ROOT/<id>/analyze.log; this file holds batch's lines.\n";
  s += fmt::format(
      "exec {} batch {} --out {} --run-task \"$SLURM_ARRAY_TASK_ID\" --threads-per-match "
      "\"${{SLURM_CPUS_PER_TASK:-{}}}\" --max-attempts {}\n",
      ShellQuote(exe.string()), ShellQuote(manifest.path.string()), ShellQuote(root.string()),
      options.slurm.cpus_per_task, options.max_attempts);
  return s;
}

namespace {

struct TaskState {
  std::string state;   // Slurm state: PENDING, RUNNING, COMPLETED, FAILED, ...
  std::string detail;  // Reason / node / exit code.
};

// Parses "KEY=VALUE KEY=VALUE ..." (scontrol -o).
std::map<std::string, std::string> ParseKeyValues(const std::string& line) {
  std::map<std::string, std::string> out;
  for (const auto& part : Split(line, ' ')) {
    auto eq = part.find('=');
    if (eq != std::string::npos) out[part.substr(0, eq)] = part.substr(eq + 1);
  }
  return out;
}

// Final states of finished array tasks: sacct when accounting is on, else
// scontrol (slurmctld keeps finished jobs for MinJobAge seconds).
std::map<size_t, TaskState> FinishedStates(const std::string& job_id) {
  std::map<size_t, TaskState> out;
  auto sacct = internal::RunCaptured(
      {"sacct", "-j", job_id, "-n", "-P", "-X", "-o", "JobID,State,ExitCode"});
  if (sacct && sacct->exit_code == 0 && !Trim(sacct->out).empty()) {
    for (const auto& line : Split(sacct->out, '\n')) {
      auto f = Split(std::string(Trim(line)), '|');
      if (f.size() < 3) continue;
      auto us = f[0].find('_');
      if (us == std::string::npos) continue;
      auto idx = ParseInt(f[0].substr(us + 1));
      if (!idx) continue;
      out[static_cast<size_t>(*idx)] = {Split(f[1], ' ').front(), "exit " + f[2]};
    }
    return out;
  }
  auto sc = internal::RunCaptured({"scontrol", "show", "job", job_id, "-o"});
  if (sc && sc->exit_code == 0) {
    for (const auto& line : Split(sc->out, '\n')) {
      auto kv = ParseKeyValues(line);
      if (!kv.count("ArrayTaskId") || !kv.count("JobState")) continue;
      auto idx = ParseInt(kv["ArrayTaskId"]);
      if (!idx) continue;
      out[static_cast<size_t>(*idx)] = {kv["JobState"], "exit " + kv["ExitCode"]};
    }
  }
  return out;
}

}  // namespace

Result<BatchReport> RunSlurm(const BatchOptions& options, const StopFlag* stop) {
  TL_RETURN_IF_ERROR(options.Validate());
  TL_ASSIGN_OR_RETURN(Manifest manifest, ReadManifest(options.manifest));
  const fs::path root = fs::absolute(options.root).lexically_normal();
  auto plans = PlanBatch(manifest, root, options.max_attempts);
  std::vector<size_t> todo;
  BatchReport report;
  for (size_t i = 0; i < plans.size(); ++i) {
    LogInfo("batch: {}: {} ({})", plans[i].match.id, ToString(plans[i].action), plans[i].reason);
    if (plans[i].action == MatchAction::kRun) todo.push_back(i);
    if (plans[i].action == MatchAction::kSkip) ++report.skipped;
  }
  if (!todo.empty()) report.slurm_script = SlurmScript(options, manifest, todo);
  if (options.dry_run) {
    for (const auto& p : plans) {
      MatchReport r;
      r.id = p.match.id;
      r.state = std::string(ToString(p.action));
      r.reason = p.reason;
      r.log = root / p.match.id / kLogFile;
      report.matches.push_back(r);
    }
    return report;
  }
  TL_RETURN_IF_ERROR(EnsureDirectory(root / ".batch"));
  if (!todo.empty()) {
    const fs::path script = root / ".batch" / fmt::format("job-{}.sh", NowUtc());
    TL_RETURN_IF_ERROR(WriteFileAtomic(script, report.slurm_script));
    fs::permissions(script, fs::perms::owner_exec, fs::perm_options::add);
    TL_ASSIGN_OR_RETURN(auto sub, internal::RunCaptured({"sbatch", "--parsable", script.string()}));
    if (sub.exit_code != 0) {
      return IoError(fmt::format("sbatch {} failed (exit {}): {}", script.string(), sub.exit_code,
                                 std::string(Trim(sub.err + sub.out))));
    }
    report.slurm_job_id = std::string(Trim(Split(std::string(Trim(sub.out)), ';').front()));
    LogInfo("batch: submitted job array {} ({} tasks): {}", report.slurm_job_id, todo.size(),
            script.string());
  }
  std::map<size_t, TaskState> last;
  if (!todo.empty() && options.slurm.follow) {
    // squeue lists pending and running tasks ("JOBID_IDX|STATE|REASON");
    // the job is done when none is left.
    int empty_polls = 0;
    while (!(stop && stop->load())) {
      auto q = internal::RunCaptured(
          {"squeue", "-h", "-r", "-j", report.slurm_job_id, "-o", "%i|%T|%R"});
      if (!q) return std::unexpected(q.error());
      std::map<size_t, TaskState> now;
      if (q->exit_code == 0) {
        for (const auto& line : Split(q->out, '\n')) {
          auto f = Split(std::string(Trim(line)), '|');
          if (f.size() < 3) continue;
          auto us = f[0].find('_');
          if (us == std::string::npos) continue;
          auto idx = ParseInt(f[0].substr(us + 1));
          if (idx) now[static_cast<size_t>(*idx)] = {f[1], f[2]};
        }
      }
      for (const auto& [i, st] : now) {
        if (i >= manifest.matches.size()) continue;
        if (last[i].state != st.state) {
          LogInfo("batch: {} (task {}): {} {}", manifest.matches[i].id, i, st.state, st.detail);
        }
        last[i] = st;
      }
      // squeue errors for a job it no longer knows (exit 1); both mean done.
      if (now.empty()) {
        if (++empty_polls >= 2 || q->exit_code != 0) break;
      } else {
        empty_polls = 0;
      }
      std::this_thread::sleep_for(std::chrono::duration<double>(options.slurm.poll_interval_s));
    }
  }
  auto finished = report.slurm_job_id.empty() ? std::map<size_t, TaskState>{}
                                              : FinishedStates(report.slurm_job_id);
  auto records = ReadReports(manifest, root);
  for (size_t i = 0; i < plans.size(); ++i) {
    MatchReport r = records[i];
    if (plans[i].action == MatchAction::kSkip) {
      r.state = "complete";
      r.reason = plans[i].reason;
    } else if (plans[i].action == MatchAction::kGiveUp) {
      r.state = "gave-up";
      r.reason = plans[i].reason;
    } else {
      ++report.ran;
      r.slurm_log = root / ".batch" / fmt::format("slurm-{}_{}.log", report.slurm_job_id, i);
      auto f = finished.find(i);
      if (f != finished.end() && f->second.state != "COMPLETED") {
        r.reason = fmt::format("Slurm task {}: {} ({}){}{}", i, f->second.state, f->second.detail,
                               r.reason.empty() ? "" : ": ", r.reason);
        if (r.state == "running" || r.state == "pending") r.state = "failed";
      }
      if (r.state != "complete") {
        LogWarning("batch: {}: {}: {} (logs: {}, {})", r.id, r.state, r.reason,
                   r.slurm_log.string(), r.log.string());
      } else {
        LogInfo("batch: {}: complete in {:.1f} s", r.id, r.wall_s);
      }
    }
    report.matches.push_back(r);
  }
  TL_ASSIGN_OR_RETURN(report.season_csv, WriteSeasonTable(manifest, root));
  Summarise(manifest, root, &report);
  return report;
}

}  // namespace touchline::batch
