// Whole-pipeline tests of the pose pass, `touchline pose` and `touchline
// eval pose` on the real data: the DFL broadcast clip and COCO people.
#include "touchline/pipeline/pose_stage.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "touchline/io/coco_keypoints.h"
#include "touchline/pipeline/analyze.h"
#include "touchline/pipeline/pose_eval.h"
#include "touchline/pose/pose_table.h"
#include "touchline/testing/test_data.h"
#include "touchline/track/tracking_table.h"
#include "touchline/util/csv.h"
#include "touchline/util/file.h"

namespace touchline {
namespace {

TEST(RunAnalyze, PosePassOnTheDflClip) {
  AnalyzeOptions o;
  o.video = testing::RequireData("videos/dfl-bundesliga-08fd33_4/08fd33_4.mp4").string();
  o.out_dir = (testing::TempDir() / "out").string();
  o.max_frames = 12;
  o.write_videos = false;
  o.pose = true;
  auto summary = RunAnalyze(o);
  ASSERT_TRUE(summary) << summary.error().ToString();
  const std::filesystem::path dir = o.out_dir;
  auto poses = ReadPoseCsv(dir / "pose.csv");
  ASSERT_TRUE(poses) << poses.error().ToString();
  auto rows = ReadTrackingCsv(dir / "tracks.csv");
  ASSERT_TRUE(rows);
  // One pose per detected person row tall enough to estimate, each with a
  // track of tracks.csv in the same frame and the row's box.
  std::map<std::pair<frame_index_t, track_id_t>, const TrackingRow*> row_of;
  int people = 0;
  for (const auto& r : *rows) {
    row_of[{r.frame, r.track_id}] = &r;
    if (r.role != Role::kBall && r.visible && r.box.h_px >= PoseOptions{}.min_box_height_px)
      ++people;
  }
  ASSERT_GT(people, 60);
  EXPECT_EQ(static_cast<int>(poses->size()), people);
  // Players in this 848x478 broadcast are 25-90 px tall: every pose is
  // marked unreliable (below the chapter's ~100 px), none is dropped.
  int inside = 0, scored = 0, ordered = 0, frames_checked = 0;
  for (const auto& p : *poses) {
    const auto it = row_of.find({p.frame, p.track_id});
    ASSERT_NE(it, row_of.end()) << p.frame << " " << p.track_id;
    EXPECT_NEAR(p.box.x_px, it->second->box.x_px, 0.01);
    EXPECT_FALSE(p.reliable);
    EXPECT_EQ(p.reliable, p.box.h_px >= 100);
    for (const auto& k : p.keypoints) {
      if (k.score < 0.3) continue;
      ++scored;
      const double pad = 0.25 * p.box.h_px;
      if (k.x_px >= p.box.x_px - pad && k.x_px <= p.box.Right() + pad &&
          k.y_px >= p.box.y_px - pad && k.y_px <= p.box.Bottom() + pad) {
        ++inside;
      }
    }
    // Head above hips above ankles (upright players) where all are seen.
    const auto& nose = p[CocoKeypoint::kNose];
    const auto& hip = p[CocoKeypoint::kLeftHip];
    const auto& ankle = p[CocoKeypoint::kLeftAnkle];
    if (nose.score >= 0.3 && hip.score >= 0.3 && ankle.score >= 0.3) {
      ++frames_checked;
      if (nose.y_px < hip.y_px && hip.y_px < ankle.y_px) ++ordered;
    }
  }
  ASSERT_GT(scored, 500);
  EXPECT_GT(inside, 0.97 * scored);
  ASSERT_GT(frames_checked, 30);
  EXPECT_GT(ordered, 0.9 * frames_checked);
  // biomechanics.csv: one row per pose.
  auto bio = ReadCsvFile(dir / "biomechanics.csv");
  ASSERT_TRUE(bio) << bio.error().ToString();
  EXPECT_EQ(bio->rows.size(), poses->size());
  ASSERT_TRUE(bio->Column("knee_flexion_left_deg"));
  // summary.json: the pose section, with no figure made from unreliable
  // poses.
  const auto& pj = summary->json["pose"];
  ASSERT_TRUE(pj.is_object());
  EXPECT_EQ(pj["poses"].get<long long>(), static_cast<long long>(poses->size()));
  EXPECT_EQ(pj["reliable_poses"].get<long long>(), 0);
  EXPECT_GT(pj["ms_per_person"].get<double>(), 0);
  ASSERT_FALSE(pj["players"].empty());
  for (const auto& player : pj["players"]) {
    EXPECT_TRUE(player["trunk_lean_deg"].is_null());
    EXPECT_TRUE(player["fatigue_index"]["value"].is_null());
  }
  // A stop request (SIGINT) ends the pass at once; what it has is written
  // and the interruption recorded.
  StopFlag stop{2};
  RunOutcome outcome;
  auto stopped = RunPoseStage(o.video, dir, o.pose_stage, &stop, &outcome);
  ASSERT_TRUE(stopped) << stopped.error().ToString();
  EXPECT_EQ(stopped->persons, 0);
  EXPECT_EQ(outcome.status, RunStatus::kInterrupted);
  EXPECT_NE(outcome.reason.find("pose"), std::string::npos) << outcome.reason;
  auto empty = ReadPoseCsv(dir / "pose.csv");
  ASSERT_TRUE(empty);
  EXPECT_TRUE(empty->empty());
}

TEST(RunAnalyze, PoseInvalidInput) {
  AnalyzeOptions o;
  o.video = "clip.mp4";
  o.out_dir = "out";
  o.pose = true;
  o.mode = AnalyzeMode::kRealTime;
  auto s = o.Validate();
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("post-match"), std::string::npos);
  o.mode = AnalyzeMode::kPostMatch;
  o.pose_stage.biomechanics.fatigue.early_s = std::pair{30.0, 10.0};
  EXPECT_FALSE(o.Validate());
  o = {};
  o.video = "clip.mp4";
  o.out_dir = "out";
  Json config = Json::parse(
      R"({"pose": true, "pose_options": {"fatigue_late_s": [1, 2], "flip_test": true}})");
  ASSERT_TRUE(ApplyAnalyzeConfig(config, "cfg.json", &o));
  EXPECT_TRUE(o.pose);
  EXPECT_TRUE(o.pose_stage.pose.flip_test);
  ASSERT_TRUE(o.pose_stage.biomechanics.fatigue.late_s);
  EXPECT_EQ(o.pose_stage.biomechanics.fatigue.late_s->second, 2);
  auto bad =
      ApplyAnalyzeConfig(Json::parse(R"({"pose_options": {"fatigue_late_s": 3}})"), "cfg.json", &o);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("fatigue_late_s"), std::string::npos);
  // A missing pose model fails the run with the path in the message.
  o.pose_stage.pose.model_path = "/nonexistent/pose.onnx";
  EXPECT_FALSE(o.pose_stage.Validate() ? RunPoseStage("clip.mp4", testing::TempDir(), o.pose_stage)
                                       : Result<PoseStageResult>{});
}

