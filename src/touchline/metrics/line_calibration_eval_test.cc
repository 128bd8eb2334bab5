#include "touchline/metrics/line_calibration_eval.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "touchline/io/calibration_labels.h"
#include "touchline/testing/test_data.h"
#include "touchline/util/file.h"
#include "touchline/util/strings.h"
#include "touchline/video/frame_source.h"

namespace touchline {
namespace {

namespace fs = std::filesystem;

fs::path LabelStartingWith(const fs::path& dir, std::string_view prefix) {
  for (const auto& e : fs::directory_iterator(dir)) {
    if (StartsWith(e.path().filename().string(), prefix)) return e.path();
  }
  return {};
}

cv::Mat VideoFrame(const fs::path& video, int index) {
  FrameSourceOptions so;
  so.uri = video.string();
  auto source = FrameSource::Create(so);
  EXPECT_TRUE(source);
  if (!source) return {};
  cv::Mat image;
  for (int i = 0; i <= index; ++i) {
    auto f = (*source)->Next();
    EXPECT_TRUE(f && *f);
    if (!f || !*f) return {};
    image = (*f)->image;
  }
  return image;
}

// Frame 72 of the DFL clip is the frame that pitch-keypoints label
// 08fd33_4_8 shows (image correlation 0.98, bench/RESULTS.md). Calibrated
// from its lines alone, with no labels, its keypoints must land where the
// analyst clicked them.
TEST(LineCalibrationEval, RealFrameAgainstItsKeypointLabel) {
  const auto video = testing::RequireData("videos/dfl-bundesliga-08fd33_4/08fd33_4.mp4");
  const auto label_path =
      LabelStartingWith(testing::RequireData("pitch-keypoints/train/labels"), "08fd33_4_8_");
  ASSERT_FALSE(label_path.empty());
  const cv::Mat frame = VideoFrame(video, 72);
  ASSERT_FALSE(frame.empty());
  auto text = ReadFileToString(label_path);
  ASSERT_TRUE(text);
  auto label = ParseKeypointLabel(*text, label_path.string(), frame.size());
  ASSERT_TRUE(label) << label.error().ToString();
  ASSERT_GE(label->points.size(), 8u);
  auto calib = CalibrateFromLines(frame, DefaultPitchModel());
  ASSERT_TRUE(calib) << calib.error().ToString();
  double mean_px = 0, mean_m = 0;
  KeypointErrors(calib->homography, label->points, &mean_px, &mean_m);
  // Measured 2.7 px / 0.64 m at 848x478 (bench/RESULTS.md; metres are
  // dominated by the far-side points, where 1 px is most of a metre); the
  // label's own homography fits its points to about 1 px.
  EXPECT_LT(mean_px, 5.0);
  EXPECT_LT(mean_m, 1.0);
}

TEST(LineCalibrationEval, KeypointErrorsOfTheTrueHomographyAreZero) {
  const auto h =
      Homography::FromImageFromPitch(cv::Matx33d(10, 1, 100, 0.5, 8, 50, 0.001, 0.002, 1));
  ASSERT_TRUE(h);
  std::vector<Correspondence> points;
  for (cv::Point2d p : {cv::Point2d(0, 0), cv::Point2d(52.5, 34), cv::Point2d(105, 68)}) {
    points.push_back({*ProjectToImage(*h, p), p, ""});
  }
  double px = -1, m = -1;
  KeypointErrors(*h, points, &px, &m);
  EXPECT_NEAR(px, 0, 1e-9);
  EXPECT_NEAR(m, 0, 1e-9);
  // One point 3 px off: mean 1 px.
  points[0].image_px.x += 3;
  KeypointErrors(*h, points, &px, &m);
  EXPECT_NEAR(px, 1.0, 1e-6);
}

TEST(LineCalibrationEval, MissingSplitAndMalformedLabelAreClearErrors) {
  const auto dir = testing::TempDir();
  LineCalibrationEvalOptions o;
  auto missing = EvaluateLineCalibration(dir, o);
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::kNotFound);
  EXPECT_NE(missing.error().message.find("labels"), std::string::npos) << missing.error().message;

