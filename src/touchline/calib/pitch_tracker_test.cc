#include "touchline/calib/pitch_tracker.h"

#include <cstdio>

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "touchline/calib/homography_estimation.h"
#include "touchline/calib/synthetic_pitch.h"
#include "touchline/testing/test_data.h"
#include "touchline/util/file.h"
#include "touchline/util/strings.h"
#include "touchline/video/frame_source.h"

namespace touchline {
namespace {

const cv::Size kSize(960, 540);

// Camera on the near side, 30 m up, panning from the left penalty area
// towards the centre while zooming in slightly.
Homography CameraAt(double t) {
  return BroadcastHomography({52.5, 68 + 40, -30}, {25 + 25 * t, 34 - 4 * t}, 900 + 200 * t, kSize);
}

// Mean image distance between the projections of the markings visible in
// an image of `size`.
double MeanPx(const Homography& a, const Homography& b, cv::Size size = kSize) {
  double sum = 0;
  int n = 0;
  // Keep the Result alive: ranging over `*SampleMarkings(...)` would iterate a
  // destroyed temporary.
  const auto markings = SampleMarkings(DefaultPitchModel(), 2.0);
  EXPECT_TRUE(markings.has_value());
  if (!markings) return 1e9;
  for (const auto& m : *markings) {
    for (const auto& p : m.points_m) {
      const auto qa = ProjectToImage(a, p), qb = ProjectToImage(b, p);
      if (!qa || !qb || qa->x < 0 || qa->y < 0 || qa->x > size.width || qa->y > size.height)
        continue;
      sum += cv::norm(*qa - *qb);
      ++n;
    }
  }
  return n ? sum / n : 1e9;
}

TEST(PitchTracker, NominalSyntheticPanAndZoom) {
  const cv::Mat texture = MakePitchTexture(DefaultPitchModel());
  const int frames = 40;
  PitchTracker tracker(DefaultPitchModel());
  auto s = tracker.Anchor(RenderPitchView(texture, DefaultPitchModel(), CameraAt(0), kSize),
                          CameraAt(0));
  ASSERT_TRUE(s) << s.error().ToString();
  EXPECT_GT(*s->alignment, 0.9);  // The true homography lands on the lines.
  for (int i = 1; i < frames; ++i) {
    const double t = static_cast<double>(i) / (frames - 1);
    const cv::Mat frame = RenderPitchView(texture, DefaultPitchModel(), CameraAt(t), kSize);
    s = tracker.Track(frame);
    ASSERT_TRUE(s) << s.error().ToString();
    ASSERT_TRUE(s->homography);
    EXPECT_TRUE(s->valid) << "frame " << i;
    EXPECT_LT(MeanPx(*s->homography, CameraAt(t)), 1.5) << "frame " << i;
  }
}

// Flow-only steps between line re-anchorings (analyze's
// line_refine_interval_frames): the homography still follows the pan and
// zoom, the alignment is the last one measured, and a step with the lines
// measures it again.
TEST(PitchTracker, FlowOnlyStepsFollowTheCameraBetweenLineSteps) {
  const cv::Mat texture = MakePitchTexture(DefaultPitchModel());
  const int frames = 20;
  PitchTracker tracker(DefaultPitchModel());
  auto s = tracker.Anchor(RenderPitchView(texture, DefaultPitchModel(), CameraAt(0), kSize),
                          CameraAt(0));
  ASSERT_TRUE(s) << s.error().ToString();
  const double anchor_alignment = *s->alignment;
  for (int i = 1; i < frames; ++i) {
    const double t = 0.5 * i / (frames - 1);
    const cv::Mat frame = RenderPitchView(texture, DefaultPitchModel(), CameraAt(t), kSize);
    const bool lines = i % 5 == 0;
    s = tracker.Track(frame, {}, lines);
    ASSERT_TRUE(s) << s.error().ToString();
    ASSERT_TRUE(s->homography);
    EXPECT_TRUE(s->valid) << "frame " << i;
    if (!lines) {
      EXPECT_FALSE(s->refined);
      if (i < 5) EXPECT_EQ(*s->alignment, anchor_alignment);
    }
    // Four flow steps drift a little more than a line step leaves.
    EXPECT_LT(MeanPx(*s->homography, CameraAt(t)), lines ? 1.5 : 3.0) << "frame " << i;
  }
}

// Features followed from frame to frame (refill_fraction 0.5, the
// default) against corners found afresh on every frame (1): over 30
// flow-only steps of a pan and zoom (no line re-anchoring to hide drift),
// the followed features drift no more than fresh ones.
TEST(PitchTracker, FollowedFeaturesDriftNoMoreThanFreshCorners) {
  const cv::Mat texture = MakePitchTexture(DefaultPitchModel());
  const int frames = 31;
  double error[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    PitchTrackerOptions o;
    o.refill_fraction = k == 0 ? 0.5 : 1.0;
    PitchTracker tracker(DefaultPitchModel(), o);
    auto s = tracker.Anchor(RenderPitchView(texture, DefaultPitchModel(), CameraAt(0), kSize),
                            CameraAt(0));
    ASSERT_TRUE(s) << s.error().ToString();
    for (int i = 1; i < frames; ++i) {
      const double t = 0.6 * i / (frames - 1);
      s = tracker.Track(RenderPitchView(texture, DefaultPitchModel(), CameraAt(t), kSize), {},
                        /*use_lines=*/false);
      ASSERT_TRUE(s) << s.error().ToString();
      ASSERT_TRUE(s->homography);
      ASSERT_TRUE(s->tracked) << "frame " << i;
      error[k] = std::max(error[k], MeanPx(*s->homography, CameraAt(t)));
    }
  }
  std::printf("flow only, 30 steps: worst mean error followed %.3f px, fresh %.3f px\n", error[0],
              error[1]);
  EXPECT_LT(error[0], error[1] + 0.25);
  EXPECT_LT(error[0], 3.0);
  PitchTrackerOptions bad;
  bad.refill_fraction = 1.5;
  EXPECT_NE(bad.Validate().error().message.find("refill_fraction"), std::string::npos);
}

TEST(PitchTracker, RefinementRemovesAnInitialError) {
  const cv::Mat texture = MakePitchTexture(DefaultPitchModel());
  const cv::Mat frame = RenderPitchView(texture, DefaultPitchModel(), CameraAt(0.3), kSize);
  // A calibration about 9 px off (translated image).
  const cv::Matx33d shift(1, 0, 7, 0, 1, 6, 0, 0, 1);
  const auto wrong = Homography::FromImageFromPitch(shift * CameraAt(0.3).image_from_pitch);
  ASSERT_TRUE(wrong);
  const cv::Mat dist = LineDistanceMap(DetectPitchLinePixels(frame, {}));
  const auto before = AlignmentScore(dist, DefaultPitchModel(), *wrong, {}, 3.0);
  const auto refined = RefineHomographyToLines(dist, DefaultPitchModel(), *wrong, {});
  ASSERT_TRUE(before);
  ASSERT_TRUE(refined);
  const auto after = AlignmentScore(dist, DefaultPitchModel(), *refined, {}, 3.0);
  EXPECT_LT(*before, 0.3);
  EXPECT_GT(*after, 0.9);
  EXPECT_LT(MeanPx(*refined, CameraAt(0.3)), 1.5);  // Lines are drawn 2 px wide, anti-aliased.
}

TEST(PitchTracker, ResetAndInvalidInput) {
  PitchTracker tracker(DefaultPitchModel());
  const cv::Mat frame = RenderPitchView(MakePitchTexture(DefaultPitchModel()), DefaultPitchModel(),
                                        CameraAt(0), kSize);
  auto s = tracker.Track(frame);  // No anchor yet.
  ASSERT_TRUE(s);
  EXPECT_FALSE(s->homography);
  ASSERT_TRUE(tracker.Anchor(frame, CameraAt(0)));
  EXPECT_TRUE(tracker.HasCalibration());
  EXPECT_FALSE(tracker.Track(cv::Mat()));
  cv::Mat small(100, 100, CV_8UC3, cv::Scalar(0, 0, 0));
  const auto wrong_size = tracker.Track(small);
  ASSERT_FALSE(wrong_size);
  EXPECT_NE(wrong_size.error().message.find("frame size changed"), std::string::npos);
  tracker.Reset();
  EXPECT_FALSE(tracker.HasCalibration());
  EXPECT_TRUE(tracker.LastHomography());
  PitchTrackerOptions o;
  o.refine_gates_px = {0};
  EXPECT_NE(o.Validate().error().message.find("refine_gates_px"), std::string::npos);
  PitchTracker bad(DefaultPitchModel(), o);
  EXPECT_FALSE(bad.Anchor(frame, CameraAt(0)));
}

// Real clip: calibrate frame 72 of the DFL clip from the pitch-keypoints
// label 08fd33_4_8 (its image correlates 0.98 with that frame), track back
// to frame 51, which label 08fd33_4_3 shows (correlation 0.95), and compare
// with that label's keypoints.
TEST(PitchTracker, NominalRealClipAgainstSecondLabel) {
  const auto video = testing::RequireData("videos/dfl-bundesliga-08fd33_4/08fd33_4.mp4");
  const auto labels = testing::RequireData("pitch-keypoints/train/labels");
  std::filesystem::path anchor_label, check_label;
  for (const auto& e : std::filesystem::directory_iterator(labels)) {
    const auto name = e.path().filename().string();
    if (StartsWith(name, "08fd33_4_8_")) anchor_label = e.path();
    if (StartsWith(name, "08fd33_4_3_")) check_label = e.path();
  }
  ASSERT_FALSE(anchor_label.empty());
  ASSERT_FALSE(check_label.empty());
  FrameSourceOptions so;
  so.uri = video.string();
  auto source = FrameSource::Create(so);
  ASSERT_TRUE(source);
  std::vector<cv::Mat> frames;
  for (int i = 0; i <= 72; ++i) {
    auto f = (*source)->Next();
    ASSERT_TRUE(f && *f);
    frames.push_back((*f)->image);
  }
  const cv::Size size = frames[0].size();
  auto read = [&](const std::filesystem::path& p) {
    std::vector<Correspondence> pts;
    const auto text = ReadFileToString(p);
    EXPECT_TRUE(text);
    std::vector<double> v;
    for (const auto& t : Split(std::string(Trim(*text)), ' ')) {
      if (!t.empty()) v.push_back(*ParseDouble(t));
    }
    for (int k = 0; k < 32; ++k) {
      if (v[7 + 3 * k] <= 0) continue;
      pts.push_back({{v[5 + 3 * k] * size.width, v[6 + 3 * k] * size.height},
                     FindDataset32Keypoint(DefaultPitchModel(), k)->position_m,
                     ""});
    }
    return pts;
  };
  const auto anchor = EstimateHomography(read(anchor_label));
  ASSERT_TRUE(anchor) << anchor.error().ToString();
  PitchTracker tracker(DefaultPitchModel());
  ASSERT_TRUE(tracker.Anchor(frames[72], anchor->homography));
  PitchTrackState s;
  for (int i = 71; i >= 51; --i) {
    auto r = tracker.Track(frames[i]);
    ASSERT_TRUE(r);
    s = *r;
    EXPECT_TRUE(s.valid) << "frame " << i;
  }
  double sum = 0;
  const auto check = read(check_label);
  for (const auto& c : check)
    sum += cv::norm(*ProjectToImage(*s.homography, c.pitch_m) - c.image_px);
  // Measured 2.6 px (bench/RESULTS.md); labels themselves fit to ~1 px.
  EXPECT_LT(sum / check.size(), 4.0);
}

// A 1080p frame is worked at 960 px wide: the lines are found and the
// homography pulled onto them there, and the result is in full-frame px.
// An anchor 14 px off is pulled back onto the drawn markings, the camera
// is followed with line steps, and the alignment (a full-frame band) stays
// high.
TEST(PitchTracker, LinesOfALargeFrameAtTheWorkingScale) {
  const cv::Size big(1920, 1080);
  auto camera = [&](double t) {
    return BroadcastHomography({52.5, 68 + 40, -30}, {25 + 10 * t, 34}, 1800, big);
  };
  const cv::Mat texture = MakePitchTexture(DefaultPitchModel());
  const cv::Matx33d shift(1, 0, 10, 0, 1, 10, 0, 0, 1);
  const auto wrong = Homography::FromImageFromPitch(shift * camera(0).image_from_pitch);
  ASSERT_TRUE(wrong);
  PitchTracker tracker(DefaultPitchModel());
  auto s = tracker.Anchor(RenderPitchView(texture, DefaultPitchModel(), camera(0), big), *wrong);
  ASSERT_TRUE(s) << s.error().ToString();
  EXPECT_TRUE(s->refined);
  EXPECT_LT(MeanPx(*s->homography, camera(0), big), 3.0);
  for (int i = 1; i <= 4; ++i) {
    const double t = i / 4.0;
    s = tracker.Track(RenderPitchView(texture, DefaultPitchModel(), camera(t), big), {}, true);
    ASSERT_TRUE(s) << s.error().ToString();
    EXPECT_TRUE(s->valid) << i;
    EXPECT_GT(*s->alignment, 0.8) << i;
    EXPECT_LT(MeanPx(*s->homography, camera(t), big), 3.0) << i;
  }
}

}  // namespace
}  // namespace touchline