TEST(EvaluatePose, GroundTruthBoxesOnCocoPeople) {
  // The model's published COCO val2017 figures (Ultralight-SimplePose
  // README): AP 0.518, AP50 0.816. pose-coco-mini holds 65 medium and large
  // COCO people, so the figures land near, not on, those.
  PoseEvalOptions o;
  o.dataset_dir = testing::RequireData("pose-coco-mini");
  auto r = EvaluatePose(o);
  ASSERT_TRUE(r) << r.error().ToString();
  EXPECT_EQ(r->instances, 65);
  EXPECT_EQ(r->images, 35);
  ASSERT_TRUE(r->metrics.ap && r->metrics.ap50);
  EXPECT_GT(*r->metrics.ap, 0.45);
  EXPECT_LT(*r->metrics.ap, 0.65);
  EXPECT_GT(*r->metrics.ap50, 0.75);
  const auto j = r->ToJson();
  for (const char* key : {"instances", "ap", "ap50", "ap75", "ar", "boxes", "ms_per_person"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["boxes"], "gt");
}

TEST(EvaluatePose, DetectedBoxesOnASubset) {
  // Three images of pose-coco-mini, so the detector's cost stays small.
  const auto dir = testing::RequireData("pose-coco-mini");
  auto dataset = ReadCocoKeypoints(dir / "person_keypoints.json");
  ASSERT_TRUE(dataset);
  std::ifstream in(dir / "person_keypoints.json");
  nlohmann::json j = nlohmann::json::parse(in);
  const std::set<long long> keep = {121181, 785, 61747};
  nlohmann::json images = nlohmann::json::array(), anns = nlohmann::json::array();
  for (const auto& im : j["images"]) {
    if (keep.count(im["id"].get<long long>())) images.push_back(im);
  }
  for (const auto& a : j["annotations"]) {
    if (keep.count(a["image_id"].get<long long>())) anns.push_back(a);
  }
  j["images"] = images;
  j["annotations"] = anns;
  const auto tmp = testing::TempDir();
  const auto subset = tmp / "subset.json";
  ASSERT_TRUE(WriteFileAtomic(subset, j.dump()));
  PoseEvalOptions o;
  o.annotations = subset;
  o.images_dir = dir / "images";
  o.boxes = PoseEvalBoxes::kDetected;
  o.detector.model_path = testing::RequireModel("yolox-nano-coco/yolox_nano.onnx").string();
  o.detector.input_width_px = 640;
  o.detector.input_height_px = 640;
  o.results_path = tmp / "results.json";
  auto r = EvaluatePose(o);
  ASSERT_TRUE(r) << r.error().ToString();
  EXPECT_EQ(r->images, 3);
  EXPECT_GE(r->instances, 10);
  ASSERT_TRUE(r->metrics.ap50);
  // These are large, clear people: detection finds them and the poses land.
  EXPECT_GT(*r->metrics.ap50, 0.7);
  EXPECT_GT(r->ms_per_image_detect, 0);
  auto written = ReadCocoKeypointResults(o.results_path);
  ASSERT_TRUE(written) << written.error().ToString();
  EXPECT_EQ(static_cast<int>(written->size()), r->predictions);
}

TEST(EvaluatePose, InvalidInput) {
  PoseEvalOptions o;
  EXPECT_FALSE(EvaluatePose(o));  // No dataset.
  o.dataset_dir = "/nonexistent/coco";
  auto r = EvaluatePose(o);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("/nonexistent/coco"), std::string::npos) << r.error().message;
  // An image the annotations name but the folder lacks.
  const auto dir = testing::RequireData("pose-coco-mini");
  o.dataset_dir.clear();
  o.annotations = dir / "person_keypoints.json";
  o.images_dir = testing::TempDir();
  r = EvaluatePose(o);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("cannot be read"), std::string::npos) << r.error().message;
  EXPECT_FALSE(PoseEvalBoxesFromString("predicted"));
}

