#include "touchline/detect/detector.h"

#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "touchline/detect/yolo_dataset.h"
#include "touchline/testing/test_data.h"

namespace touchline {
namespace {

namespace fs = std::filesystem;

// A valid-split frame un-stretched to 1920x1080 (SOURCES.md) with its
// person labels (goalkeeper, player, referee) and ball labels in pixels.
struct LabelledFrame {
  cv::Mat image;
  std::vector<Box> persons;
  std::vector<Box> balls;
};

LabelledFrame LoadValidFrame(int index) {
  LabelledFrame out;
  auto dataset = OpenYoloDataset(testing::RequireData("football-players-detection"));
  EXPECT_TRUE(dataset.has_value());
  if (!dataset) return out;
  auto samples = dataset->Samples("valid");
  EXPECT_TRUE(samples.has_value());
  if (!samples) return out;
  const YoloSample& s = (*samples)[index];
  cv::resize(cv::imread(s.image_path.string()), out.image, cv::Size(1920, 1080), 0, 0,
             cv::INTER_LINEAR);
  auto labels = ReadYoloLabels(s.label_path, 4, false);
  EXPECT_TRUE(labels.has_value());
  for (const auto& l : *labels) {
    (l.class_id == 0 ? out.balls : out.persons).push_back(l.ToBox(out.image.size()));
  }
  return out;
}

// Fraction of ground-truth boxes matched one-to-one (greedy by score) at IoU >= 0.5.
double Recall(const std::vector<Detection>& dets, const std::vector<Box>& truth) {
  std::vector<bool> used(truth.size(), false);
  int hits = 0;
  for (const auto& d : dets) {
    int best = -1;
    double best_iou = 0.5;
    for (size_t g = 0; g < truth.size(); ++g) {
      const double iou = IoU(d.box, truth[g]);
      if (!used[g] && iou >= best_iou) {
        best = static_cast<int>(g);
        best_iou = iou;
      }
    }
    if (best >= 0) {
      used[best] = true;
      ++hits;
    }
  }
  return truth.empty() ? 1.0 : static_cast<double>(hits) / truth.size();
}

std::vector<Detection> OnlyRole(const std::vector<Detection>& dets, Role role) {
  std::vector<Detection> out;
  for (const auto& d : dets) {
    if (d.role == role) out.push_back(d);
  }
  return out;
}

TEST(Detector, RealYoloxNanoFindsPlayers) {
  DetectorOptions options;
  options.model_path = testing::RequireModel("yolox-nano-coco/yolox_nano.onnx").string();
  options.input_width_px = 960;
  options.input_height_px = 544;
  options.confidence_threshold = 0.3f;
  auto detector = Detector::Create(options);
  ASSERT_TRUE(detector.has_value()) << detector.error().ToString();
  EXPECT_EQ((*detector)->Layout(), ModelLayout::kYolox);
  EXPECT_EQ((*detector)->Card().NumClasses(), 80);
  const LabelledFrame frame = LoadValidFrame(0);
  ASSERT_FALSE(frame.image.empty());
  ASSERT_GT(frame.persons.size(), 10u);
  auto dets = (*detector)->Detect(frame.image);
  ASSERT_TRUE(dets.has_value()) << dets.error().ToString();
  const auto persons = OnlyRole(*dets, Role::kPerson);
  // SOURCES.md measured recall 0.87 at 960x544 on the test split; one frame
  // varies, 0.7 still catches broken decoding or letterbox mapping.
  EXPECT_GE(Recall(persons, frame.persons), 0.7) << persons.size() << " person detections";
  for (const auto& d : *dets) {
    EXPECT_GE(d.box.x_px, 0);
    EXPECT_LE(d.box.Right(), 1920);
    EXPECT_GE(d.score, 0.3f);
  }
  const DetectorTiming& t = (*detector)->LastTiming();
  EXPECT_EQ(t.passes, 1);
  EXPECT_GT(t.forward_ms, 0);
}

TEST(Detector, RealYoloFastestXlDarknetFindsPlayers) {
  DetectorOptions options;
  options.model_path =
      testing::RequireModel("yolo-fastest-1.1-coco/yolo-fastest-1.1-xl.weights").string();
  options.input_width_px = 960;
  options.input_height_px = 544;
  options.confidence_threshold = 0.2f;
  auto detector = Detector::Create(options);
  ASSERT_TRUE(detector.has_value()) << detector.error().ToString();
  EXPECT_EQ((*detector)->Layout(), ModelLayout::kDarknet);
  const LabelledFrame frame = LoadValidFrame(1);
  auto dets = (*detector)->Detect(frame.image);
  ASSERT_TRUE(dets.has_value()) << dets.error().ToString();
  // SOURCES.md: recall 0.78 at 960x544 on the test split.
  EXPECT_GE(Recall(OnlyRole(*dets, Role::kPerson), frame.persons), 0.6);
}

TEST(Detector, RealTilingAndPitchMaskInThePipeline) {
  const LabelledFrame frame = LoadValidFrame(2);
  ASSERT_FALSE(frame.image.empty());
  cv::Mat small;
  cv::resize(frame.image, small, cv::Size(768, 432), 0, 0, cv::INTER_AREA);
  DetectorOptions options;
  options.model_path = testing::RequireModel("yolox-nano-coco/yolox_nano.onnx").string();
  options.input_width_px = 448;
  options.input_height_px = 256;
  options.confidence_threshold = 0.2f;
  options.tiling.enabled = true;
  options.pitch_mask.enabled = true;
  auto detector = Detector::Create(options);
  ASSERT_TRUE(detector.has_value()) << detector.error().ToString();
  auto dets = (*detector)->Detect(small);
  ASSERT_TRUE(dets.has_value()) << dets.error().ToString();
  // 768x432 in 448x256 tiles with 64 px overlap: 2 x 2 tiles + the full frame.
  EXPECT_EQ((*detector)->LastTiming().passes, 5);
  ASSERT_FALSE(dets->empty());
  const auto mask = ComputePitchMask(small, options.pitch_mask);
  ASSERT_TRUE(mask.has_value());
  for (const auto& d : *dets) {
    const Point2 foot = d.box.FootPoint();
    EXPECT_TRUE(mask->Contains(foot.x, foot.y, options.pitch_mask.foot_tolerance_px));
  }
}

TEST(Detector, RealCfgDefaultsAndPersonOnlyModel) {
  DetectorOptions options;
  options.model_path =
      testing::RequireModel("yolo-fastest-1.1-body/yolo-fastest-1.1_body.weights").string();
  auto detector = Detector::Create(options);
  ASSERT_TRUE(detector.has_value()) << detector.error().ToString();
  EXPECT_EQ((*detector)->InputSize(), cv::Size(320, 320));  // From the cfg's [net] section.
  EXPECT_EQ((*detector)->Card().class_roles, std::vector<Role>{Role::kPerson});
}

TEST(Detector, InvalidInputMissingAndCorruptModels) {
  const fs::path dir = testing::TempDir();
  DetectorOptions options;
  options.model_path = (dir / "missing.onnx").string();
  auto missing = Detector::Create(options);
  ASSERT_FALSE(missing.has_value());
  EXPECT_EQ(missing.error().code, ErrorCode::kNotFound);
  EXPECT_NE(missing.error().message.find("missing.onnx"), std::string::npos);

  std::ofstream(dir / "corrupt.onnx") << "this is not a protobuf";
  options.model_path = (dir / "corrupt.onnx").string();
  auto corrupt = Detector::Create(options);
  ASSERT_FALSE(corrupt.has_value());
  EXPECT_NE(corrupt.error().message.find("corrupt.onnx"), std::string::npos);

  std::ofstream(dir / "lonely.weights") << "x";
  options.model_path = (dir / "lonely.weights").string();
  auto no_cfg = Detector::Create(options);
  ASSERT_FALSE(no_cfg.has_value());
  EXPECT_NE(no_cfg.error().message.find("lonely.cfg"), std::string::npos);

  options.model_path = (dir / "model.pt").string();
  std::ofstream(dir / "model.pt") << "x";
  EXPECT_EQ(Detector::Create(options).error().code, ErrorCode::kUnsupported);
}

TEST(Detector, InvalidInputOutputMatchingNoLayout) {
  // A pose model: its 1x17x64x48 heatmap output is no detection layout.
  DetectorOptions options;
  options.model_path =
      testing::RequireModel("ultralight-simplepose/ultralight-nano-simplepose.onnx").string();
  options.input_width_px = 192;
  options.input_height_px = 256;
  auto detector = Detector::Create(options);
  ASSERT_FALSE(detector.has_value());
  EXPECT_EQ(detector.error().code, ErrorCode::kUnsupported);
  EXPECT_NE(detector.error().message.find("no known layout"), std::string::npos)
      << detector.error().message;
}

TEST(Detector, InvalidInputCardClassCountAndEmptyImage) {
  const fs::path dir = testing::TempDir();
  std::ofstream(dir / "card.json") << R"({"classes": ["ball", "player"]})";
  DetectorOptions options;
  options.model_path = testing::RequireModel("yolox-nano-coco/yolox_nano.onnx").string();
  options.input_width_px = 320;
  options.input_height_px = 192;
  options.card_path = (dir / "card.json").string();
  auto mismatch = Detector::Create(options);
  ASSERT_FALSE(mismatch.has_value());
  EXPECT_NE(mismatch.error().message.find("80 classes"), std::string::npos)
      << mismatch.error().message;

  options.card_path.clear();
  auto detector = Detector::Create(options);
  ASSERT_TRUE(detector.has_value()) << detector.error().ToString();
  auto empty = (*detector)->Detect(cv::Mat());
  ASSERT_FALSE(empty.has_value());
  EXPECT_NE(empty.error().message.find("empty image"), std::string::npos);
  // A flat grey frame is valid input with (almost surely) nothing in it.
  EXPECT_TRUE((*detector)->Detect(cv::Mat(100, 200, CV_8UC3, cv::Scalar(128, 128, 128))).has_value());
}

// A card that gives a ball head (ball_head_stride) for a model without the
// [1,5,H/s,W/s] output is refused, naming the shape it looked for.
TEST(Detector, InvalidInputCardGivesABallHeadTheModelLacks) {
  const fs::path dir = testing::TempDir();
  Json card = {{"layout", "yolox"}, {"classes", CocoClassNames()}, {"ball_head_stride", 8}};
  std::ofstream(dir / "head.json") << card.dump();
  DetectorOptions options;
  options.model_path = testing::RequireModel("yolox-nano-coco/yolox_nano.onnx").string();
  options.input_width_px = 320;
  options.input_height_px = 192;
  options.card_path = (dir / "head.json").string();
  auto detector = Detector::Create(options);
  ASSERT_FALSE(detector.has_value());
  EXPECT_NE(detector.error().message.find("ball head at stride 8"), std::string::npos)
      << detector.error().message;
  EXPECT_NE(detector.error().message.find("[1,5,24,40]"), std::string::npos)
      << detector.error().message;
}

TEST(DetectorOptions, InvalidInput) {
  DetectorOptions o;
  EXPECT_NE(o.Validate().error().message.find("model_path"), std::string::npos);
  o.model_path = "m.onnx";
  o.input_width_px = 100;
  o.input_height_px = 64;
  EXPECT_NE(o.Validate().error().message.find("input_width_px"), std::string::npos);
  o.input_width_px = 96;
  o.confidence_threshold = 2;
  EXPECT_NE(o.Validate().error().message.find("confidence_threshold"), std::string::npos);
  EXPECT_EQ(ParseInputSize("960x544").value(), cv::Size(960, 544));
  EXPECT_FALSE(ParseInputSize("960x540").has_value());
  EXPECT_FALSE(ParseInputSize("960").has_value());
}

// The committed default model (models/yolox-nano-soccer, card found beside
// it) on real valid-split frames: four soccer classes, players found, the
// ball found where the COCO model at the same size finds none (valid AP@0.5
// 0.39 vs 0.10, bench/RESULTS.md).
TEST(Detector, CommittedSoccerModelFindsPlayersAndTheBall) {
  const std::string model = DefaultDetectorModel();
  ASSERT_FALSE(CardBesideModel(model).empty()) << model;
  EXPECT_TRUE(CardBesideModel(testing::RequireModel("yolox-nano-coco/yolox_nano.onnx").string()).empty());
  DetectorOptions options;
  options.model_path = model;
  options.confidence_threshold = 0.3f;
  options.role_min_score[Role::kBall] = 0.1f;
  auto detector = Detector::Create(options);
  ASSERT_TRUE(detector.has_value()) << detector.error().ToString();
  EXPECT_EQ((*detector)->Layout(), ModelLayout::kYolox);
  EXPECT_EQ((*detector)->InputSize(), cv::Size(960, 544));  // The card's.
  ASSERT_EQ((*detector)->Card().NumClasses(), 4);
  EXPECT_EQ((*detector)->Card().class_names[0], "ball");
  int balls_found = 0, frames_with_ball = 0;
  // Three valid frames with a ball (natural order 3, 6, 7: 2e57b9_3_8,
  // 2e57b9_5_10, 2e57b9_9_1).
  for (int index : {3, 6, 7}) {
    const LabelledFrame frame = LoadValidFrame(index);
    ASSERT_FALSE(frame.image.empty());
    auto dets = (*detector)->Detect(frame.image);
    ASSERT_TRUE(dets.has_value()) << dets.error().ToString();
    std::vector<Detection> people;
    for (const auto& d : *dets) {
      if (d.role == Role::kPlayer || d.role == Role::kGoalkeeper || d.role == Role::kReferee) people.push_back(d);
    }
    // Person AP@0.5 0.94 on valid; one frame varies.
    EXPECT_GE(Recall(people, frame.persons), 0.8) << index;
    if (frame.balls.empty()) continue;
    ++frames_with_ball;
    for (const auto& d : OnlyRole(*dets, Role::kBall)) {
      const Point2 c = d.box.Center(), g = frame.balls[0].Center();
      if (std::hypot(c.x - g.x, c.y - g.y) <= 8.0) {
        ++balls_found;
        break;
      }
    }
  }
  ASSERT_EQ(frames_with_ball, 3);
  EXPECT_GE(balls_found, 2);
}

// The committed ball-head model (models/yolox-nano-soccer-ballhead: the
// default detector plus a centre-heatmap ball head, card beside it) on five
// valid frames whose ball is at a player's feet, where the default model's
// YOLOX head scores it 0.00 (2e57b9_1_6, 2e57b9_3_10, 2e57b9_3_2,
// 538438_9_8, 744b27_7_6): the head finds it, the default model does not.
// The players come from the same YOLOX head in both files.
TEST(Detector, CommittedBallHeadModelFindsTheBallAtAPlayersFeet) {
  DetectorOptions head_options;
  head_options.model_path =
      (fs::path(DefaultDetectorModel()).parent_path().parent_path() /
       "yolox-nano-soccer-ballhead" / "yolox_nano_soccer_ballhead.onnx")
          .string();
  head_options.role_min_score[Role::kBall] = 0.3f;
  auto head = Detector::Create(head_options);
  ASSERT_TRUE(head.has_value()) << head.error().ToString();
  EXPECT_EQ((*head)->Card().ball_head_stride, 8);
  DetectorOptions plain_options = head_options;
  plain_options.model_path = DefaultDetectorModel();
  auto plain = Detector::Create(plain_options);
  ASSERT_TRUE(plain.has_value()) << plain.error().ToString();
  auto found = [](const std::vector<Detection>& dets, const Box& ball) {
    for (const auto& d : OnlyRole(dets, Role::kBall)) {
      const Point2 c = d.box.Center(), g = ball.Center();
      if (std::hypot(c.x - g.x, c.y - g.y) <= 8.0) return true;
    }
    return false;
  };
  auto dataset = OpenYoloDataset(testing::RequireData("football-players-detection"));
  ASSERT_TRUE(dataset.has_value());
  auto samples = dataset->Samples("valid");
  ASSERT_TRUE(samples.has_value());
  auto index_of = [&](std::string_view prefix) {
    for (size_t i = 0; i < samples->size(); ++i) {
      if ((*samples)[i].image_path.filename().string().starts_with(prefix)) return static_cast<int>(i);
    }
    return -1;
  };
  int head_found = 0, plain_found = 0;
  for (const char* name : {"2e57b9_1_6_", "2e57b9_3_10_", "2e57b9_3_2_", "538438_9_8_", "744b27_7_6_"}) {
    const int index = index_of(name);
    ASSERT_GE(index, 0) << name;
    const LabelledFrame frame = LoadValidFrame(index);
    ASSERT_FALSE(frame.image.empty());
    ASSERT_EQ(frame.balls.size(), 1u) << index;
    auto a = (*head)->Detect(frame.image);
    auto b = (*plain)->Detect(frame.image);
    ASSERT_TRUE(a.has_value() && b.has_value());
    head_found += found(*a, frame.balls[0]) ? 1 : 0;
    plain_found += found(*b, frame.balls[0]) ? 1 : 0;
    // The person boxes are the same network's.
    EXPECT_EQ(a->size() - OnlyRole(*a, Role::kBall).size(), b->size() - OnlyRole(*b, Role::kBall).size())
        << index;
  }
  EXPECT_GE(head_found, 4);
  EXPECT_LE(plain_found, 1);
}

}  // namespace
}  // namespace touchline
