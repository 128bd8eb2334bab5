#include "touchline/pose/pose_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "touchline/testing/test_data.h"

namespace touchline {
namespace {

struct LabelledPerson {
  Box box;
  double area = 0;
  std::array<std::array<double, 3>, kNumCocoKeypoints> keypoints{};
};

// The largest labelled people of one pose-coco-mini image (COCO 2017
// annotations, read directly so this test does not depend on io/).
std::vector<LabelledPerson> LabelledPeople(long long image_id, std::string* file_name) {
  const auto path = testing::RequireData("pose-coco-mini/person_keypoints.json");
  std::ifstream in(path);
  const auto j = nlohmann::json::parse(in);
  for (const auto& im : j["images"]) {
    if (im["id"].get<long long>() == image_id) *file_name = im["file_name"].get<std::string>();
  }
  std::vector<LabelledPerson> people;
  for (const auto& a : j["annotations"]) {
    if (a["image_id"].get<long long>() != image_id || a["iscrowd"].get<int>() != 0 ||
        a["num_keypoints"].get<int>() < 10) {
      continue;
    }
    LabelledPerson p;
    const auto& b = a["bbox"];
    p.box = {b[0].get<double>(), b[1].get<double>(), b[2].get<double>(), b[3].get<double>()};
    p.area = a["area"].get<double>();
    for (int k = 0; k < kNumCocoKeypoints; ++k) {
      for (int c = 0; c < 3; ++c) p.keypoints[k][c] = a["keypoints"][3 * k + c].get<double>();
    }
    people.push_back(p);
  }
  return people;
}

// COCO's object keypoint similarity of one pose against its label
// (cocodataset.org/#keypoints-eval; sigmas of the COCO-17 keypoints).
double Oks(const PoseKeypoints& pose, const LabelledPerson& gt) {
  static constexpr std::array<double, 17> kSigmas = {.26, .25, .25,  .35,  .35, .79, .79, .72, .72,
                                                     .62, .62, 1.07, 1.07, .87, .87, .89, .89};
  double sum = 0;
  int n = 0;
  for (int k = 0; k < kNumCocoKeypoints; ++k) {
    if (gt.keypoints[k][2] <= 0) continue;
    const double dx = pose.keypoints[k].x_px - gt.keypoints[k][0];
    const double dy = pose.keypoints[k].y_px - gt.keypoints[k][1];
    const double var = std::pow(2 * kSigmas[k] / 10, 2);
    sum += std::exp(-(dx * dx + dy * dy) / var / (gt.area + 1e-9) / 2);
    ++n;
  }
  return n > 0 ? sum / n : 0;
}

TEST(CropFromImage, MapsThePaddedBoxOntoTheInput) {
  // A 50x100 box padded 1.25 is 62.5x125: at 192x256 (aspect 0.75) it is
  // widened to 93.75x125, centred on the box centre.
  const Box box{100, 200, 50, 100};
  const cv::Matx23d m = CropFromImage(box, 1.25, {192, 256});
  auto apply = [&](double x, double y) {
    // Continuous -> index, map, index -> continuous.
    const double xi = x - 0.5, yi = y - 0.5;
    return cv::Point2d(m(0, 0) * xi + m(0, 1) * yi + m(0, 2) + 0.5,
                       m(1, 0) * xi + m(1, 1) * yi + m(1, 2) + 0.5);
  };
  const cv::Point2d centre = apply(125, 250);
  EXPECT_NEAR(centre.x, 96, 1e-9);
  EXPECT_NEAR(centre.y, 128, 1e-9);
  const cv::Point2d top = apply(125, 250 - 62.5);
  EXPECT_NEAR(top.y, 0, 1e-9);
  EXPECT_NEAR(m(0, 0), 256 / 125.0, 1e-12);
}

TEST(PoseOptions, InvalidInput) {
  PoseOptions o;
  o.input_width_px = 190;
  EXPECT_FALSE(o.Validate());
  o = {};
  o.box_padding = 0.5;
  EXPECT_FALSE(o.Validate());
  o = {};
  o.reliable_min_height_px = 10;  // Below min_box_height_px.
  EXPECT_FALSE(o.Validate());
  o = {};
  o.batch_size = 0;
  EXPECT_FALSE(o.Validate());
  o = {};
  o.model_path = "/nonexistent/pose.onnx";
  auto e = PoseEstimator::Create(o);
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().code, ErrorCode::kNotFound);
  EXPECT_NE(e.error().message.find("/nonexistent/pose.onnx"), std::string::npos);
}

TEST(PoseEstimator, NotAHeatmapModel) {
  // A detector is a readable ONNX model but not 17 heatmaps.
  PoseOptions o;
  o.model_path = testing::RequireModel("yolox-nano-coco/yolox_nano.onnx").string();
  auto e = PoseEstimator::Create(o);
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().code, ErrorCode::kUnsupported) << e.error().ToString();
}

class SharedPoseModel : public ::testing::Test {
 protected:
  void SetUp() override {
    testing::RequireModel("ultralight-simplepose/ultralight-nano-simplepose.onnx");
  }
};

