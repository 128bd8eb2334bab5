// `touchline batch` end to end with the local runner, through the real
// binary on the real DFL clip (short runs: --max-frames): two matches
// complete, a killed batch leaves the running match not looking finished
// and a re-run resumes it without redoing the finished one, a further
// re-run does no work, season.csv equals the per-match summaries, and a
// failing match is retried up to --max-attempts and then given up.
#include "touchline/batch/batch.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "touchline/testing/test_data.h"
#include "touchline/util/csv.h"
#include "touchline/util/file.h"
#include "touchline/util/json.h"

namespace touchline::batch {
namespace {

namespace fs = std::filesystem;

Json ReadJson(const fs::path& p) {
  auto text = ReadFileToString(p);
  if (!text) return Json();
  auto j = ParseJson(*text, p.string());
  return j ? *j : Json();
}

std::string State(const fs::path& match_dir) {
  Json j = ReadJson(match_dir / "batch.json");
  return j.is_object() && j.contains("state") ? j["state"].get<std::string>() : "";
}

// Waits up to `seconds` for `done`; false on timeout.
bool WaitFor(const std::function<bool()>& done, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return done();
}

pid_t StartTouchline(const std::vector<std::string>& args, const fs::path& log) {
  const std::string bin = testing::TouchlineBinary().string();
  pid_t pid = fork();
  if (pid == 0) {
    FILE* f = std::fopen(log.c_str(), "w");
    if (f) {
      dup2(fileno(f), STDOUT_FILENO);
      dup2(fileno(f), STDERR_FILENO);
    }
    std::vector<char*> argv = {const_cast<char*>(bin.c_str())};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

std::string Clip() {
  return testing::RequireData("videos/dfl-bundesliga-08fd33_4/08fd33_4.mp4").string();
}

TEST(BatchLocal, TwoMatchesCompleteKilledRunResumesRerunDoesNoWork) {
  const fs::path dir = testing::TempDir();
  const fs::path root = dir / "season";
  // m2 runs longer, so the batch can be killed while it runs.
  std::ofstream(dir / "manifest.csv")
      << "id,video,options\n"
      << "m1," << Clip() << ",--max-frames 8 --no-videos --mode realtime\n"
      << "m2," << Clip() << ",--max-frames 20 --no-videos --mode realtime\n";
  const fs::path log = dir / "first.log";
  pid_t batch = StartTouchline({"batch", (dir / "manifest.csv").string(), "--out", root.string(),
                                "--jobs", "1", "--threads-per-match", "1"},
                               log);
  ASSERT_GT(batch, 0);
  const bool m2_running = WaitFor(
      [&] {
        return State(root / "m1") == "complete" && State(root / "m2") == "running" &&
               ReadJson(root / "m2" / "batch.json").contains("analyze_pid");
      },
      600);
  kill(batch, SIGKILL);
  int status = 0;
  waitpid(batch, &status, 0);
  ASSERT_TRUE(m2_running) << "m1 did not complete / m2 did not start: "
                          << ReadFileToString(log).value_or("");
  // The killed batch's analyze of m2 gets SIGTERM and stops; it must not
  // look finished.
  const auto analyze_pid =
      static_cast<pid_t>(ReadJson(root / "m2" / "batch.json")["analyze_pid"].get<long long>());
  ASSERT_TRUE(WaitFor([&] { return kill(analyze_pid, 0) != 0; }, 300));
  EXPECT_EQ(State(root / "m2"), "running");
  const Json killed_summary = ReadJson(root / "m2" / "summary.json");  // null when none
  EXPECT_FALSE(killed_summary.is_object() && killed_summary.value("status", "") == "complete");
  const auto m1_summary_time = fs::last_write_time(root / "m1" / "summary.json");

  // Resume: m1 is skipped, m2 runs again and completes.
  auto resumed = testing::RunTouchline("batch " + (dir / "manifest.csv").string() + " --out " +
                                       root.string() + " --jobs 1 --threads-per-match 1 --json");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  Json r = ParseJson(resumed.out).value_or(Json());
  ASSERT_TRUE(r.is_object()) << resumed.out;
  EXPECT_EQ(r["ran"], 1);
  EXPECT_EQ(r["skipped"], 1);
  EXPECT_EQ(r["all_complete"], true);
  EXPECT_EQ(r["matches"][0]["state"], "complete");
  EXPECT_EQ(r["matches"][0]["attempts"], 1);
  EXPECT_EQ(r["matches"][1]["state"], "complete");
  EXPECT_EQ(r["matches"][1]["attempts"], 2);
  EXPECT_EQ(fs::last_write_time(root / "m1" / "summary.json"), m1_summary_time);
  EXPECT_EQ(ReadJson(root / "m2" / "summary.json")["status"], "complete");

  // A re-run does no work: nothing runs, no log grows.
  const auto log_size = fs::file_size(root / "m2" / "analyze.log");
  auto again = testing::RunTouchline("batch " + (dir / "manifest.csv").string() + " --out " +
                                     root.string() + " --json");
  ASSERT_EQ(again.exit_code, 0) << again.err;
  Json a = ParseJson(again.out).value_or(Json());
  EXPECT_EQ(a["ran"], 0);
  EXPECT_EQ(a["skipped"], 2);
  EXPECT_EQ(fs::file_size(root / "m2" / "analyze.log"), log_size);
  EXPECT_EQ(fs::last_write_time(root / "m1" / "summary.json"), m1_summary_time);

  // season.csv: one row per match and player, the figures of summary.json.
  auto season = ReadCsvFile(root / "season.csv");
  ASSERT_TRUE(season) << season.error().ToString();
  for (const std::string id : {"m1", "m2"}) {
    Json s = ReadJson(root / id / "summary.json");
    size_t rows = 0;
    double distance = 0, csv_distance = 0;
    ASSERT_FALSE(s["players"].empty()) << id << ": no players tracked";
    for (const auto& p : s["players"]) distance += p["distance_m"].get<double>();
    for (const auto& row : season->rows) {
      if (row.fields[0] != id) continue;
      ++rows;
      EXPECT_EQ(row.fields[1], "complete");
      csv_distance += std::stod(row.fields[5]);
    }
    EXPECT_EQ(rows, std::max<size_t>(1, s["players"].size())) << id;
    EXPECT_NEAR(csv_distance, distance, 0.01 * rows) << id;
  }

  // Changed inputs are noticed: new options for m1 run it again.
  std::ofstream(dir / "manifest.csv")
      << "id,video,options\n"
      << "m1," << Clip() << ",--max-frames 4 --no-videos --mode realtime\n"
      << "m2," << Clip() << ",--max-frames 20 --no-videos --mode realtime\n";
  auto dry = testing::RunTouchline("batch " + (dir / "manifest.csv").string() + " --out " +
                                   root.string() + " --dry-run --json");
  ASSERT_EQ(dry.exit_code, 0) << dry.err;
  Json d = ParseJson(dry.out).value_or(Json());
  EXPECT_EQ(d["matches"][0]["state"], "run");
  EXPECT_EQ(d["matches"][0]["reason"], "inputs changed");
  EXPECT_EQ(d["matches"][1]["state"], "skip");
}

TEST(BatchLocal, FailingMatchIsRetriedThenGivenUp) {
  const fs::path dir = testing::TempDir();
  std::ofstream(dir / "broken.mp4") << "not a video";
  std::ofstream(dir / "m.csv") << "id,video\nbroken,broken.mp4\n";
  const std::string cmd = "batch " + (dir / "m.csv").string() + " --out " +
                          (dir / "root").string() + " --max-attempts 2 --json";
  for (int attempt = 1; attempt <= 2; ++attempt) {
    auto r = testing::RunTouchline(cmd);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    Json j = ParseJson(r.out).value_or(Json());
    ASSERT_TRUE(j.is_object()) << r.out << r.err;
    EXPECT_EQ(j["matches"][0]["state"], "failed");
    EXPECT_EQ(j["matches"][0]["failures"], attempt);
    EXPECT_NE(j["matches"][0]["reason"].get<std::string>().find("analyze exited with"),
              std::string::npos);
    EXPECT_TRUE(fs::exists(j["matches"][0]["log"].get<std::string>()));
  }
  auto gave_up = testing::RunTouchline(cmd);
  EXPECT_EQ(gave_up.exit_code, 1);
  Json j = ParseJson(gave_up.out).value_or(Json());
  EXPECT_EQ(j["ran"], 0);
  EXPECT_EQ(j["matches"][0]["state"], "gave-up");
  EXPECT_EQ(ReadJson(dir / "root" / "broken" / "batch.json")["attempts"], 2);
  auto season = ReadCsvFile(dir / "root" / "season.csv");
  ASSERT_TRUE(season);
  ASSERT_EQ(season->rows.size(), 1u);
  EXPECT_EQ(season->rows[0].fields[1], "failed");
  // Flags that cannot work are refused before anything runs.
  auto too_many =
      testing::RunTouchline("batch " + (dir / "m.csv").string() + " --out " +
                            (dir / "r2").string() + " --jobs 64 --threads-per-match 64");
  EXPECT_EQ(too_many.exit_code, 2);
  EXPECT_NE(too_many.err.find("cores"), std::string::npos) << too_many.err;
  EXPECT_FALSE(fs::exists(dir / "r2"));
}

}  // namespace
}  // namespace touchline::batch
