#include "touchline/pipeline/frame_policy.h"

#include <gtest/gtest.h>

#include <vector>

namespace touchline {
namespace {

FrameWork At(int index, double fps, bool cut = false) {
  FrameWork w;
  w.frame.index = index;
  w.frame.time_ms = index * 1000.0 / fps;
  w.cut = cut;
  return w;
}

TEST(FramePolicy, NominalTenHertzOnTwentyFiveFpsDetectsTenFramesASecond) {
  FramePolicy policy(FramePolicyOptions{});
  std::vector<int> detected;
  for (int i = 0; i < 250; ++i) {  // 10 s.
    FrameWork w = At(i, 25);
    policy.PlanDetection(&w);
    if (w.plan.detect) detected.push_back(i);
  }
  // Due times 0, 100, 200, ... ms fall on frames 0, 3 (120 ms), 5 (200 ms),
  // 8, 10, ...: exactly 10 per second, never more than 3 frames apart.
  ASSERT_GE(detected.size(), 5u);
  EXPECT_EQ((std::vector<int>(detected.begin(), detected.begin() + 5)),
            (std::vector<int>{0, 3, 5, 8, 10}));
  EXPECT_EQ(detected.size(), 100u);
  EXPECT_EQ(policy.detections_planned(), 100);
  for (size_t k = 1; k < detected.size(); ++k) EXPECT_LE(detected[k] - detected[k - 1], 3);
}

TEST(FramePolicy, ACutIsDetectedAndRestartsTheSchedule) {
  FramePolicy policy(FramePolicyOptions{});
  std::vector<int> detected;
  for (int i = 0; i < 12; ++i) {
    FrameWork w = At(i, 25, /*cut=*/i == 4);
    policy.PlanDetection(&w);
    if (w.plan.detect) detected.push_back(i);
  }
  // 0, 3, then the cut at 4 (160 ms) restarts: 4, 7 (280 ms >= 260), 9, ...
  EXPECT_EQ(detected, (std::vector<int>{0, 3, 4, 7, 9}));
}

TEST(FramePolicy, ZeroHertzDetectsEveryFrameAndAGapRestartsTheSchedule) {
  FramePolicyOptions every;
  every.detection_hz = 0;
  FramePolicy all(every);
  for (int i = 0; i < 10; ++i) {
    FrameWork w = At(i, 25);
    all.PlanDetection(&w);
    EXPECT_TRUE(w.plan.detect) << i;
  }
  // 5 Hz on 25 fps with a 2 s gap in the timestamps: the frame after the gap
  // is detected and the schedule goes on from it (no burst to catch up).
  FramePolicyOptions five;
  five.detection_hz = 5;
  FramePolicy policy(five);
  std::vector<double> detected_ms;
  for (double t : {0.0, 40.0, 200.0, 240.0, 2240.0, 2280.0, 2320.0, 2440.0}) {
    FrameWork w;
    w.frame.time_ms = t;
    policy.PlanDetection(&w);
    if (w.plan.detect) detected_ms.push_back(t);
  }
  EXPECT_EQ(detected_ms, (std::vector<double>{0.0, 200.0, 2240.0, 2440.0}));
}

// Runs the calibration half over frames whose calibration is valid or not
// as `valid(i)` says, as the calibrate stage would report it.
TEST(FramePolicy, LinesEveryNthFrameWhileTrackedAndAfterAnInvalidFrame) {
  FramePolicyOptions o;
  o.line_refine_interval_frames = 4;
  o.has_given_calibration = true;
  FramePolicy policy(o);
  std::vector<int> refined;
  for (int i = 0; i < 15; ++i) {
    FrameWork w = At(i, 25);
    policy.PlanCalibration(&w);
    EXPECT_EQ(w.plan.anchor_given, i == 0);
    w.calibration_step = i == 0 ? CalibrationStep::kGiven : CalibrationStep::kTracked;
    w.calibration.valid = i != 9;
    if (i > 0 && w.plan.refine_lines) refined.push_back(i);
    policy.ObserveCalibration(w);
  }
  // The anchor measures the lines; then every 4th frame; frame 9 was not
  // valid, so frame 10 looks at the lines again and the count restarts.
  EXPECT_EQ(refined, (std::vector<int>{4, 8, 10, 14}));
}

TEST(FramePolicy, MisalignedForTooLongIsDroppedThenLinesAreRateLimited) {
  FramePolicyOptions o;
  o.max_misaligned_frames = 3;
  o.auto_calibration_interval_frames = 5;
  FramePolicy policy(o);
  // Frame 0 calibrated from the lines, 1-4 tracked but misaligned.
  std::vector<bool> dropped, lines_due;
  for (int i = 0; i < 12; ++i) {
    FrameWork w = At(i, 25);
    policy.PlanCalibration(&w);
    dropped.push_back(w.plan.drop_calibration);
    lines_due.push_back(w.plan.try_lines);
    if (i == 0) {
      w.calibration_step = CalibrationStep::kFromLines;
      w.calibration.valid = true;
    } else if (i <= 4) {
      w.calibration_step = CalibrationStep::kTracked;  // Misaligned.
    } else {
      // Uncalibrated after the drop: the stage tries the lines when due and
      // otherwise reports that the last homography did not re-anchor.
      w.calibration_step =
          w.plan.try_lines ? CalibrationStep::kFromLines : CalibrationStep::kLastFailed;
    }
    policy.ObserveCalibration(w);
  }
  // Four misaligned frames (> 3) drop the calibration before frame 5.
  EXPECT_EQ(dropped, (std::vector<bool>{false, false, false, false, false, true, false, false,
                                        false, false, false, false}));
  // Lines: tried at 0 (never tried before). The interval counts the frames
  // spent uncalibrated after that (5-9), so they are due again at 10.
  for (int i = 0; i < 12; ++i) EXPECT_EQ(lines_due[static_cast<size_t>(i)], i == 0 || i == 10) << i;
}

TEST(FramePolicy, AfterACutTheLinesComeFirstAndAreDueAtOnce) {
  FramePolicy policy(FramePolicyOptions{});
  FrameWork first = At(0, 25);
  policy.PlanCalibration(&first);
  first.calibration_step = CalibrationStep::kFromLines;
  policy.ObserveCalibration(first);
  FrameWork next = At(1, 25);
  policy.PlanCalibration(&next);
  EXPECT_FALSE(next.plan.try_lines);  // Tried one frame ago.
  EXPECT_FALSE(next.plan.lines_first);
  next.calibration_step = CalibrationStep::kLastFailed;
  policy.ObserveCalibration(next);
  FrameWork cut = At(2, 25, /*cut=*/true);
  policy.PlanCalibration(&cut);
  EXPECT_TRUE(cut.plan.try_lines);
  EXPECT_TRUE(cut.plan.lines_first);
}

// A shot the image calibration keeps failing on: every try runs the
// landmark model, the line search only after 4, 12, 28, ... failed tries
// (never on the first: it added no correct calibration there); a cut starts
// the count again, and so does a success.
TEST(FramePolicy, TheLineSearchBacksUpTheModelAfterFailedTriesAtDoublingGaps) {
  FramePolicyOptions o;
  o.auto_calibration_interval_frames = 1;  // A try every other frame,
  o.auto_calibration_max_interval_frames = 1;  // the gap never doubling.
  o.line_search_every_tries = 4;
  FramePolicy policy(o);
  std::vector<bool> search;
  int frame = 0;
  // Frames until the next try (the ones between report that the last
  // homography did not re-anchor), then the try itself.
  auto try_once = [&](bool cut, bool success) {
    while (true) {
      FrameWork w = At(frame++, 25, cut);
      policy.PlanCalibration(&w);
      if (!w.plan.try_lines) {
        ASSERT_FALSE(cut);
        w.calibration_step = CalibrationStep::kLastFailed;
        policy.ObserveCalibration(w);
        continue;
      }
      search.push_back(w.plan.line_search);
      w.calibration_step = CalibrationStep::kFromLines;
      w.calibration.valid = success;
      policy.ObserveCalibration(w);
      break;
    }
    if (success) {  // Followed one frame, misaligned: lost again.
      FrameWork lost = At(frame++, 25);
      policy.PlanCalibration(&lost);
      lost.calibration_step = CalibrationStep::kTracked;
      policy.ObserveCalibration(lost);
    }
  };
  for (int i = 0; i < 6; ++i) try_once(false, false);  // Tries 1-6 fail.
  try_once(true, false);                               // A cut: a new shot.
  for (int i = 0; i < 4; ++i) try_once(false, false);  // 4 failed since the cut.
  try_once(false, true);                               // Calibrated, then lost.
  for (int i = 0; i < 5; ++i) try_once(false, false);  // The count starts again.
  EXPECT_EQ(search, (std::vector<bool>{false, false, false, false, true, false,  // the 5th
                                       false, false, false, false, true,         // after the cut
                                       false,                                    // success
                                       false, false, false, false, true}));
  // 0: the landmark model alone, never the line search (real time).
  o.line_search_every_tries = 0;
  FramePolicy never(o);
  for (int i = 0; i < 3; ++i) {
    FrameWork w = At(i, 25, /*cut=*/i > 0);
    never.PlanCalibration(&w);
    EXPECT_TRUE(w.plan.try_lines) << i;
    EXPECT_FALSE(w.plan.line_search) << i;
    w.calibration_step = CalibrationStep::kFromLines;
    never.ObserveCalibration(w);
  }
  // A shot that never calibrates: the gap doubles after each search (after
  // 4, 12, 28 failed tries with N = 4), so a fixed camera the line search
  // cannot read costs a handful of searches, not one every 4 tries all
  // match long.
  o.line_search_every_tries = 4;
  FramePolicy doubling(o);
  search.clear();
  frame = 0;
  std::vector<int> searched;
  for (int i = 0; i < 40; ++i) {
    FrameWork w = At(frame++, 25, /*cut=*/i == 0);
    doubling.PlanCalibration(&w);
    ASSERT_TRUE(w.plan.try_lines) << i;
    if (w.plan.line_search) searched.push_back(i);
    w.calibration_step = CalibrationStep::kFromLines;
    w.calibration.valid = false;
    doubling.ObserveCalibration(w);
    FrameWork between = At(frame++, 25);  // interval 1: the next frame waits.
    doubling.PlanCalibration(&between);
    between.calibration_step = CalibrationStep::kLastFailed;
    doubling.ObserveCalibration(between);
  }
  EXPECT_EQ(searched, (std::vector<int>{4, 12, 28}));
  // N = 1: after 1, 3, 7, ... failed tries, never on a shot's first.
  o.line_search_every_tries = 1;
  FramePolicy every(o);
  searched.clear();
  for (int i = 0; i < 10; ++i) {
    FrameWork w = At(2 * i, 25, /*cut=*/i == 0);
    every.PlanCalibration(&w);
    ASSERT_TRUE(w.plan.try_lines) << i;
    if (w.plan.line_search) searched.push_back(i);
    w.calibration_step = CalibrationStep::kFromLines;
    every.ObserveCalibration(w);
    FrameWork between = At(2 * i + 1, 25);
    every.PlanCalibration(&between);
    between.calibration_step = CalibrationStep::kLastFailed;
    every.ObserveCalibration(between);
  }
  EXPECT_EQ(searched, (std::vector<int>{1, 3, 7}));
}

// A shot the calibration keeps failing on: the frames waited between tries
// double from N up to M (N 12, M 25: tries at frames 0, 13, 38, 64, 90,
// ...); a success restarts the gaps at N, and so does a cut.
TEST(FramePolicy, FailedTriesBackOffUpToTheMaximumGap) {
  FramePolicyOptions o;
  o.auto_calibration_interval_frames = 12;
  o.auto_calibration_max_interval_frames = 25;
  FramePolicy policy(o);
  std::vector<int> tried;
  // Every try fails but the 7th, whose calibration is lost on the next
  // frame; a cut at frame 250.
  for (int i = 0; i < 320; ++i) {
    FrameWork w = At(i, 25, /*cut=*/i == 250);
    policy.PlanCalibration(&w);
    if (w.plan.try_lines) {
      tried.push_back(i);
      w.calibration_step = CalibrationStep::kFromLines;
      w.calibration.valid = tried.size() == 7;
    } else {
      w.calibration_step = CalibrationStep::kLastFailed;
    }
    policy.ObserveCalibration(w);
    if (i == 100) EXPECT_EQ(policy.CalibrationTryGap(), 25);
  }
  EXPECT_EQ(tried, (std::vector<int>{0, 13, 38, 64, 90, 116, 142,  // 12, 24, then 25 waited
                                     155, 168, 193, 219, 245,       // after the success
                                     250, 263, 288, 314}));         // the cut
  // M = N: a try every N frames, as before the back-off.
  o.auto_calibration_max_interval_frames = 12;
  FramePolicy flat(o);
  tried.clear();
  for (int i = 0; i < 60; ++i) {
    FrameWork w = At(i, 25);
    flat.PlanCalibration(&w);
    if (w.plan.try_lines) tried.push_back(i);
    w.calibration_step =
        w.plan.try_lines ? CalibrationStep::kFromLines : CalibrationStep::kLastFailed;
    flat.ObserveCalibration(w);
  }
  EXPECT_EQ(tried, (std::vector<int>{0, 13, 26, 39, 52}));
  o.auto_calibration_max_interval_frames = 0;
  EXPECT_NE(o.Validate().error().message.find("auto_calibration_max_interval_frames"),
            std::string::npos);
}

TEST(FramePolicy, InvalidInputNamesTheField) {
  FramePolicyOptions o;
  o.detection_hz = -1;
  EXPECT_NE(o.Validate().error().message.find("detection_hz"), std::string::npos);
  o = {};
  o.line_refine_interval_frames = 0;
  EXPECT_NE(o.Validate().error().message.find("line_refine_interval_frames"), std::string::npos);
  o = {};
  o.auto_calibration_interval_frames = 0;
  EXPECT_NE(o.Validate().error().message.find("auto_calibration_interval_frames"),
            std::string::npos);
  o = {};
  o.max_misaligned_frames = 0;
  EXPECT_NE(o.Validate().error().message.find("max_misaligned_frames"), std::string::npos);
  o = {};
  o.line_search_every_tries = -1;
  EXPECT_NE(o.Validate().error().message.find("line_search_every_tries"), std::string::npos);
  EXPECT_TRUE(FramePolicyOptions{}.Validate());
}

}  // namespace
}  // namespace touchline
