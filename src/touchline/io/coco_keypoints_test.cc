#include "touchline/io/coco_keypoints.h"

#include <gtest/gtest.h>

#include <string>

#include "touchline/testing/test_data.h"
#include "touchline/util/file.h"
#include "touchline/util/json.h"

namespace touchline {
namespace {

Json KeypointNames() {
  Json names = Json::array();
  for (std::string_view n : kCocoKeypointNames) names.push_back(std::string(n));
  return names;
}

// A small valid file: two images, one person with 3 labelled keypoints and
// one crowd region (RLE segmentation, all keypoints 0).
Json ValidDoc() {
  Json kp = Json::array();
  for (int k = 0; k < kCocoNumKeypoints; ++k) {
    const int v = k < 3 ? 2 : 0;
    kp.push_back(v ? 10 + k : 0);
    kp.push_back(v ? 20 + k : 0);
    kp.push_back(v);
  }
  Json zeros = Json::array();
  for (int i = 0; i < 51; ++i) zeros.push_back(0);
  return Json{{"images",
               {{{"id", 1}, {"file_name", "a.jpg"}, {"width", 640}, {"height", 480}},
                {{"id", 2}, {"file_name", "b.jpg"}, {"width", 320}, {"height", 240}}}},
              {"annotations",
               {{{"id", 11},
                 {"image_id", 1},
                 {"category_id", 1},
                 {"bbox", {5.5, 6, 40, 80}},
                 {"area", 2500.25},
                 {"iscrowd", 0},
                 {"keypoints", kp},
                 {"num_keypoints", 3},
                 {"segmentation", {{1, 2, 3, 4, 5, 6}}}},
                {{"id", 12},
                 {"image_id", 2},
                 {"category_id", 1},
                 {"bbox", {0, 0, 100, 50}},
                 {"area", 4000},
                 {"iscrowd", 1},
                 {"keypoints", zeros},
                 {"num_keypoints", 0},
                 {"segmentation", {{"counts", {10, 20, 30}}, {"size", {240, 320}}}}}}},
              {"categories",
               {{{"id", 1},
                 {"name", "person"},
                 {"supercategory", "person"},
                 {"keypoints", KeypointNames()},
                 {"skeleton", {{16, 14}, {14, 12}}}}}}};
}

TEST(CocoKeypoints, NominalSmallFile) {
  const auto d = ParseCocoKeypoints(ValidDoc().dump(), "small.json");
  ASSERT_TRUE(d) << d.error().ToString();
  ASSERT_EQ(d->images.size(), 2u);
  EXPECT_EQ(d->images[1].id, 2);
  EXPECT_EQ(d->images[1].file_name, "b.jpg");
  EXPECT_EQ(d->images[1].width_px, 320);
  EXPECT_EQ(d->images[1].height_px, 240);
  ASSERT_EQ(d->annotations.size(), 2u);
  const KeypointGroundTruth& g = d->annotations[0];
  EXPECT_EQ(g.id, 11);
  EXPECT_EQ(g.image_id, 1);
  EXPECT_DOUBLE_EQ(g.box.x_px, 5.5);
  EXPECT_DOUBLE_EQ(g.box.h_px, 80);
  EXPECT_DOUBLE_EQ(g.area, 2500.25);
  EXPECT_FALSE(g.iscrowd);
  EXPECT_EQ(g.num_keypoints, 3);
  EXPECT_DOUBLE_EQ(g.keypoints[2][0], 12);
  EXPECT_DOUBLE_EQ(g.keypoints[2][1], 22);
  EXPECT_DOUBLE_EQ(g.keypoints[2][2], 2);
  EXPECT_DOUBLE_EQ(g.keypoints[3][2], 0);
  EXPECT_TRUE(d->annotations[1].iscrowd);
  EXPECT_EQ(d->annotations[1].num_keypoints, 0);
  EXPECT_EQ(d->person_category_id, 1);
  ASSERT_EQ(d->skeleton.size(), 2u);
  EXPECT_EQ(d->skeleton[0][0], 16);
  EXPECT_EQ(d->skeleton[1][1], 12);
}

TEST(CocoKeypoints, NominalRealPoseCocoMini) {
  // Counts from pose-coco-mini/SOURCES.md: 35 images, 116 annotations, 65
  // people with keypoints (751 labelled keypoints), 4 crowd regions.
  const auto path = testing::RequireData("pose-coco-mini/person_keypoints.json");
  const auto d = ReadCocoKeypoints(path);
  ASSERT_TRUE(d) << d.error().ToString();
  EXPECT_EQ(d->images.size(), 35u);
  EXPECT_EQ(d->annotations.size(), 116u);
  int people = 0, crowd = 0, labelled = 0;
  for (const KeypointGroundTruth& g : d->annotations) {
    people += g.num_keypoints > 0 && !g.iscrowd;
    crowd += g.iscrowd;
    labelled += g.num_keypoints;
  }
  EXPECT_EQ(people, 65);
  EXPECT_EQ(crowd, 4);
  EXPECT_EQ(labelled, 751);
  EXPECT_EQ(d->skeleton.size(), 19u);
  // The first annotation, as in the file (COCO val2017 annotation 192858).
  const KeypointGroundTruth& g = d->annotations[0];
  EXPECT_EQ(g.id, 192858);
  EXPECT_EQ(g.image_id, 163746);
  EXPECT_DOUBLE_EQ(g.box.x_px, 126.91);
  EXPECT_DOUBLE_EQ(g.box.w_px, 122.77);
  EXPECT_DOUBLE_EQ(g.area, 18567.09565);
  EXPECT_EQ(g.num_keypoints, 16);
  EXPECT_DOUBLE_EQ(g.keypoints[0][0], 159);
  EXPECT_DOUBLE_EQ(g.keypoints[0][1], 206);
  EXPECT_DOUBLE_EQ(g.keypoints[4][2], 0);  // right_ear not labelled.
  EXPECT_DOUBLE_EQ(g.keypoints[16][1], 449);
}

TEST(CocoKeypoints, RoundTripResults) {
  KeypointPrediction a{163746, {}, 0.875};
  for (int k = 0; k < kCocoNumKeypoints; ++k) a.keypoints[k] = {10.25 + k, 20.5 - k, 0.1 * k};
  KeypointPrediction b{7, {}, 0.3};
  const std::vector<KeypointPrediction> preds = {a, b};
  const auto path = testing::TempDir() / "results.json";
  ASSERT_TRUE(WriteCocoKeypointResults(path, preds));
  // The JSON pycocotools' loadRes expects.
  const auto text = ReadFileToString(path);
  ASSERT_TRUE(text);
  const auto json = ParseJson(*text);
  ASSERT_TRUE(json);
  ASSERT_TRUE(json->is_array());
  ASSERT_EQ(json->size(), 2u);
  EXPECT_EQ((*json)[0]["image_id"], 163746);
  EXPECT_EQ((*json)[0]["category_id"], 1);
  EXPECT_EQ((*json)[0]["keypoints"].size(), 51u);
  EXPECT_EQ((*json)[0]["score"], 0.875);
  const auto back = ReadCocoKeypointResults(path);
  ASSERT_TRUE(back) << back.error().ToString();
  ASSERT_EQ(back->size(), 2u);
  EXPECT_EQ((*back)[0].image_id, 163746);
  EXPECT_EQ((*back)[0].score, 0.875);
  for (int k = 0; k < kCocoNumKeypoints; ++k) {
    for (int c = 0; c < 3; ++c) EXPECT_EQ((*back)[0].keypoints[k][c], a.keypoints[k][c]);
  }
  EXPECT_EQ((*back)[1].image_id, 7);
  // Non-finite values cannot be written as JSON.
  b.score = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(WriteCocoKeypointResults(path, {b}));
  b.score = 1;
  b.keypoints[3][0] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(FormatCocoKeypointResults({b}));
}

TEST(CocoKeypoints, InvalidPredictionImage) {
  const auto d = ParseCocoKeypoints(ValidDoc().dump(), "small.json");
  ASSERT_TRUE(d);
  const auto s = CheckPredictionImages(*d, {{1, {}, 0.5}, {9, {}, 0.5}});
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find("prediction #1: image 9 is not in"), std::string::npos)
      << s.error().message;
}

void ExpectBadText(const std::string& text, const std::string& needle) {
  const auto d = ParseCocoKeypoints(text, "bad.json");
  ASSERT_FALSE(d) << needle;
  EXPECT_EQ(d.error().code, ErrorCode::kParse);
  EXPECT_NE(d.error().message.find(needle), std::string::npos) << d.error().message;
}

void ExpectBad(const Json& doc, const std::string& needle) { ExpectBadText(doc.dump(), needle); }

TEST(CocoKeypoints, InvalidInputNamesFileAndField) {
  ExpectBadText("{\"images\": [", "bad.json:1: malformed JSON");
  ExpectBadText("[1, 2]", "bad.json: expected a JSON object");
  Json d = ValidDoc();
  d.erase("images");
  ExpectBad(d, "bad.json: missing field 'images'");
  d = ValidDoc();
  d["annotations"] = "none";
  ExpectBad(d, "bad.json: field 'annotations': expected an array, got string");
  d = ValidDoc();
  d["images"][1]["id"] = "2";
  ExpectBad(d, "bad.json: images[1]: field 'id': expected an integer, got \"2\"");
  d = ValidDoc();
  d["images"][1]["id"] = 1;
  ExpectBad(d, "images[1]: duplicate image id 1");
  d = ValidDoc();
  d["images"][0]["width"] = 0;
  ExpectBad(d, "images[0]: image size 0 x 480");
  d = ValidDoc();
  d["images"][0].erase("file_name");
  ExpectBad(d, "images[0]: missing field 'file_name'");
}

TEST(CocoKeypoints, InvalidAnnotations) {
  Json d = ValidDoc();
  d["annotations"][0]["keypoints"].erase(50);
  ExpectBad(d,
            "bad.json: annotations[0] (id 11): field 'keypoints': expected 51 numbers (17 x, y, "
            "v), got 50");
  d = ValidDoc();
  d["annotations"][0]["keypoints"][5] = 3;
  ExpectBad(d, "annotations[0] (id 11): field 'keypoints': keypoint 1 (left_eye): v = 3");
  d = ValidDoc();
  d["annotations"][0]["keypoints"][4] = nullptr;
  ExpectBad(d, "element 4 (keypoint left_eye y) is null");
  d = ValidDoc();
  d["annotations"][0]["keypoints"][2] = 1.5;
  ExpectBad(d, "keypoint 0 (nose): v = 1.5");
  d = ValidDoc();
  d["annotations"][0]["num_keypoints"] = 4;
  ExpectBad(d, "field 'num_keypoints': 4, but 3 keypoints have v > 0");
  d = ValidDoc();
  d["annotations"][1]["image_id"] = 99;
  ExpectBad(d, "annotations[1] (id 12): field 'image_id': 99 is not in 'images'");
  d = ValidDoc();
  d["annotations"][1]["id"] = 11;
  ExpectBad(d, "annotations[1] (id 11): duplicate annotation id");
  d = ValidDoc();
  d["annotations"][0]["bbox"] = {1, 2, 3};
  ExpectBad(d, "field 'bbox': expected 4 finite numbers [x, y, w, h], got [1,2,3]");
  d = ValidDoc();
  d["annotations"][0]["bbox"][2] = -1;
  ExpectBad(d, "field 'bbox': negative size");
  d = ValidDoc();
  d["annotations"][0]["area"] = -5;
  ExpectBad(d, "field 'area': -5 is negative");
  d = ValidDoc();
  d["annotations"][0]["iscrowd"] = "no";
  ExpectBad(d, "field 'iscrowd': expected 0 or 1, got \"no\"");
  d = ValidDoc();
  d["annotations"][0]["category_id"] = 2;
  ExpectBad(d, "field 'category_id': 2 is not the person category (1)");
  d = ValidDoc();
  d["annotations"][1].erase("keypoints");
  ExpectBad(d, "annotations[1] (id 12): missing field 'keypoints'");
  d = ValidDoc();
  d["annotations"][0] = 5;
  ExpectBad(d, "annotations[0]: expected a JSON object");
}

TEST(CocoKeypoints, InvalidCategories) {
  Json d = ValidDoc();
  d["categories"][0]["name"] = "people";
  ExpectBad(d, "categories: no category named \"person\"");
  d = ValidDoc();
  std::swap(d["categories"][0]["keypoints"][3], d["categories"][0]["keypoints"][4]);
  ExpectBad(d,
            "categories[0] (person): keypoints[3] is \"right_ear\", expected \"left_ear\" (COCO-17 "
            "order)");
  d = ValidDoc();
  d["categories"][0]["keypoints"].erase(16);
  ExpectBad(d, "16 names, expected the 17 COCO keypoints");
  d = ValidDoc();
  d["categories"][0]["skeleton"][1] = {0, 18};
  ExpectBad(d, "field 'skeleton': element 1 is [0,18]");
}

TEST(CocoKeypoints, InvalidFileAndResults) {
  const auto missing = ReadCocoKeypoints(testing::TempDir() / "nope.json");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, ErrorCode::kNotFound);
  EXPECT_NE(missing.error().message.find("nope.json"), std::string::npos);
  const auto expect_bad = [](const std::string& text, const std::string& needle) {
    const auto r = ParseCocoKeypointResults(text, "res.json");
    ASSERT_FALSE(r) << needle;
    EXPECT_NE(r.error().message.find(needle), std::string::npos) << r.error().message;
  };
  std::string kp50 = "[";
  for (int i = 0; i < 50; ++i) kp50 += (i ? ",1" : "1");
  kp50 += "]";
  std::string kp51 = kp50.substr(0, kp50.size() - 1) + ",1]";
  expect_bad("{}", "res.json: expected a JSON array of results");
  expect_bad("[{\"image_id\": 1, \"category_id\": 1, \"keypoints\": " + kp50 + ", \"score\": 1}]",
             "res.json: [0]: field 'keypoints': expected 51 numbers (17 x, y, score), got 50");
  expect_bad("[{\"image_id\": 1, \"category_id\": 1, \"keypoints\": " + kp51 + "}]",
             "res.json: [0]: missing field 'score'");
  expect_bad("[{\"image_id\": 1, \"category_id\": 3, \"keypoints\": " + kp51 + ", \"score\": 1}]",
             "field 'category_id': 3, expected 1");
  expect_bad("[{\"image_id\": 1.5, \"category_id\": 1, \"keypoints\": " + kp51 + ", \"score\": 1}]",
             "field 'image_id': expected an integer, got 1.5");
  const auto ok = ParseCocoKeypointResults(
      "[{\"image_id\": 4.0, \"category_id\": 1, \"keypoints\": " + kp51 + ", \"score\": 0.5}]");
  ASSERT_TRUE(ok) << ok.error().ToString();
  EXPECT_EQ((*ok)[0].image_id, 4);
  EXPECT_TRUE(ParseCocoKeypointResults("[]").value().empty());
}

}  // namespace
}  // namespace touchline
