#include "touchline/detect/yolo_decode.h"

#include <cmath>

#include <gtest/gtest.h>

namespace touchline {
namespace {

// A 64x32 input: strides 8/16/32 give 8x4 + 4x2 + 2x1 = 42 grid cells.
const cv::Size kInput(64, 32);
constexpr int kCells = 42;

DecodeParams Params(ModelLayout layout) {
  DecodeParams p;
  p.layout = layout;
  p.input_size_px = kInput;
  p.class_roles = {Role::kPerson, Role::kBall, Role::kUnknown};  // Class 2 is ignored.
  p.class_min_score = {0.25f, 0.25f, 0.25f};
  return p;
}

cv::Mat Tensor3(int a, int b) {
  const int dims[] = {1, a, b};
  return cv::Mat(3, dims, CV_32F, cv::Scalar(0));
}

TEST(DetectLayout, NominalEachLayoutFromShape) {
  const std::vector<int> strides = {8, 16, 32};
  auto yolox = DetectLayout({Tensor3(kCells, 85)}, kInput, strides, ModelLayout::kAuto, false);
  ASSERT_TRUE(yolox.has_value()) << yolox.error().ToString();
  EXPECT_EQ(yolox->layout, ModelLayout::kYolox);
  EXPECT_EQ(yolox->num_classes, 80);
  auto v5 = DetectLayout({Tensor3(3 * kCells, 9)}, kInput, strides, ModelLayout::kAuto, false);
  ASSERT_TRUE(v5.has_value());
  EXPECT_EQ(v5->layout, ModelLayout::kYoloV5);
  EXPECT_EQ(v5->num_classes, 4);
  auto v8 = DetectLayout({Tensor3(8, kCells)}, kInput, strides, ModelLayout::kAuto, false);
  ASSERT_TRUE(v8.has_value());
  EXPECT_EQ(v8->layout, ModelLayout::kYoloV8);
  EXPECT_EQ(v8->num_classes, 4);
  auto darknet = DetectLayout({cv::Mat(24, 85, CV_32F), cv::Mat(96, 85, CV_32F)}, kInput, strides,
                              ModelLayout::kAuto, true);
  ASSERT_TRUE(darknet.has_value());
  EXPECT_EQ(darknet->layout, ModelLayout::kDarknet);
  EXPECT_EQ(darknet->num_classes, 80);
  // A decoded YOLOX export has YOLOX's row count but pixel boxes: the card says so.
  auto card_v5 = DetectLayout({Tensor3(kCells, 85)}, kInput, strides, ModelLayout::kYoloV5, false);
  ASSERT_TRUE(card_v5.has_value());
  EXPECT_EQ(card_v5->layout, ModelLayout::kYoloV5);
}

TEST(DetectLayout, InvalidInputShapesMatchingNothing) {
  const std::vector<int> strides = {8, 16, 32};
  auto odd = DetectLayout({Tensor3(100, 7)}, kInput, strides, ModelLayout::kAuto, false);
  ASSERT_FALSE(odd.has_value());
  EXPECT_EQ(odd.error().code, ErrorCode::kUnsupported);
  EXPECT_NE(odd.error().message.find("matches no known layout"), std::string::npos);
  EXPECT_NE(odd.error().message.find("[1,100,7]"), std::string::npos);
  const int dims4[] = {1, 17, 64, 48};
  auto heatmap = DetectLayout({cv::Mat(4, dims4, CV_32F)}, kInput, strides, ModelLayout::kAuto,
                              false);
  ASSERT_FALSE(heatmap.has_value());
  auto two = DetectLayout({Tensor3(kCells, 85), Tensor3(kCells, 85)}, kInput, strides,
                          ModelLayout::kAuto, false);
  ASSERT_FALSE(two.has_value());
  auto wrong_card = DetectLayout({Tensor3(8, kCells)}, kInput, strides, ModelLayout::kYolox, false);
  ASSERT_FALSE(wrong_card.has_value());
  EXPECT_NE(wrong_card.error().message.find("yolox"), std::string::npos);
  EXPECT_FALSE(DetectLayout({}, kInput, strides, ModelLayout::kAuto, false).has_value());
}

TEST(DecodeYolox, NominalGridAndStride) {
  cv::Mat out = Tensor3(kCells, 8);
  // Stride 16 level starts after the 32 stride-8 cells; cell (gx=1, gy=1) is row 32 + 1*4 + 1.
  float* r = out.ptr<float>(0, 37);
  r[0] = 0.5f;
  r[1] = 0.25f;
  r[2] = std::log(2.0f);
  r[3] = std::log(3.0f);
  r[4] = 0.8f;
  r[5] = 0.1f;
  r[6] = 0.9f;
  r[7] = 0.95f;  // Ignored class: must not win.
  auto dets = DecodeYoloOutputs({out}, Params(ModelLayout::kYolox));
  ASSERT_TRUE(dets.has_value()) << dets.error().ToString();
  ASSERT_EQ(dets->size(), 1u);
  const Detection& d = (*dets)[0];
  // cx = (0.5 + 1) * 16 = 24, cy = (0.25 + 1) * 16 = 20, w = 2 * 16, h = 3 * 16.
  EXPECT_NEAR(d.box.x_px, 24 - 16, 1e-4);
  EXPECT_NEAR(d.box.y_px, 20 - 24, 1e-4);
  EXPECT_NEAR(d.box.w_px, 32, 1e-4);
  EXPECT_NEAR(d.box.h_px, 48, 1e-4);
  EXPECT_NEAR(d.score, 0.72, 1e-6);
  EXPECT_EQ(d.class_id, 1);
  EXPECT_EQ(d.role, Role::kBall);
}

TEST(DecodeYolox, InvalidInputRowCountOrClassCount) {
  EXPECT_FALSE(DecodeYoloOutputs({Tensor3(kCells + 1, 8)}, Params(ModelLayout::kYolox)).has_value());
  auto classes = DecodeYoloOutputs({Tensor3(kCells, 9)}, Params(ModelLayout::kYolox));
  ASSERT_FALSE(classes.has_value());
  EXPECT_NE(classes.error().message.find("4 classes"), std::string::npos);
}

TEST(DecodeYoloV5, NominalPixelBoxesTimesObjectness) {
  cv::Mat out = Tensor3(3 * kCells, 8);
  float* r = out.ptr<float>(0, 5);
  const float row[] = {30, 16, 10, 20, 0.5f, 0.9f, 0.2f, 0};
  std::copy(row, row + 8, r);
  float* low = out.ptr<float>(0, 6);  // 0.4 x 0.5 = 0.2 < 0.25: dropped.
  const float low_row[] = {10, 10, 4, 4, 0.4f, 0.5f, 0, 0};
  std::copy(low_row, low_row + 8, low);
  auto dets = DecodeYoloOutputs({out}, Params(ModelLayout::kYoloV5));
  ASSERT_TRUE(dets.has_value()) << dets.error().ToString();
  ASSERT_EQ(dets->size(), 1u);
  EXPECT_NEAR((*dets)[0].box.x_px, 25, 1e-5);
  EXPECT_NEAR((*dets)[0].box.y_px, 6, 1e-5);
  EXPECT_NEAR((*dets)[0].box.w_px, 10, 1e-5);
  EXPECT_NEAR((*dets)[0].score, 0.45, 1e-6);
  EXPECT_EQ((*dets)[0].role, Role::kPerson);
}

TEST(DecodeYoloV8, NominalTransposedNoObjectness) {
  cv::Mat out = Tensor3(4 + 3, kCells);
  const int i = 17;  // Anchor column.
  const float column[] = {40, 12, 8, 6, 0.05f, 0.6f, 0.1f};
  for (int j = 0; j < 7; ++j) out.ptr<float>(0, j)[i] = column[j];
  auto dets = DecodeYoloOutputs({out}, Params(ModelLayout::kYoloV8));
  ASSERT_TRUE(dets.has_value()) << dets.error().ToString();
  ASSERT_EQ(dets->size(), 1u);
  EXPECT_NEAR((*dets)[0].box.x_px, 36, 1e-5);
  EXPECT_NEAR((*dets)[0].box.y_px, 9, 1e-5);
  EXPECT_NEAR((*dets)[0].box.h_px, 6, 1e-5);
  EXPECT_NEAR((*dets)[0].score, 0.6, 1e-6);
  EXPECT_EQ((*dets)[0].class_id, 1);
}

TEST(DecodeDarknet, NominalNormalisedBoxesSeveralLayers) {
  cv::Mat a(6, 8, CV_32F, cv::Scalar(0));
  cv::Mat b(24, 8, CV_32F, cv::Scalar(0));
  const float ra[] = {0.5f, 0.5f, 0.25f, 0.5f, 0.9f, 0.81f, 0, 0};
  std::copy(ra, ra + 8, a.ptr<float>(2));
  const float rb[] = {0.1f, 0.2f, 0.05f, 0.1f, 0.7f, 0, 0.63f, 0};
  std::copy(rb, rb + 8, b.ptr<float>(20));
  auto dets = DecodeYoloOutputs({a, b}, Params(ModelLayout::kDarknet));
  ASSERT_TRUE(dets.has_value()) << dets.error().ToString();
  ASSERT_EQ(dets->size(), 2u);
  // Box 1: cx 32, cy 16, w 16, h 16 on the 64x32 input; score is the class
  // score as given (already multiplied by objectness).
  EXPECT_NEAR((*dets)[0].box.x_px, 24, 1e-4);
  EXPECT_NEAR((*dets)[0].box.y_px, 8, 1e-4);
  EXPECT_NEAR((*dets)[0].score, 0.81, 1e-6);
  EXPECT_EQ((*dets)[1].role, Role::kBall);
  EXPECT_NEAR((*dets)[1].box.w_px, 3.2, 1e-4);
  EXPECT_NEAR((*dets)[1].score, 0.63, 1e-6);
}

TEST(DecodeYoloOutputs, NominalPerClassThresholds) {
  cv::Mat out = Tensor3(3 * kCells, 8);
  const float person[] = {10, 10, 4, 8, 1.0f, 0.3f, 0, 0};
  const float ball[] = {30, 10, 2, 2, 1.0f, 0, 0.12f, 0};
  std::copy(person, person + 8, out.ptr<float>(0, 0));
  std::copy(ball, ball + 8, out.ptr<float>(0, 1));
  DecodeParams params = Params(ModelLayout::kYoloV5);
  auto strict = DecodeYoloOutputs({out}, params);
  ASSERT_TRUE(strict.has_value());
  EXPECT_EQ(strict->size(), 1u);  // The ball's 0.12 misses 0.25.
  params.class_min_score[1] = 0.1f;
  auto lenient = DecodeYoloOutputs({out}, params);
  ASSERT_TRUE(lenient.has_value());
  EXPECT_EQ(lenient->size(), 2u);
}

TEST(DecodeYoloOutputs, DegenerateNonFiniteAndZeroSizedBoxesDropped) {
  cv::Mat out = Tensor3(3 * kCells, 8);
  const float nan_row[] = {NAN, 10, 4, 8, 1.0f, 0.9f, 0, 0};
  const float zero_row[] = {10, 10, 0, 8, 1.0f, 0.9f, 0, 0};
  std::copy(nan_row, nan_row + 8, out.ptr<float>(0, 0));
  std::copy(zero_row, zero_row + 8, out.ptr<float>(0, 1));
  auto dets = DecodeYoloOutputs({out}, Params(ModelLayout::kYoloV5));
  ASSERT_TRUE(dets.has_value());
  EXPECT_TRUE(dets->empty());
}

// A ball head's 1 x 5 x H x W output (stride 8 on the 64x32 input: 4 x 8
// cells): two balls, each a local maximum of the centre score; a
// neighbouring cell with a lower score, a maximum under the minimum score,
// and a tie (two equal neighbours: the first in raster order is kept) give
// what CenterNet's 3x3 peak extraction gives.
TEST(DecodeBallHead, NominalPeaksBoxesAndThreshold) {
  const int dims[] = {1, 5, 4, 8};
  cv::Mat out(4, dims, CV_32F, cv::Scalar(0));
  auto set = [&](int c, int y, int x, float v) { out.ptr<float>()[(c * 4 + y) * 8 + x] = v; };
  // Ball 1 at cell (x 2, y 1), offsets (0.25, 0.5), 12 x 8 px (log(1.5), log(1)).
  set(0, 1, 2, 0.9f);
  set(1, 1, 2, 0.25f);
  set(2, 1, 2, 0.5f);
  set(3, 1, 2, std::log(1.5f));
  set(4, 1, 2, 0.0f);
  set(0, 1, 3, 0.6f);  // Its neighbour: not a peak.
  set(0, 3, 6, 0.1f);  // A peak below the minimum score.
  set(0, 0, 6, 0.5f);  // A tie: (6, 0) is kept, (7, 0) is not.
  set(0, 0, 7, 0.5f);
  auto balls = DecodeBallHead(out, 8, kInput, 0, 0.25f);
  ASSERT_TRUE(balls.has_value()) << balls.error().ToString();
  ASSERT_EQ(balls->size(), 2u);
  const Detection& a = (*balls)[0];  // Raster order: (6, 0) first.
  const Detection& b = (*balls)[1];
  EXPECT_FLOAT_EQ(a.score, 0.5f);
  EXPECT_NEAR(a.box.x_px + a.box.w_px / 2, 6 * 8, 1e-4);
  EXPECT_NEAR(a.box.w_px, 8, 1e-4);  // exp(0) cells.
  EXPECT_FLOAT_EQ(b.score, 0.9f);
  EXPECT_EQ(b.role, Role::kBall);
  EXPECT_EQ(b.class_id, 0);
  EXPECT_NEAR(b.box.x_px + b.box.w_px / 2, (2 + 0.25) * 8, 1e-4);
  EXPECT_NEAR(b.box.y_px + b.box.h_px / 2, (1 + 0.5) * 8, 1e-4);
  EXPECT_NEAR(b.box.w_px, 12, 1e-4);
  EXPECT_NEAR(b.box.h_px, 8, 1e-4);
  EXPECT_TRUE(IsBallHeadOutput(out, 8, kInput));
  EXPECT_FALSE(IsBallHeadOutput(out, 16, kInput));
}

TEST(DecodeBallHead, InvalidShapeIsNamed) {
  const int dims[] = {1, 5, 2, 4};
  cv::Mat out(4, dims, CV_32F, cv::Scalar(0));
  auto r = DecodeBallHead(out, 8, kInput, 0, 0.25f);
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("[1,5,4,8]"), std::string::npos) << r.error().message;
  EXPECT_FALSE(DecodeBallHead(Tensor3(kCells, 9), 8, kInput, 0, 0.25f).has_value());
}

}  // namespace
}  // namespace touchline
