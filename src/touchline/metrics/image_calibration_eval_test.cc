#include "touchline/metrics/image_calibration_eval.h"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <sstream>

#include "touchline/metrics/position_eval.h"
#include "touchline/testing/test_data.h"
#include "touchline/util/file.h"
#include "touchline/util/json.h"

namespace touchline {
namespace {

// The first valid image of pitch-keypoints (a DFL wide shot), the model and
// "both" on it: "both" is the model's result where the model accepts, and
// the model calibrates it to its labels.
TEST(ImageCalibrationEval, ScoresMethodsOnTheSameImagesAgainstTheLabels) {
  const auto dataset = testing::RequireData("pitch-keypoints");
  ImageCalibrationEvalOptions o;
  o.split = "valid";
  o.max_images = 1;
  o.methods = {ImageCalibrationMethod::kModel, ImageCalibrationMethod::kBoth};
  auto r = EvaluateImageCalibration(dataset, o);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  ASSERT_EQ(r->methods.size(), 2u);
  ASSERT_EQ(r->per_image.size(), 1u);
  for (const auto& img : r->per_image) {
    ASSERT_EQ(img.results.size(), 2u);
    if (img.results[0].accepted) {
      EXPECT_TRUE(img.results[1].accepted);
      EXPECT_EQ(img.results[1].source, ImageCalibrationMethod::kModel);
      EXPECT_DOUBLE_EQ(img.results[1].mean_px, img.results[0].mean_px);
    }
    // The label's own homography fits its points to a few px (the reference).
    EXPECT_LT(img.label_fit_px, 10.0);
  }
  const auto j = r->ToJson(false);
  for (const char* key : {"images", "accepted", "correct", "reprojection_px", "pitch_error_m",
                          "ms_per_image", "method", "methods"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["method"], "model");
  EXPECT_EQ(j["images"], 1);
  EXPECT_EQ(j["accepted"], 1);
  EXPECT_EQ(j["correct"], 1);  // Mean keypoint error <= 20 px at 1920x1080.
  EXPECT_LE(j["correct"].get<int>(), j["accepted"].get<int>());
}

// The label audit of eval calibration: the same image twice, once with its
// labels and once with one labelled keypoint moved a third of the frame
// away (as on the valid images where a keypoint is labelled where it is
// not). The second cannot be scored at 20 px by any estimate: it is listed
// and left out of `scorable`, and kept in the top-level figures.
TEST(ImageCalibrationEval, ImagesWhoseLabelsFitNoHomographyAreNotScorable) {
  const auto dataset = testing::RequireData("pitch-keypoints");
  std::vector<std::filesystem::path> labels;
  for (const auto& e : std::filesystem::directory_iterator(dataset / "valid" / "labels")) {
    labels.push_back(e.path());
  }
  std::sort(labels.begin(), labels.end());
  ASSERT_FALSE(labels.empty());
  const auto image = dataset / "valid" / "images" / (labels[0].stem().string() + ".jpg");
  const auto text = ReadFileToString(labels[0]);
  ASSERT_TRUE(text.has_value());
  std::vector<double> v;
  {
    std::istringstream in(*text);
    for (double x; in >> x;) v.push_back(x);
  }
  // class, box (4), then x y visibility per keypoint: move the first visible one.
  std::vector<double> moved = v;
  for (size_t k = 5; k + 2 < moved.size(); k += 3) {
    if (moved[k + 2] > 0) {
      moved[k] = moved[k] < 0.5 ? moved[k] + 0.33 : moved[k] - 0.33;
      break;
    }
  }
  const auto dir = std::filesystem::path(testing::TempDir()) / "label_audit_kp";
  std::filesystem::create_directories(dir / "valid" / "labels");
  std::filesystem::create_directories(dir / "valid" / "images");
  auto join = [](const std::vector<double>& xs) {
    std::string out;
    for (double x : xs) out += fmt::format("{} ", x);
    return out;
  };
  ASSERT_TRUE(WriteFileAtomic(dir / "valid" / "labels" / "a.txt", join(v)));
  ASSERT_TRUE(WriteFileAtomic(dir / "valid" / "labels" / "b.txt", join(moved)));
  for (const char* name : {"a.jpg", "b.jpg"}) {
    std::filesystem::copy_file(image, dir / "valid" / "images" / name,
                               std::filesystem::copy_options::overwrite_existing);
  }
  ImageCalibrationEvalOptions o;
  o.methods = {ImageCalibrationMethod::kModel};
  auto r = EvaluateImageCalibration(dir, o);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  ASSERT_EQ(r->per_image.size(), 2u);
  EXPECT_LT(r->per_image[0].label_fit_px, o.correct_px);
  EXPECT_GT(r->per_image[1].label_fit_px, o.correct_px);
  ASSERT_EQ(r->unscorable_images.size(), 1u);
  EXPECT_EQ(r->unscorable_images[0], r->per_image[1].image);
  EXPECT_EQ(r->methods[0].images, 2);
  ASSERT_EQ(r->methods[0].scorable.size(), 1u);
  EXPECT_EQ(r->methods[0].scorable[0].images, 1);
  const auto j = r->ToJson(false);
  EXPECT_EQ(j["scorable"]["images"], 1);
  EXPECT_EQ(j["label_audit"]["unscorable_images"].size(), 1u);
}

TEST(ImageCalibrationEval, BadFoldersAreClearErrors) {
  const auto tmp = testing::TempDir();
  auto r = EvaluateImageCalibration(tmp, {});
  ASSERT_FALSE(r.has_value());
  EXPECT_NE(r.error().message.find("labels"), std::string::npos) << r.error().message;
  ImageCalibrationEvalOptions o;
  o.methods.clear();
  EXPECT_FALSE(EvaluateImageCalibration(tmp, o).has_value());

  auto p = EvaluatePositions(tmp, {});
  ASSERT_FALSE(p.has_value());
  EXPECT_NE(p.error().message.find("players_on_pitch.json"), std::string::npos)
      << p.error().message;
  PositionEvalOptions bad;
  bad.gate_m = 0;
  EXPECT_FALSE(bad.Validate().has_value());
}

// One players-on-pitch frame end to end: labelled foot points through the
// estimated homography land near their labelled positions, and detected
// players are matched within the gate.
TEST(PositionEval, OneFrameEndToEnd) {
  const auto dataset = testing::RequireData("players-on-pitch");
  PositionEvalOptions o;
  o.max_frames = 1;
  o.calibration.method = ImageCalibrationMethod::kModel;
  auto r = EvaluatePositions(dataset, o);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_EQ(r->all.frames, 1);
  ASSERT_EQ(r->all.calibrated, 1) << r->per_frame[0].error;
  EXPECT_EQ(r->all.wrong_calibrations, 0);
  EXPECT_GT(r->all.gt_players, 10);
  EXPECT_LT(r->all.calibration_error_m.median, 1.5);
  EXPECT_GE(r->all.positioned, r->all.gt_players * 6 / 10);
  const auto j = r->ToJson(false);
  for (const char* key : {"frames", "calibrated", "wrong_calibrations", "gt_players", "positioned",
                          "recall", "error_m", "calibration_error_m", "held_out"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
}

// The label audit: a frame's labelled homography is checked against the
// painted lines of its image. The real labels of the first frame lie on
// them; the same frame with its labels moved 60 px to the right (as on the
// players-on-pitch frames whose keypoints were placed off the lines) fails,
// and the audited figures leave it out while the `all` ones keep it.
TEST(PositionEval, TheLabelAuditCatchesLabelsOffThePaintedLines) {
  const auto dataset = testing::RequireData("players-on-pitch");
  const auto text = ReadFileToString(dataset / "players_on_pitch.json");
  ASSERT_TRUE(text.has_value());
  Json doc = Json::parse(*text);
  Json good = doc["frames"][0];
  good["image"] = (dataset / good["image"].get<std::string>()).string();
  Json moved = good;
  moved["frame"] = "moved";
  for (int c = 0; c < 3; ++c) {
    // image_from_pitch rows: x' = x + 40 w, y' = y + 40 w.
    for (int row : {0, 1}) {
      moved["image_from_pitch"][row][c] = good["image_from_pitch"][row][c].get<double>() +
                                          40 * good["image_from_pitch"][2][c].get<double>();
    }
  }
  Json out = doc;
  out["frames"] = Json::array({good, moved});
  const auto dir = std::filesystem::path(testing::TempDir()) / "label_audit";
  std::filesystem::create_directories(dir);
  ASSERT_TRUE(WriteFileAtomic(dir / "players_on_pitch.json", out.dump()));
  PositionEvalOptions o;
  o.calibration.method = ImageCalibrationMethod::kModel;
  auto r = EvaluatePositions(dir, o);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  ASSERT_EQ(r->per_frame.size(), 2u);
  EXPECT_GT(r->per_frame[0].label_line_precision, o.min_label_line_precision);
  EXPECT_FALSE(r->per_frame[0].label_audit_failed);
  EXPECT_LT(r->per_frame[1].label_line_precision, o.min_label_line_precision);
  EXPECT_TRUE(r->per_frame[1].label_audit_failed);
  EXPECT_EQ(r->label_audit_failed, std::vector<std::string>{"moved"});
  EXPECT_EQ(r->all.frames, 2);
  EXPECT_EQ(r->audited.frames, 1);
  EXPECT_EQ(r->all.gt_players, 2 * r->audited.gt_players);
  const auto j = r->ToJson(true);
  EXPECT_TRUE(j.contains("audited") && j.contains("label_audit"));
  EXPECT_TRUE(j["per_frame"][1]["label_audit_failed"].get<bool>());

  // A label homography that is not 3x3 is a parse error naming the field.
  out["frames"][1]["image_from_pitch"] = Json::array({1, 2, 3});
  ASSERT_TRUE(WriteFileAtomic(dir / "players_on_pitch.json", out.dump()));
  auto bad = EvaluatePositions(dir, o);
  ASSERT_FALSE(bad.has_value());
  EXPECT_NE(bad.error().message.find("image_from_pitch"), std::string::npos) << bad.error().message;
}

}  // namespace
}  // namespace touchline
