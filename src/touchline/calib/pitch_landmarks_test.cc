#include "touchline/calib/pitch_landmarks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "touchline/calib/image_calibration.h"
#include "touchline/geometry/pitch_model.h"
#include "touchline/testing/test_data.h"

namespace touchline {
namespace {

// A pitch-keypoints valid image (not trained on): a high side view of the
// right penalty area (World Cup 2022 final broadcast, 10 labelled keypoints).
constexpr const char* kFrame = "worldcup2_980_jpg.rf.f9a4a42b24d9f292b133eb28a2272aeb";

struct LabelledPoint {
  int index;
  cv::Point2d px;  // 1920x1080.
};

// The YOLOv8-pose label: "0 cx cy w h" then 32 x "x y v" (normalised).
std::vector<LabelledPoint> ReadLabel(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<double> v;
  double x;
  while (in >> x) v.push_back(x);
  std::vector<LabelledPoint> out;
  EXPECT_EQ(v.size(), 5u + 3 * 32) << path;
  if (v.size() != 5 + 3 * 32) return out;
  for (int k = 0; k < 32; ++k) {
    if (v[5 + 3 * k + 2] > 0)
      out.push_back({k, cv::Point2d(v[5 + 3 * k] * 1920, v[5 + 3 * k + 1] * 1080)});
  }
  return out;
}

cv::Mat ReadFrame() {
  const auto dir = testing::RequireData("pitch-keypoints/valid/images");
  cv::Mat image = cv::imread((dir / (std::string(kFrame) + ".jpg")).string(), cv::IMREAD_COLOR);
  EXPECT_FALSE(image.empty());
  if (!image.empty()) cv::resize(image, image, cv::Size(960, 540), 0, 0, cv::INTER_AREA);
  return image;
}

TEST(PitchLandmarks, ShippedModelFindsTheLabelledKeypointsOfAnUnseenFrame) {
  const auto labels = ReadLabel(testing::RequireData("pitch-keypoints/valid/labels") /
                                (std::string(kFrame) + ".txt"));
  ASSERT_GE(labels.size(), 8u);
  auto model = PitchLandmarkModel::Load();
  ASSERT_TRUE(model.has_value()) << model.error().message;
  const cv::Mat image = ReadFrame();
  ASSERT_FALSE(image.empty());
  auto found = (*model)->Detect(image);
  ASSERT_TRUE(found.has_value()) << found.error().message;
  int near = 0, wrong = 0;
  for (const auto& l : *found) {
    const cv::Point2d px(l.image_px.x * 2, l.image_px.y * 2);  // 960 -> 1920.
    bool labelled = false;
    for (const auto& g : labels) {
      if (g.index != l.index) continue;
      labelled = true;
      if (cv::norm(px - g.px) <= 20)
        ++near;
      else
        ++wrong;
    }
    if (!labelled) ++wrong;
  }
  // Most labelled keypoints found within 20 px at 1080p (6 of the 10 on
  // this frame; the model's valid recall is 0.78), and fewer peaks wrong
  // or unlabelled than right: MAGSAC and the acceptance test handle those
  // (the next test).
  EXPECT_GE(near, 6) << "found " << found->size();
  EXPECT_LT(wrong, near);
}

TEST(PitchLandmarks, CalibratesTheUnseenFrameToItsLabels) {
  const auto labels = ReadLabel(testing::RequireData("pitch-keypoints/valid/labels") /
                                (std::string(kFrame) + ".txt"));
  const cv::Mat image = ReadFrame();
  ASSERT_FALSE(image.empty());
  ImageCalibrationOptions o;
  o.method = ImageCalibrationMethod::kModel;
  auto calibrator = ImageCalibrator::Create(o);
  ASSERT_TRUE(calibrator.has_value()) << calibrator.error().message;
  auto c = (*calibrator)->Calibrate(image, DefaultPitchModel());
  ASSERT_TRUE(c.has_value()) << c.error().message;
  EXPECT_EQ(c->source, ImageCalibrationMethod::kModel);
  double sum = 0;
  for (const auto& g : labels) {
    const auto kp = FindDataset32Keypoint(DefaultPitchModel(), g.index);
    ASSERT_TRUE(kp.has_value());
    const auto q = ProjectToImage(c->homography, kp->position_m);
    ASSERT_TRUE(q.has_value());
    sum += cv::norm(cv::Point2d(q->x * 2, q->y * 2) - g.px);
  }
  EXPECT_LE(sum / labels.size(), 20.0);  // The "correct" bound at 1920x1080.
  EXPECT_GT(c->quality, 0.0);
  EXPECT_LE(c->quality, 1.0);
}

TEST(PitchLandmarks, DecodesAGaussianPeakToSubCellPrecision) {
  const int h = 56, w = 96;
  const int sizes[] = {32, h, w};
  cv::Mat hm(3, sizes, CV_32F, cv::Scalar(0));
  const double cx = 40.3, cy = 20.7, sigma = 1.5;
  float* p = hm.ptr<float>(5);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      p[y * w + x] = static_cast<float>(
          0.9 * std::exp(-((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (2 * sigma * sigma)));
    }
  }
  const auto found = DecodeLandmarkHeatmaps(hm, cv::Size(1920, 1080), 4, 0.3);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].index, 5);
  EXPECT_NEAR(found[0].confidence, 0.9 * std::exp(-(0.3 * 0.3 + 0.3 * 0.3) / (2 * sigma * sigma)),
              1e-4);
  // Cell (40.3, 20.7) -> input px (40.3 + 0.5) * 4 - 0.5 -> frame px * 1920 / 384.
  EXPECT_NEAR(found[0].image_px.x, ((cx + 0.5) * 4 - 0.5) * 5.0, 0.05);
  EXPECT_NEAR(found[0].image_px.y, ((cy + 0.5) * 4 - 0.5) * 1080.0 / 224.0, 0.05);
  EXPECT_TRUE(DecodeLandmarkHeatmaps(hm, cv::Size(1920, 1080), 4, 0.95).empty());
}

