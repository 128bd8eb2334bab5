// The calibration dataset readers on hand-made files (values by
// construction, bad input named) and on the real World Cup 2014 ground truth
// (16.jpg: the markings fall where the frame shows them).
#include "touchline/io/calibration_labels.h"

#include <gtest/gtest.h>

#include <string>
#include <tuple>
#include <vector>

#include "touchline/geometry/camera.h"
#include "touchline/geometry/homography.h"
#include "touchline/geometry/pitch_model.h"
#include "touchline/testing/test_data.h"
#include "touchline/util/file.h"

namespace touchline {
namespace {

std::string LabelLine(const std::vector<std::tuple<int, double, double>>& visible) {
  std::vector<double> v(101, 0.0);
  v[1] = v[2] = 0.5;
  v[3] = v[4] = 1;
  for (const auto& [k, x, y] : visible) {
    v[5 + 3 * k] = x;
    v[6 + 3 * k] = y;
    v[7 + 3 * k] = 2;
  }
  std::string s;
  for (double d : v) s += std::to_string(d) + " ";
  return s + "\n";
}

TEST(KeypointLabel, NominalUndoesTheStretch) {
  auto l = ParseKeypointLabel(LabelLine({{8, 0.25, 0.5}, {13, 0.5, 0.1}}), "dir/img_01.txt",
                              {1920, 1080});
  ASSERT_TRUE(l) << l.error().ToString();
  EXPECT_EQ(l->image_name, "img_01");
  ASSERT_EQ(l->points.size(), 2u);
  EXPECT_EQ(l->points[0].image_px, cv::Point2d(480, 540));
  EXPECT_EQ(l->points[0].pitch_m, cv::Point2d(11, 34));  // Index 8: left penalty spot.
  EXPECT_EQ(l->points[1].name, "halfway_far");
}

TEST(KeypointLabel, InvalidInput) {
  EXPECT_FALSE(ParseKeypointLabel("", "a.txt", {1920, 1080}));
  auto r = ParseKeypointLabel("0 0.5 0.5 1 1 0.1 0.2 2\n", "a.txt", {1920, 1080});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("a.txt:1: expected 101 values"), std::string::npos);
  std::string bad = LabelLine({{3, 0.2, 0.2}});
  bad.replace(0, 1, "x");
  r = ParseKeypointLabel(bad, "a.txt", {1920, 1080});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("not a number"), std::string::npos);
  r = ParseKeypointLabel(LabelLine({{3, 1.5, 0.2}}), "a.txt", {1920, 1080});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("outside 0..1"), std::string::npos);
  r = ParseKeypointLabel(LabelLine({}) + LabelLine({}), "a.txt", {1920, 1080});
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("a.txt:2: more than one"), std::string::npos);
}

TEST(WorldCupTemplate, GroundTruthOf16jpgPutsMarkingsOnTheImage) {
  auto path =
      testing::RequireData("worldcup2014-homographies/UoT_soccer/train_val_homographies.csv");
  auto gts = ReadWorldCupHomographies(path);
  ASSERT_TRUE(gts) << gts.error().ToString();
  EXPECT_EQ(gts->size(), 209u);
  const auto it = std::find_if(gts->begin(), gts->end(),
                               [](const auto& g) { return g.image_name == "16.jpg"; });
  ASSERT_NE(it, gts->end());
  auto h =
      Homography::FromImageFromPitch(it->image_from_template * PitchFromWorldCupTemplate().inv());
  ASSERT_TRUE(h);
  // 16.jpg shows the right penalty area; pixel positions read off the
  // frame by hand (goal-area near corner, penalty-area near corner on the
  // right edge), within a few pixels.
  auto ga =
      ProjectToImage(*h, *FindKeypoint(DefaultPitchModel(), "right_goal_area_near_corner")
                              .transform([](const PitchKeypoint& k) { return k.position_m; }));
  auto pa = ProjectToImage(*h, {88.5, 54.16});
  ASSERT_TRUE(ga && pa);
  EXPECT_NEAR(ga->x, 1148, 6);
  EXPECT_NEAR(ga->y, 416, 6);
  EXPECT_NEAR(pa->x, 986, 6);
  EXPECT_NEAR(pa->y, 533, 6);
  auto cam = CameraFromHomography(*h, {1280, 720});
  ASSERT_TRUE(cam) << cam.error().ToString();
  EXPECT_GT(-cam->Position()[2], 5);  // A stand camera, metres above the pitch,
  EXPECT_GT(cam->Position()[1], 68);  // on the near side.
}

TEST(WorldCupTemplate, InvalidCsv) {
  const auto dir = testing::TempDir();
  ASSERT_TRUE(WriteFileAtomic(dir / "a.csv", "image_name,h11\n1.jpg,2\n"));
  auto r = ReadWorldCupHomographies(dir / "a.csv");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("h12"), std::string::npos);
  ASSERT_TRUE(WriteFileAtomic(
      dir / "b.csv", "image_name,h11,h12,h13,h21,h22,h23,h31,h32,h33\n1.jpg,1,0,0,0,1,0,0,0,x\n"));
  r = ReadWorldCupHomographies(dir / "b.csv");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("b.csv:2"), std::string::npos);
}

TEST(ReadCvatPoints, InvalidInput) {
  const auto dir = testing::TempDir();
  ASSERT_TRUE(WriteFileAtomic(dir / "a_keypoints.xml", "<annotations><image width='10'"));
  auto r = ReadCvatPoints(dir / "a_keypoints.xml");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("malformed XML"), std::string::npos);
  ASSERT_TRUE(WriteFileAtomic(
      dir / "b_keypoints.xml",
      "<annotations><image width='10' height='10'><points label='goal' points='1,2'/>"
      "</image></annotations>"));
  r = ReadCvatPoints(dir / "b_keypoints.xml");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("label 'goal'"), std::string::npos);
  ASSERT_TRUE(WriteFileAtomic(
      dir / "c_keypoints.xml",
      "<annotations><image width='10' height='10'><points label='(1,2)' points='1,2;3,4'/>"
      "</image></annotations>"));
  r = ReadCvatPoints(dir / "c_keypoints.xml");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("not one pixel"), std::string::npos);
}

}  // namespace
}  // namespace touchline