TEST(PoseCommand, ImageWithBoxes) {
  const auto image = testing::RequireData("pose-coco-mini/images/000000000785.jpg");
  const auto png = testing::TempDir() / "pose.png";
  auto r = testing::RunTouchline("pose " + image.string() +
                                 " --box 280.79,44.73,218.7,346.68 --draw " + png.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["poses"].size(), 1u);
  EXPECT_EQ(j["poses"][0]["keypoints"].size(), 17u);
  EXPECT_TRUE(j["poses"][0]["reliable"].get<bool>());
  EXPECT_TRUE(std::filesystem::exists(png));
  // The labelled left ankle of this skier (COCO annotation 442619 of image
  // 785) is at (466, 362): the estimate lands within a tenth of the box height.
  const auto& ankle = j["poses"][0]["keypoints"]["left_ankle"];
  EXPECT_LT(std::hypot(ankle[0].get<double>() - 466, ankle[1].get<double>() - 362), 35);
  // Usage errors and a missing file.
  r = testing::RunTouchline("pose " + image.string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  r = testing::RunTouchline("pose " + image.string() + " --box 1,2,3");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("x,y,w,h"), std::string::npos) << r.err;
  r = testing::RunTouchline("pose /nonexistent/frame.png --box 1,2,30,60");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("/nonexistent/frame.png"), std::string::npos) << r.err;
  r = testing::RunTouchline("eval pose --dataset /nonexistent/coco");
  EXPECT_EQ(r.exit_code, 1);
  r = testing::RunTouchline("eval pose --dataset " +
                            testing::RequireData("pose-coco-mini").string() + " --boxes predicted");
  EXPECT_EQ(r.exit_code, 2);
}

}  // namespace
}  // namespace touchline