TEST(PitchLandmarks, BadInputAndMissingModelAreClearErrors) {
  PitchLandmarkOptions o;
  o.model_path = "/nonexistent/pitch.onnx";
  auto missing = PitchLandmarkModel::Load(o);
  ASSERT_FALSE(missing.has_value());
  EXPECT_EQ(missing.error().code, ErrorCode::kNotFound);
  EXPECT_NE(missing.error().message.find("/nonexistent/pitch.onnx"), std::string::npos);
  o.model_path.clear();
  o.min_confidence = 1.5;
  EXPECT_FALSE(PitchLandmarkModel::Load(o).has_value());

  auto calibrator = ImageCalibrator::Create({});
  ASSERT_TRUE(calibrator.has_value()) << calibrator.error().message;
  auto empty = (*calibrator)->Calibrate(cv::Mat(), DefaultPitchModel());
  ASSERT_FALSE(empty.has_value());
  EXPECT_EQ(empty.error().code, ErrorCode::kInvalidArgument);
  // A frame with no pitch: refused by both methods, saying why.
  cv::Mat grey(270, 480, CV_8UC3, cv::Scalar(128, 128, 128));
  auto none = (*calibrator)->Calibrate(grey, DefaultPitchModel());
  ASSERT_FALSE(none.has_value());
  EXPECT_EQ(none.error().code, ErrorCode::kNotFound);
  EXPECT_NE(none.error().message.find("landmark"), std::string::npos) << none.error().message;

  EXPECT_FALSE(ImageCalibrationMethodFromString("magic").has_value());
  EXPECT_EQ(*ImageCalibrationMethodFromString("model"), ImageCalibrationMethod::kModel);
  ImageCalibrationOptions bad;
  bad.min_landmarks = 3;
  EXPECT_FALSE(bad.Validate().has_value());
}

}  // namespace
}  // namespace touchline
