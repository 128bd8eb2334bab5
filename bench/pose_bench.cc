// Cost of the pose estimator per person (crop, forward, decode) on a real
// COCO person, with and without the flip test, and of heatmap decoding.
// Run: build/bench/pose_bench (data and model from ../shared).
#include <benchmark/benchmark.h>

#include <opencv2/imgcodecs.hpp>

#include "touchline/pose/heatmap.h"
#include "touchline/pose/pose_estimator.h"
#include "touchline/util/paths.h"

namespace touchline {
namespace {

void BM_PoseEstimatePerson(benchmark::State& state) {
  const cv::Mat image = cv::imread(DataPath("pose-coco-mini/images/000000000785.jpg").string());
  if (image.empty()) {
    state.SkipWithError("pose-coco-mini/images/000000000785.jpg not found");
    return;
  }
  PoseOptions o;
  o.flip_test = state.range(0) != 0;
  auto estimator = PoseEstimator::Create(o);
  if (!estimator) {
    state.SkipWithError(estimator.error().ToString().c_str());
    return;
  }
  const std::vector<Box> boxes = {{280.79, 44.73, 218.7, 346.68}};
  for (auto _ : state) {
    auto poses = (*estimator)->Estimate(image, boxes);
    benchmark::DoNotOptimize(poses);
  }
  state.SetLabel(o.flip_test ? "flip" : "single");
}
BENCHMARK(BM_PoseEstimatePerson)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_DecodeHeatmap(benchmark::State& state) {
  cv::Mat m(64, 48, CV_32F);
  cv::randu(m, 0, 0.1);
  m.at<float>(30, 20) = 0.9f;
  const auto decoding = static_cast<HeatmapDecoding>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(DecodeHeatmap(m, decoding));
  state.SetLabel(std::string(ToString(decoding)));
}
BENCHMARK(BM_DecodeHeatmap)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace touchline

BENCHMARK_MAIN();