  fs::create_directories(dir / "valid" / "labels");
  ASSERT_TRUE(WriteFileAtomic(dir / "valid" / "labels" / "a.txt", "0 0.5 0.5 1 1 0.1 0.2\n"));
  auto malformed = EvaluateLineCalibration(dir, o);
  ASSERT_FALSE(malformed);
  EXPECT_NE(malformed.error().message.find("a.txt"), std::string::npos)
      << malformed.error().message;

  o.working_size_px = {0, 540};
  EXPECT_FALSE(EvaluateLineCalibration(dir, o));
}

TEST(LineCalibrationEval, ALabelWithoutItsImageIsNamed) {
  const auto dir = testing::TempDir();
  fs::create_directories(dir / "valid" / "labels");
  std::string line = "0 0.5 0.5 1 1";
  for (int k = 0; k < 32; ++k)
    line += k < 6 ? fmt::format(" {} {} 2", 0.1 + 0.1 * k, 0.2 + 0.05 * k) : " 0 0 0";
  ASSERT_TRUE(WriteFileAtomic(dir / "valid" / "labels" / "b.txt", line + "\n"));
  auto r = EvaluateLineCalibration(dir, {});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, ErrorCode::kNotFound);
  EXPECT_NE(r.error().message.find("b.txt"), std::string::npos) << r.error().message;
}

// `calibrate --from-lines` on the real clip, and its bad input: a missing
// file, a corrupt video, a frame past the end, a bare-grass image (nothing
// to calibrate from) and a second input flag. No calib.json is written when
// it fails.
TEST(CalibrateFromLinesCommand, RealClipAndBadInput) {
  const auto video = testing::RequireData("videos/dfl-bundesliga-08fd33_4/08fd33_4.mp4");
  const auto dir = testing::TempDir();
  auto ok =
      testing::RunTouchline(fmt::format("calibrate --from-lines {} --frame 72 --out {} --json",
                                        video.string(), (dir / "c.json").string()));
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  auto j = ParseJson(ok.out);
  ASSERT_TRUE(j) << ok.out;
  EXPECT_GE((*j)["precision"].get<double>(), 0.6);
  EXPECT_GE((*j)["supported_markings"].get<int>(), 3);
  EXPECT_TRUE(fs::exists(dir / "c.json"));

  auto missing =
      testing::RunTouchline(fmt::format("calibrate --from-lines {} --out {}",
                                        (dir / "nope.mp4").string(), (dir / "m.json").string()));
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("nope.mp4"), std::string::npos) << missing.err;
  ASSERT_TRUE(WriteFileAtomic(dir / "corrupt.mp4", std::string(4096, '\x17')));
  auto corrupt =
      testing::RunTouchline(fmt::format("calibrate --from-lines {} --out {}",
                                        (dir / "corrupt.mp4").string(), (dir / "m.json").string()));
  EXPECT_EQ(corrupt.exit_code, 1);
  EXPECT_NE(corrupt.err.find("corrupt.mp4"), std::string::npos) << corrupt.err;
  auto past = testing::RunTouchline(fmt::format("calibrate --from-lines {} --frame 500 --out {}",
                                                video.string(), (dir / "m.json").string()));
  EXPECT_EQ(past.exit_code, 1);
  EXPECT_NE(past.err.find("past the end"), std::string::npos) << past.err;
  ASSERT_TRUE(cv::imwrite((dir / "grass.png").string(),
                          cv::Mat(270, 480, CV_8UC3, cv::Scalar(40, 140, 50))));
  auto grass =
      testing::RunTouchline(fmt::format("calibrate --from-lines {} --out {}",
                                        (dir / "grass.png").string(), (dir / "m.json").string()));
  EXPECT_EQ(grass.exit_code, 1);
  EXPECT_NE(grass.err.find("pitch-line pixels"), std::string::npos) << grass.err;
  EXPECT_FALSE(fs::exists(dir / "m.json"));
  auto both = testing::RunTouchline(fmt::format("calibrate --from-lines {} --points {} --out {}",
                                                video.string(), (dir / "p.json").string(),
                                                (dir / "m.json").string()));
  EXPECT_EQ(both.exit_code, 2);
}

}  // namespace
}  // namespace touchline
