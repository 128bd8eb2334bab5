#include "touchline/pipeline/cut_stage.h"

#include <gtest/gtest.h>

#include "touchline/calib/synthetic_pitch.h"

namespace touchline {
namespace {

TEST(CutStage, NominalOneCutWhereTheViewChanges) {
  const cv::Size size(320, 180);
  const cv::Mat texture = MakePitchTexture(DefaultPitchModel());
  // A wide view of the pitch panning slowly, then the crowd (a close-up
  // of the stands: grey-brown noise).
  cv::Mat crowd(size, CV_8UC3);
  cv::RNG(5).fill(crowd, cv::RNG::UNIFORM, cv::Scalar(40, 40, 60), cv::Scalar(140, 120, 160));
  CutStage stage(CutStageOptions{});
  std::vector<int> cuts;
  for (int f = 0; f < 24; ++f) {
    const Homography h = BroadcastHomography({52.5, 103, -25}, {40 + 0.2 * f, 30}, 350, size);
    FrameWork w;
    w.frame.index = f;
    w.frame.image = f < 12 ? RenderPitchView(texture, DefaultPitchModel(), h, size) : crowd.clone();
    ASSERT_TRUE(stage.Process(w));
    if (w.cut) cuts.push_back(f);
  }
  EXPECT_EQ(cuts, std::vector<int>{12});
  EXPECT_EQ(stage.cuts(), 1);
}

TEST(CutStage, InvalidInput) {
  CutStageOptions o;
  o.shot_cut.min_shot_frames = -1;
  EXPECT_FALSE(o.Validate());
  CutStage stage(CutStageOptions{});
  FrameWork empty;
  EXPECT_FALSE(stage.Process(empty));  // An empty frame is an error, not a cut.
}

}  // namespace
}  // namespace touchline
