#include "touchline/pose/heatmap.h"

#include <gtest/gtest.h>

#include <cmath>

#include "touchline/util/random.h"

namespace touchline {
namespace {

// A 64x48 heatmap with a Gaussian of the training sigma (2 cells) centred at
// a sub-cell position: what the model is trained to output.
cv::Mat Gaussian(double cx, double cy, double sigma = 2.0, double peak = 0.9) {
  cv::Mat m(64, 48, CV_32F);
  for (int y = 0; y < m.rows; ++y) {
    for (int x = 0; x < m.cols; ++x) {
      m.at<float>(y, x) = static_cast<float>(
          peak * std::exp(-((x - cx) * (x - cx) + (y - cy) * (y - cy)) / (2 * sigma * sigma)));
    }
  }
  return m;
}

TEST(DecodeHeatmap, Nominal) {
  const cv::Mat m = Gaussian(20.3, 31.7);
  const auto argmax = DecodeHeatmap(m, HeatmapDecoding::kArgmax);
  ASSERT_TRUE(argmax);
  EXPECT_EQ(argmax->x, 20);
  EXPECT_EQ(argmax->y, 32);
  EXPECT_NEAR(argmax->score, 0.9 * std::exp(-(0.09 + 0.09) / 8), 1e-5);
  const auto quarter = DecodeHeatmap(m, HeatmapDecoding::kQuarterOffset);
  EXPECT_DOUBLE_EQ(quarter->x, 20.25);
  EXPECT_DOUBLE_EQ(quarter->y, 31.75);
  const auto dark = DecodeHeatmap(m, HeatmapDecoding::kDark);
  EXPECT_NEAR(dark->x, 20.3, 0.05);
  EXPECT_NEAR(dark->y, 31.7, 0.05);
}

TEST(DecodeHeatmap, RandomSubCellPositionsWithNoise) {
  // DARK's error must stay well below the quarter-offset rule's on average.
  Rng& rng = GlobalRng();
  std::uniform_real_distribution<double> ux(5, 43), uy(5, 59);
  cv::RNG cv_rng(static_cast<uint64_t>(rng()));
  double dark_err = 0, quarter_err = 0;
  const int n = 200;
  for (int i = 0; i < n; ++i) {
    const double cx = ux(rng), cy = uy(rng);
    cv::Mat m = Gaussian(cx, cy);
    cv::Mat noise(m.size(), CV_32F);
    cv_rng.fill(noise, cv::RNG::NORMAL, 0, 0.01);
    m += noise;
    const auto d = DecodeHeatmap(m, HeatmapDecoding::kDark);
    const auto q = DecodeHeatmap(m, HeatmapDecoding::kQuarterOffset);
    ASSERT_TRUE(d && q);
    dark_err += std::hypot(d->x - cx, d->y - cy);
    quarter_err += std::hypot(q->x - cx, q->y - cy);
  }
  EXPECT_LT(dark_err / n, 0.1);
  EXPECT_LT(dark_err, 0.6 * quarter_err);
}

TEST(DecodeHeatmap, Degenerate) {
  EXPECT_FALSE(DecodeHeatmap(cv::Mat(), HeatmapDecoding::kDark));
  cv::Mat nan_map = Gaussian(10, 10);
  nan_map.at<float>(3, 3) = NAN;
  EXPECT_FALSE(DecodeHeatmap(nan_map, HeatmapDecoding::kDark));
  EXPECT_FALSE(DecodeHeatmap(cv::Mat(8, 8, CV_8U, cv::Scalar(1)), HeatmapDecoding::kArgmax));
  // A flat map: the argmax (first cell) and no refinement.
  const cv::Mat flat(64, 48, CV_32F, cv::Scalar(0.0f));
  const auto d = DecodeHeatmap(flat, HeatmapDecoding::kDark);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->score, 0);
  // A peak on the border keeps its integer position.
  const auto edge = DecodeHeatmap(Gaussian(0, 30), HeatmapDecoding::kDark);
  EXPECT_EQ(edge->x, 0);
}

TEST(HeatmapDecoding, StringRoundTrip) {
  for (auto d :
       {HeatmapDecoding::kArgmax, HeatmapDecoding::kQuarterOffset, HeatmapDecoding::kDark}) {
    auto back = HeatmapDecodingFromString(ToString(d));
    ASSERT_TRUE(back);
    EXPECT_EQ(*back, d);
  }
  EXPECT_FALSE(HeatmapDecodingFromString("soft-argmax"));
}

}  // namespace
}  // namespace touchline
