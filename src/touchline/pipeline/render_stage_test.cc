#include "touchline/pipeline/render_stage.h"

#include <gtest/gtest.h>

#include "touchline/testing/test_data.h"
#include "touchline/video/frame_source.h"

namespace touchline {
namespace {

int CountFrames(const std::filesystem::path& path) {
  FrameSourceOptions o;
  o.uri = path.string();
  auto source = FrameSource::Create(o);
  EXPECT_TRUE(source) << path;
  if (!source) return -1;
  int n = 0;
  while (true) {
    auto f = (*source)->Next();
    if (!f || !*f) break;
    ++n;
  }
  return n;
}

TEST(RenderStage, NominalOneAnnotatedAndOneRadarFramePerFrame) {
  const auto dir = testing::TempDir();
  RenderStage stage(RenderStageOptions{}, DefaultPitchModel(), dir, 25);
  for (int f = 0; f < 5; ++f) {
    FrameWork w;
    w.frame.index = f;
    w.frame.time_ms = f * 40.0;
    w.frame.image = cv::Mat(180, 320, CV_8UC3, cv::Scalar(50, 140, 60));
    TrackingRow row;
    row.track_id = 1;
    row.time_ms = w.frame.time_ms;
    row.role = Role::kPlayer;
    row.team = "A";
    row.box = Box{100.0 + f, 50, 12, 30};
    row.foot_px = row.box.FootPoint();
    row.x_m = 50;
    row.y_m = 30;
    w.rows.push_back(row);
    ASSERT_TRUE(stage.Process(w));
  }
  ASSERT_TRUE(stage.Close());
  EXPECT_EQ(CountFrames(dir / "annotated.mp4"), 5);
  EXPECT_EQ(CountFrames(dir / "radar.mp4"), 5);
}

TEST(RenderStage, LookAlikeKitsAreDrawnInAContrastingPairAndBadOptionsAreNamed) {
  TeamModel model;
  model.team_lab = {LabColor{120, 120, 140}, LabColor{125, 122, 138}};  // Two grey-green kits.
  const RenderStyle style = StyleFor(model);
  EXPECT_GT(cv::norm(style.team_bgr[0] - style.team_bgr[1]), 120);
  EXPECT_EQ(TeamIndexFromLetter("B"), 1);
  EXPECT_EQ(TeamIndexFromLetter(""), std::nullopt);
  RenderStageOptions o;
  o.video_codec = "h264x";
  EXPECT_NE(o.Validate().error().message.find("video_codec"), std::string::npos);
  o = {};
  o.trail_ms = -1;
  EXPECT_NE(o.Validate().error().message.find("trail_ms"), std::string::npos);
}

}  // namespace
}  // namespace touchline
