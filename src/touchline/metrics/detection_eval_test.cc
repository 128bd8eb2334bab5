#include "touchline/metrics/detection_eval.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "touchline/detect/detections_file.h"
#include "touchline/testing/test_data.h"
#include "touchline/util/file.h"
#include "touchline/util/json.h"
#include "touchline/util/strings.h"

namespace touchline {
namespace {

TEST(EvaluateDetectionOnDataset, RealYoloxOnTwoValidImages) {
  DetectionEvalOptions options;
  options.dataset_path = testing::RequireData("football-players-detection").string();
  options.detector.model_path = testing::RequireModel("yolox-nano-coco/yolox_nano.onnx").string();
  options.detector.input_width_px = 960;
  options.detector.input_height_px = 544;
  options.unstretch_size = cv::Size(1920, 1080);
  options.max_images = 2;
  auto report = EvaluateDetectionOnDataset(options);
  ASSERT_TRUE(report.has_value()) << report.error().ToString();
  EXPECT_EQ(report->images, 2);
  // A COCO model outputs person and ball: those are the evaluated classes.
  ASSERT_EQ(report->classes.size(), 2u);
  ASSERT_TRUE(report->classes.count("person"));
  ASSERT_TRUE(report->classes.count("ball"));
  EXPECT_GT(report->person.num_truth, 20);
  // SOURCES.md: recall 0.87 / precision 0.72 at 960x544; AP50 well above 0.5.
  EXPECT_GT(report->person.ap50, 0.6);
  EXPECT_LE(report->person.ap50, 1.0);
  EXPECT_LE(report->person.ap, report->person.ap50);
  EXPECT_DOUBLE_EQ(report->classes.at("person").ap50, report->person.ap50);
  EXPECT_GT(report->ms_per_image.forward_ms, 0);
  const OrderedJson j = report->ToJson();
  for (const char* key : {"images", "map50", "map", "classes", "person", "ball", "ms_per_image"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  for (const char* key : {"pre", "forward", "post"}) EXPECT_TRUE(j["ms_per_image"].contains(key));
  for (const char* key : {"ap50", "ap", "precision", "recall"}) {
    EXPECT_TRUE(j["classes"]["person"].contains(key));
  }
}

TEST(EvaluateDetectionOnDataset, InvalidInputMissingDatasetAndModel) {
  DetectionEvalOptions options;
  options.dataset_path = (testing::TempDir() / "none").string();
  options.detector.model_path = "x.onnx";
  auto report = EvaluateDetectionOnDataset(options);
  ASSERT_FALSE(report.has_value());
  EXPECT_EQ(report.error().code, ErrorCode::kNotFound);
  options.dataset_path = testing::RequireData("football-players-detection").string();
  options.split = "nosuchsplit";
  EXPECT_NE(EvaluateDetectionOnDataset(options).error().message.find("nosuchsplit"),
            std::string::npos);
}

TEST(DetectCommand, RealVideoToJsonlAndMot) {
  const auto dir = testing::TempDir();
  const auto clip = testing::RequireData("videos/dfl-bundesliga-08fd33_4/08fd33_4.mp4");
  const auto model = testing::RequireModel("yolox-nano-coco/yolox_nano.onnx");
  const auto out = dir / "detections.jsonl";
  const auto mot = dir / "det.txt";
  auto result = testing::RunTouchline(fmt::format(
      "detect --model {} --input {} --out {} --mot {} --size 640x384 --max-frames 3 --conf 0.3",
      model.string(), clip.string(), out.string(), mot.string()));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  auto frames = ReadDetectionsFile(out);
  ASSERT_TRUE(frames.has_value()) << frames.error().ToString();
  ASSERT_EQ(frames->size(), 3u);
  EXPECT_EQ((*frames)[2].frame, 2);
  EXPECT_NEAR((*frames)[2].time_ms, 80.0, 0.5);  // 25 fps clip, real PTS.
  EXPECT_EQ((*frames)[0].width_px, 848);
  EXPECT_GT((*frames)[0].detections.size(), 8u);  // A wide shot with ~20 players.
  // det.txt rows: frame,-1,left,top,w,h,score,-1,-1,-1 (the metrics module
  // cannot link io/, so the few fields checked are split here).
  auto text = ReadFileToString(mot);
  ASSERT_TRUE(text.has_value());
  size_t rows = 0;
  for (const auto& line : Split(*text, '\n')) {
    if (Trim(line).empty()) continue;
    const auto fields = Split(line, ',');
    ASSERT_EQ(fields.size(), 10u) << line;
    if (rows == 0) {
      EXPECT_EQ(fields[0], "1");  // MOTChallenge frames are 1-based.
    }
    EXPECT_EQ(fields[1], "-1");
    ++rows;
  }
  size_t total = 0;
  for (const auto& f : *frames) total += f.detections.size();
  EXPECT_EQ(rows, total);
}

TEST(DetectCommand, InvalidInputCorruptVideoMissingModelBadSize) {
  const auto dir = testing::TempDir();
  std::ofstream(dir / "broken.mp4") << std::string(2000, 'z');
  const auto model = testing::RequireModel("yolox-nano-coco/yolox_nano.onnx");
  auto corrupt =
      testing::RunTouchline(fmt::format("detect --model {} --input {} --out {}", model.string(),
                                        (dir / "broken.mp4").string(), (dir / "o.jsonl").string()));
  EXPECT_EQ(corrupt.exit_code, 1);
  EXPECT_NE(corrupt.err.find("broken.mp4"), std::string::npos) << corrupt.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "o.jsonl"));
  const auto clip = testing::RequireData("videos/dfl-bundesliga-08fd33_4/08fd33_4.mp4");
  auto missing = testing::RunTouchline(fmt::format("detect --model {} --input {} --out {}",
                                                   (dir / "nope.onnx").string(), clip.string(),
                                                   (dir / "o.jsonl").string()));
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("nope.onnx"), std::string::npos) << missing.err;
  auto size = testing::RunTouchline(
      fmt::format("detect --model {} --input x --out y --size 100x100", model.string()));
  EXPECT_EQ(size.exit_code, 2);
  EXPECT_NE(size.err.find("multiples of 32"), std::string::npos) << size.err;
}

TEST(EvalDetectionCommand, RealJsonKeys) {
  auto result = testing::RunTouchline(
      fmt::format("eval detection --model {} --dataset {} --split valid --json --size 640x384 "
                  "--unstretch 1920x1080 --max-images 1",
                  testing::RequireModel("yolox-nano-coco/yolox_nano.onnx").string(),
                  testing::RequireData("football-players-detection").string()));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  auto j = ParseJson(result.out);
  ASSERT_TRUE(j.has_value()) << result.out;
  EXPECT_EQ((*j)["images"], 1);
  EXPECT_TRUE((*j)["map50"].is_number());
  EXPECT_GE((*j)["person"]["ap50"].get<double>(), 0.0);
  EXPECT_LE((*j)["person"]["ap50"].get<double>(), 1.0);
  EXPECT_TRUE((*j)["ball"].contains("ap"));
  EXPECT_TRUE((*j)["ms_per_image"]["forward"].is_number());
}

}  // namespace
}  // namespace touchline
