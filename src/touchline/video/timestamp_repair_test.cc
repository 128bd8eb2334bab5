#include "touchline/video/timestamp_repair.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "touchline/util/random.h"

namespace touchline {
namespace {

struct RepairRun {
  std::vector<double> times_ms;
  TimestampRepairCounts counts;
};

RepairRun Repair(const std::vector<double>& raw_ms, double nominal_fps = 25.0,
                 TimestampRepairOptions options = {}) {
  TimestampRepairer repairer(options, nominal_fps);
  RepairRun run;
  for (double raw : raw_ms) run.times_ms.push_back(repairer.Next(raw).time_ms);
  run.counts = repairer.counts();
  return run;
}

std::vector<double> Steady(int n, double step_ms, double start_ms = 0) {
  std::vector<double> t;
  for (int i = 0; i < n; ++i) t.push_back(start_ms + i * step_ms);
  return t;
}

void ExpectTimes(const RepairRun& run, const std::vector<double>& expected) {
  ASSERT_EQ(run.times_ms.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(run.times_ms[i], expected[i], 1e-9) << "frame " << i;
  }
}

TEST(TimestampRepairer, NominalSteadyClockUnchanged) {
  const auto raw = Steady(50, 40.0, 1200.0);
  const RepairRun run = Repair(raw);
  ExpectTimes(run, raw);
  EXPECT_EQ(run.counts.total(), 0);
}

TEST(TimestampRepairer, VariableFrameRateKeptExactly) {
  // A screen recording: frames only when something changes, steps of
  // 16.7 ms to 2 s; none of them is touched.
  const std::vector<double> raw = {0, 16.7, 33.4, 50.1, 550, 566.7, 2566.7, 2600, 2633.3, 2700};
  const RepairRun run = Repair(raw);
  ExpectTimes(run, raw);
  EXPECT_EQ(run.counts.total(), 0);
}

// OpenCV's FFmpeg reader on a libx264 re-encode of the DFL clip: the last two
// frames come back as 0 ms.
TEST(TimestampRepairer, ZeroAtTheEndIsExtrapolated) {
  auto raw = Steady(169, 40.0);
  raw[167] = 0;
  raw[168] = 0;
  const RepairRun run = Repair(raw);
  ExpectTimes(run, Steady(169, 40.0));
  EXPECT_EQ(run.counts[TimestampRepairKind::kZero], 2);
  EXPECT_EQ(run.counts.total(), 2);
  EXPECT_EQ(run.counts.ToString(), "zero 2");
}

TEST(TimestampRepairer, RepeatedAndBackwardsGlitchesInTheMiddle) {
  std::vector<double> raw = Steady(12, 40.0);
  raw[4] = raw[3];  // Duplicate.
  raw[8] = 20.0;    // One frame far back.
  const RepairRun run = Repair(raw);
  ExpectTimes(run, Steady(12, 40.0));
  EXPECT_EQ(run.counts[TimestampRepairKind::kRepeated], 1);
  EXPECT_EQ(run.counts[TimestampRepairKind::kBackwards], 1);
  EXPECT_EQ(run.counts.total(), 2);
}

TEST(TimestampRepairer, RepeatedAtTheEnd) {
  std::vector<double> raw = Steady(12, 40.0);
  raw[11] = raw[10];
  const RepairRun run = Repair(raw);
  ExpectTimes(run, Steady(12, 40.0));
  EXPECT_EQ(run.counts[TimestampRepairKind::kRepeated], 1);
}

TEST(TimestampRepairer, ClockResetToZeroIsRebased) {
  // Two MPEG-TS recordings concatenated byte by byte: the second restarts
  // at 0. One repair; the second part keeps its own steps after it.
  std::vector<double> raw = Steady(8, 40.0);
  for (double t : Steady(8, 40.0)) raw.push_back(t);
  const RepairRun run = Repair(raw);
  ExpectTimes(run, Steady(16, 40.0));
  EXPECT_EQ(run.counts[TimestampRepairKind::kZero], 1);
  EXPECT_EQ(run.counts.total(), 1);
}

TEST(TimestampRepairer, ClockSteppingBackIsRebased) {
  std::vector<double> raw = Steady(8, 40.0, 5000);
  for (double t : Steady(8, 40.0, 1000)) raw.push_back(t);
  const RepairRun run = Repair(raw);
  ExpectTimes(run, Steady(16, 40.0, 5000));
  EXPECT_EQ(run.counts[TimestampRepairKind::kBackwards], 1);
  EXPECT_EQ(run.counts.total(), 1);
}

TEST(TimestampRepairer, ForwardJumpIsRebasedButRealGapsKept) {
  // A one-hour jump (clock discontinuity) is closed; a 2 s hole (dropped
  // frames, a paused recording) is real and kept.
  std::vector<double> raw = Steady(8, 40.0);
  for (double t : Steady(8, 40.0, 3600000)) raw.push_back(t);
  for (double t : Steady(4, 40.0, 3602280)) raw.push_back(t);
  const RepairRun run = Repair(raw);
  std::vector<double> expected = Steady(16, 40.0);
  for (double t : Steady(4, 40.0, 2600)) expected.push_back(t);
  ExpectTimes(run, expected);
  EXPECT_EQ(run.counts[TimestampRepairKind::kJump], 1);
  EXPECT_EQ(run.counts.total(), 1);
}

TEST(TimestampRepairer, IsolatedJumpGlitch) {
  std::vector<double> raw = Steady(10, 40.0);
  raw[5] = 1e9;
  const RepairRun run = Repair(raw);
  ExpectTimes(run, Steady(10, 40.0));
  EXPECT_EQ(run.counts[TimestampRepairKind::kJump], 1);
}

TEST(TimestampRepairer, MissingTimes) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const RepairRun run =
      Repair({nan, 40, 80, nan, 160, std::numeric_limits<double>::infinity(), 240});
  ExpectTimes(run, {0, 40, 80, 120, 160, 200, 240});
  EXPECT_EQ(run.counts[TimestampRepairKind::kMissing], 3);
}

TEST(TimestampRepairer, DegenerateNoTimestampsAtAllUseTheNominalRate) {
  // The one case where time comes from a rate: a source that has no clock.
  ExpectTimes(Repair({0, 0, 0, 0}, 50.0), {0, 20, 40, 60});
  // A rate that is no frame rate (the 90 kHz MPEG-TS clock) is not used.
  const RepairRun run = Repair({0, 0, 0}, 90000.0);
  ExpectTimes(run, {0, 40, 80});
  EXPECT_EQ(run.counts[TimestampRepairKind::kZero], 2);
}

TEST(TimestampRepairer, ExtrapolatesWithTheMedianOfRecentSteps) {
  // 30 fps after 25 fps: the repaired frame follows the recent rate, not the
  // container's nominal one.
  std::vector<double> raw = Steady(10, 40.0);
  for (int i = 1; i <= 10; ++i) raw.push_back(360 + i * 33.0);
  raw.push_back(0);
  const RepairRun run = Repair(raw, 25.0);
  EXPECT_NEAR(run.times_ms.back(), 360 + 11 * 33.0, 1e-9);
}

// Random VFR clocks with isolated bad frames: times always strictly
// increase, every good frame keeps its own time, and a repaired frame lands
// within the neighbouring good frames.
TEST(TimestampRepairer, RandomGlitchesNeverTouchGoodFrames) {
  Rng& rng = GlobalRng();
  std::uniform_real_distribution<double> step(30.0, 45.0);
  std::uniform_int_distribution<int> kind(0, 4);
  std::bernoulli_distribution glitch(0.1);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> truth = {1000.0};
    for (int i = 1; i < 200; ++i) truth.push_back(truth.back() + step(rng));
    std::vector<double> raw = truth;
    std::vector<bool> bad(truth.size(), false);
    for (size_t i = 1; i + 1 < truth.size(); ++i) {
      if (bad[i - 1] || !glitch(rng)) continue;
      bad[i] = true;
      switch (kind(rng)) {
        case 0:
          raw[i] = 0;
          break;
        case 1:
          raw[i] = std::numeric_limits<double>::quiet_NaN();
          break;
        case 2:
          raw[i] = raw[i - 1];
          break;
        case 3:
          raw[i] = truth[i] - 500;
          break;
        case 4:
          raw[i] = truth[i] + 1e7;
          break;
      }
    }
    const RepairRun run = Repair(raw);
    long long bad_count = 0;
    for (size_t i = 0; i < truth.size(); ++i) {
      if (i > 0) {
        ASSERT_GT(run.times_ms[i], run.times_ms[i - 1]) << "trial " << trial;
      }
      if (bad[i]) {
        ++bad_count;
        EXPECT_LT(run.times_ms[i], truth[i + 1]) << "trial " << trial << " frame " << i;
      } else {
        EXPECT_EQ(run.times_ms[i], truth[i]) << "trial " << trial << " frame " << i;
      }
    }
    EXPECT_EQ(run.counts.total(), bad_count);
  }
}

TEST(TimestampRepairKind, RoundTrip) {
  for (auto kind :
       {TimestampRepairKind::kZero, TimestampRepairKind::kMissing, TimestampRepairKind::kRepeated,
        TimestampRepairKind::kBackwards, TimestampRepairKind::kJump}) {
    EXPECT_EQ(TimestampRepairKindFromString(ToString(kind)).value(), kind);
  }
  EXPECT_FALSE(TimestampRepairKindFromString("late").has_value());
}

TEST(TimestampRepairOptions, InvalidInput) {
  TimestampRepairOptions options;
  EXPECT_TRUE(options.Validate().has_value());
  options.max_step_ms = 0;
  ASSERT_FALSE(options.Validate().has_value());
  EXPECT_NE(options.Validate().error().message.find("max_step_ms"), std::string::npos);
  options = {};
  options.history_frames = 0;
  EXPECT_NE(options.Validate().error().message.find("history_frames"), std::string::npos);
}

}  // namespace
}  // namespace touchline