TEST_F(SharedPoseModel, LabelledCocoPeopleWithTheirBoxes) {
  // Image 121181 of COCO val2017 (pose-coco-mini): nine people with at
  // least 10 labelled keypoints, three of them 470-510 px tall. The published AP of the model is
  // 0.518 on COCO val2017, so on large, mostly unoccluded people most
  // poses should score a high OKS.
  std::string file;
  const auto people = LabelledPeople(121181, &file);
  ASSERT_GE(people.size(), 3u);
  const cv::Mat image = cv::imread(testing::RequireData("pose-coco-mini/images/" + file).string());
  ASSERT_FALSE(image.empty());
  std::vector<Box> boxes;
  for (const auto& p : people) boxes.push_back(p.box);
  std::array<double, 2> all_mean{};
  for (bool flip : {false, true}) {
    PoseOptions o;
    o.flip_test = flip;
    auto estimator = PoseEstimator::Create(o);
    ASSERT_TRUE(estimator) << estimator.error().ToString();
    auto poses = (*estimator)->Estimate(image, boxes);
    ASSERT_TRUE(poses) << poses.error().ToString();
    ASSERT_EQ(poses->size(), people.size());
    double large_sum = 0, all_sum = 0;
    int large = 0;
    for (size_t i = 0; i < people.size(); ++i) {
      ASSERT_TRUE((*poses)[i].has_value());
      const PoseKeypoints& pose = *(*poses)[i];
      EXPECT_EQ(pose.reliable, people[i].box.h_px >= 100);
      const double oks = Oks(pose, people[i]);
      all_sum += oks;
      if (people[i].box.h_px >= 400) {
        large_sum += oks;
        ++large;
      }
    }
    ASSERT_EQ(large, 3);
    EXPECT_GT(large_sum / large, 0.8) << "flip " << flip;
    all_mean[flip] = all_sum / people.size();
  }
  // Averaging with the mirrored crop must not make the poses worse.
  EXPECT_GT(all_mean[1], all_mean[0] - 0.01);
}

TEST_F(SharedPoseModel, FusionOnGivesWrongHeatmapsInOpenCv46) {
  // The reason enable_fusion defaults to false (shared model's SOURCES.md):
  // with fusion the same person's pose is far worse.
  std::string file;
  const auto people = LabelledPeople(121181, &file);
  ASSERT_FALSE(people.empty());
  const cv::Mat image = cv::imread(testing::RequireData("pose-coco-mini/images/" + file).string());
  std::array<double, 2> oks{};
  for (int fused = 0; fused < 2; ++fused) {
    PoseOptions o;
    o.enable_fusion = fused == 1;
    auto estimator = PoseEstimator::Create(o);
    ASSERT_TRUE(estimator);
    auto poses = (*estimator)->Estimate(image, {people[0].box});
    ASSERT_TRUE(poses && (*poses)[0]);
    oks[fused] = Oks(*(*poses)[0], people[0]);
  }
  EXPECT_GT(oks[0], 0.7);
  EXPECT_LT(oks[1], oks[0] - 0.2);
}

TEST_F(SharedPoseModel, BatchesGiveTheSameKeypointsAsSingleCrops) {
  std::string file;
  const auto people = LabelledPeople(121181, &file);
  const cv::Mat image = cv::imread(testing::RequireData("pose-coco-mini/images/" + file).string());
  std::vector<Box> boxes;
  for (const auto& p : people) boxes.push_back(p.box);
  PoseOptions single_options;
  single_options.batch_size = 1;
  auto single = PoseEstimator::Create(single_options);
  auto batched = PoseEstimator::Create(PoseOptions{});
  ASSERT_TRUE(single && batched);
  auto a = (*single)->Estimate(image, boxes);
  auto b = (*batched)->Estimate(image, boxes);
  ASSERT_TRUE(a && b);
  for (size_t i = 0; i < boxes.size(); ++i) {
    for (int k = 0; k < kNumCocoKeypoints; ++k) {
      EXPECT_NEAR((*a)[i]->keypoints[k].x_px, (*b)[i]->keypoints[k].x_px, 1e-2);
      EXPECT_NEAR((*a)[i]->keypoints[k].y_px, (*b)[i]->keypoints[k].y_px, 1e-2);
    }
  }
  std::printf("passes: single %d, batched %d\n", (*single)->LastTiming().passes,
              (*batched)->LastTiming().passes);
}

TEST_F(SharedPoseModel, SmallEmptyAndOutsideBoxes) {
  const cv::Mat image(480, 640, CV_8UC3, cv::Scalar(40, 120, 40));
  auto estimator = PoseEstimator::Create(PoseOptions{});
  ASSERT_TRUE(estimator);
  // Too small, empty, outside the frame, and a 60 px person: estimated but
  // unreliable (below the chapter's ~100 px).
  auto poses =
      (*estimator)
          ->Estimate(image,
                     {{10, 10, 8, 16}, {10, 10, 0, 0}, {700, 10, 30, 60}, {100, 100, 30, 60}});
  ASSERT_TRUE(poses);
  ASSERT_EQ(poses->size(), 4u);
  EXPECT_FALSE((*poses)[0]);
  EXPECT_FALSE((*poses)[1]);
  EXPECT_FALSE((*poses)[2]);
  ASSERT_TRUE((*poses)[3]);
  EXPECT_FALSE((*poses)[3]->reliable);
  EXPECT_FALSE((*estimator)->Estimate(cv::Mat(), {{0, 0, 10, 10}}));
  cv::Mat gray(100, 100, CV_8UC1, cv::Scalar(0));
  EXPECT_FALSE((*estimator)->Estimate(gray, {{0, 0, 10, 50}}));
}

}  // namespace
}  // namespace touchline
