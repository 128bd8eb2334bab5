// `touchline batch --runner slurm` end to end on a real single-node Slurm
// cluster (slurmctld + slurmd + munged on localhost, started by the test:
// testing/services.h): the job script of --dry-run, then a two-match batch
// and a broken match through sbatch, followed with squeue; the broken
// match's failure names its logs; a re-run submits nothing.
//
// Not compiled in the sanitizer build (TOUCHLINE_SANITIZE_BUILD): it runs the
// same batch code as the local-runner test, and under the sanitizer each
// analyze task takes minutes. That is a build choice, not a skip: the
// Release pass of CI always runs it.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <fstream>

#include "touchline/testing/services.h"
#include "touchline/testing/test_data.h"
#include "touchline/util/file.h"
#include "touchline/util/json.h"

#if !TOUCHLINE_SANITIZE_BUILD

namespace touchline::batch {
namespace {

namespace fs = std::filesystem;

TEST(BatchSlurm, TwoMatchesThroughSbatchAndAFailureWithItsLog) {
  const fs::path conf = testing::SlurmConf();
  ASSERT_FALSE(conf.empty());
  setenv("SLURM_CONF", conf.c_str(), 1);
  const fs::path dir = testing::TempDir();
  const std::string clip =
      testing::RequireData("videos/dfl-bundesliga-08fd33_4/08fd33_4.mp4").string();
  std::ofstream(dir / "broken.mp4") << "not a video";
  std::ofstream(dir / "manifest.csv")
      << "id,video,options\n"
      << "m1," << clip << ",--max-frames 6 --no-videos --size 320x192\n"
      << "m2," << clip << ",--max-frames 6 --no-videos --size 320x192\n"
      << "broken,broken.mp4,\n";
  const std::string base =
      "batch " + (dir / "manifest.csv").string() + " --out " + (dir / "root").string() +
      " --runner slurm --cpus-per-task 1 --mem 400M --time 00:20:00 --poll-s 0.5";

  auto dry = testing::RunTouchline(base + " --dry-run");
  ASSERT_EQ(dry.exit_code, 0) << dry.err;
  EXPECT_NE(dry.out.find("#SBATCH --array=0,1,2\n"), std::string::npos) << dry.out;
  EXPECT_NE(dry.out.find("#SBATCH --cpus-per-task=1\n"), std::string::npos);
  EXPECT_NE(dry.out.find("#SBATCH --mem=400M\n"), std::string::npos);
  EXPECT_NE(dry.out.find("#SBATCH --time=00:20:00\n"), std::string::npos);
  EXPECT_NE(dry.out.find("--run-task \"$SLURM_ARRAY_TASK_ID\""), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "root" / "m1")) << "--dry-run ran something";

  auto run = testing::RunTouchline(base + " --max-attempts 1 --json");
  EXPECT_EQ(run.exit_code, 1) << run.err;  // One match failed.
  Json r = ParseJson(run.out).value_or(Json());
  ASSERT_TRUE(r.is_object()) << run.out << run.err;
  EXPECT_FALSE(r.value("slurm_job_id", "").empty());
  EXPECT_EQ(r["ran"], 3);
  ASSERT_EQ(r["matches"].size(), 3u);
  EXPECT_EQ(r["matches"][0]["state"], "complete") << r.dump(2);
  EXPECT_EQ(r["matches"][1]["state"], "complete") << r.dump(2);
  const Json& broken = r["matches"][2];
  EXPECT_EQ(broken["state"], "failed") << r.dump(2);
  EXPECT_NE(broken["reason"].get<std::string>().find("FAILED"), std::string::npos) << broken.dump();
  ASSERT_TRUE(broken.contains("slurm_log"));
  EXPECT_TRUE(fs::exists(broken["slurm_log"].get<std::string>())) << broken.dump();
  EXPECT_NE(run.err.find(broken["slurm_log"].get<std::string>()), std::string::npos)
      << "the failure's log path is not reported: " << run.err;
  for (const std::string id : {"m1", "m2"}) {
    auto summary = ReadFileToString(dir / "root" / id / "summary.json");
    ASSERT_TRUE(summary) << id;
    EXPECT_EQ(ParseJson(*summary).value_or(Json())["status"], "complete") << id;
    // The task ran under Slurm: its record names the job.
    auto record = ParseJson(ReadFileToString(dir / "root" / id / "batch.json").value_or(""));
    ASSERT_TRUE(record);
    EXPECT_EQ((*record)["slurm_job_id"].get<std::string>().empty(), false);
  }
  auto season = ReadFileToString(dir / "root" / "season.csv");
  ASSERT_TRUE(season);
  EXPECT_NE(season->find("\nm1,complete,"), std::string::npos);
  EXPECT_NE(season->find("\nbroken,"), std::string::npos);

  // A re-run submits nothing: the two are complete, the broken one is given up.
  auto again = testing::RunTouchline(base + " --max-attempts 1 --json");
  Json a = ParseJson(again.out).value_or(Json());
  ASSERT_TRUE(a.is_object()) << again.out << again.err;
  EXPECT_FALSE(a.contains("slurm_job_id")) << a.dump(2);
  EXPECT_EQ(a["skipped"], 2);
  EXPECT_EQ(a["matches"][2]["state"], "gave-up");
}

}  // namespace
}  // namespace touchline::batch

#endif  // !TOUCHLINE_SANITIZE_BUILD
