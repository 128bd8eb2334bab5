#include "touchline/io/mot.h"

#include <string>

#include <gtest/gtest.h>

#include "touchline/testing/test_data.h"

namespace touchline {
namespace {

TEST(MotFile, NominalMotChallengeFixture) {
  // py-motmetrics' IO fixture: five MOT15-style rows, the last without a newline.
  auto path = testing::RequireData("motmetrics-fixtures/iotest/motchallenge.txt");
  auto rows = ReadMotFile(path);
  ASSERT_TRUE(rows) << rows.error().ToString();
  ASSERT_EQ(rows->size(), 5u);
  const MotRow& r = (*rows)[3];
  EXPECT_EQ(r.frame, 2);
  EXPECT_EQ(r.id, 3);
  EXPECT_DOUBLE_EQ(r.box.x_px, 71);
  EXPECT_DOUBLE_EQ(r.box.y_px, 151);
  EXPECT_DOUBLE_EQ(r.box.w_px, 100);
  EXPECT_DOUBLE_EQ(r.box.h_px, 284);
  EXPECT_DOUBLE_EQ(r.conf, 1);
  EXPECT_DOUBLE_EQ(r.class_or_x, -1);
  EXPECT_EQ((*rows)[4].id, 4);
}

TEST(MotFile, NominalRealGroundTruthAndDetections) {
  // Row counts from mot-challenge/SOURCES.md and motmetrics-fixtures/SOURCES.md.
  auto gt = ReadMotFile(testing::RequireData("mot-challenge/MOT15-train/TUD-Campus/gt/gt.txt"));
  ASSERT_TRUE(gt) << gt.error().ToString();
  EXPECT_EQ(gt->size(), 359u);
  EXPECT_EQ(MaxMotFrame(*gt), 71);
  auto test = ReadMotFile(testing::RequireData("motmetrics-fixtures/TUD-Stadtmitte/test.txt"));
  ASSERT_TRUE(test) << test.error().ToString();
  EXPECT_EQ(test->size(), 749u);
  auto mot17 = ReadMotFile(testing::RequireData("mot-challenge/MOT17-train/MOT17-05-FRCNN/gt/gt.txt"));
  ASSERT_TRUE(mot17) << mot17.error().ToString();
  EXPECT_EQ(mot17->size(), 8013u);
  // MOT17 gt has 9 columns: class and visibility.
  EXPECT_EQ((*mot17)[0].ClassId(), 1);
  EXPECT_GE((*mot17)[0].visibility_or_y, 0.0);
  EXPECT_LE((*mot17)[0].visibility_or_y, 1.0);
  EXPECT_DOUBLE_EQ((*mot17)[0].z, -1);
  auto det = ReadMotFile(testing::RequireData("sort-mot15-detections/train/TUD-Campus/det/det.txt"));
  ASSERT_TRUE(det) << det.error().ToString();
  ASSERT_FALSE(det->empty());
  EXPECT_EQ((*det)[0].id, -1);
  EXPECT_NEAR((*det)[0].box.x_px, 281.931, 1e-9);
  EXPECT_NEAR((*det)[0].conf, 0.997784, 1e-9);
}

TEST(MotFile, RoundTripEachKind) {
  MotRow a;
  a.frame = 2;
  a.id = 7;
  a.box = {10.5, 20.25, 30, 40.125};
  a.conf = 0.875;
  MotRow b = a;
  b.frame = 1;
  b.id = 3;
  b.class_or_x = 7;
  b.visibility_or_y = 0.5;
  auto dir = testing::TempDir();
  for (MotFileKind kind : {MotFileKind::kDetections, MotFileKind::kGroundTruth, MotFileKind::kResults}) {
    auto path = dir / (std::string(ToString(kind)) + ".txt");
    ASSERT_TRUE(WriteMotFile(path, {a, b}, kind));
    auto rows = ReadMotFile(path);
    ASSERT_TRUE(rows) << rows.error().ToString();
    ASSERT_EQ(rows->size(), 2u);
    EXPECT_EQ((*rows)[0].frame, 1);  // Sorted by frame.
    EXPECT_EQ((*rows)[1].id, kind == MotFileKind::kDetections ? -1 : 7);
    EXPECT_DOUBLE_EQ((*rows)[1].box.y_px, 20.25);
    EXPECT_DOUBLE_EQ((*rows)[1].box.h_px, 40.125);
    EXPECT_DOUBLE_EQ((*rows)[1].conf, 0.875);
    EXPECT_DOUBLE_EQ((*rows)[0].class_or_x, 7);
    EXPECT_DOUBLE_EQ((*rows)[0].visibility_or_y, 0.5);
  }
  EXPECT_EQ(FormatMotRow(b, MotFileKind::kGroundTruth), "1,3,10.5,20.25,30,40.125,0.875,7,0.5");
  EXPECT_EQ(FormatMotRow(a, MotFileKind::kDetections), "2,-1,10.5,20.25,30,40.125,0.875,-1,-1,-1");
  EXPECT_EQ(MotFileKindFromString("gt"), MotFileKind::kGroundTruth);
  EXPECT_FALSE(MotFileKindFromString("tracks").has_value());
}

TEST(MotFile, NominalToleratesSpacesTrailingCommaAndCrlf) {
  auto rows = ParseMot("1, 2, 3, 4, 5, 6, 1,\r\n\n2,2,3,4,5,6,1,-1,-1,-1\r\n", "x.txt");
  ASSERT_TRUE(rows) << rows.error().ToString();
  ASSERT_EQ(rows->size(), 2u);
  EXPECT_DOUBLE_EQ((*rows)[0].box.h_px, 6);
  EXPECT_EQ((*rows)[1].frame, 2);
}

TEST(MotFile, DegenerateEmptyFile) {
  auto rows = ParseMot("", "empty.txt");
  ASSERT_TRUE(rows);
  EXPECT_TRUE(rows->empty());
  EXPECT_EQ(MaxMotFrame(*rows), 0);
}

void ExpectParseError(const std::string& text, const std::string& needle) {
  auto rows = ParseMot(text, "bad.txt");
  ASSERT_FALSE(rows) << text;
  EXPECT_EQ(rows.error().code, ErrorCode::kParse);
  EXPECT_NE(rows.error().message.find(needle), std::string::npos) << rows.error().message;
}

TEST(MotFile, InvalidInputNamesFileLineAndField) {
  const std::string ok = "1,1,10,10,5,5,1,-1,-1,-1\n";
  ExpectParseError(ok + "2,1,10,10,5\n", "bad.txt:2: expected 7 to 10");
  ExpectParseError(ok + "2,1,10,10,5,5,1,-1,-1,-1,9\n", "got 11");
  ExpectParseError(ok + ok + "3,1,10,abc,5,5,1\n", "bad.txt:3: field 4 (bb_top): 'abc'");
  ExpectParseError("0,1,10,10,5,5,1\n", "bad.txt:1: field 1 (frame)");
  ExpectParseError("1.5,1,10,10,5,5,1\n", "1-based");
  ExpectParseError("1,2.5,10,10,5,5,1\n", "field 2 (id)");
  ExpectParseError("1,1,10,10,-5,5,1\n", "field 5 (bb_width): negative");
  ExpectParseError("1,1,10,10,5,nan,1\n", "field 6 (bb_height)");
  ExpectParseError("1,1,10,10,5,inf,1\n", "not a finite number");
  // Found by the mot fuzz target (fuzz/regressions/mot/): a frame or id too
  // large for its integer type is an error, not an undefined conversion.
  ExpectParseError("5555555555555555555555555555555555,1,10,10,5,5,1\n", "field 1 (frame): '5555555555555555555555555555555555' is too large");
  ExpectParseError("1,-1e30,10,10,5,5,1\n", "field 2 (id): '-1e30' is too large");
  auto missing = ReadMotFile(testing::TempDir() / "nope.txt");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("nope.txt"), std::string::npos);
}

TEST(MotFile, GroupByFrame) {
  auto rows = ParseMot("1,1,0,0,1,1,1\n3,1,0,0,1,1,1\n3,2,0,0,1,1,1\n", "g.txt");
  ASSERT_TRUE(rows);
  auto frames = GroupMotRowsByFrame(*rows, 4, "g.txt");
  ASSERT_TRUE(frames) << frames.error().ToString();
  ASSERT_EQ(frames->size(), 4u);
  EXPECT_EQ((*frames)[0].size(), 1u);
  EXPECT_TRUE((*frames)[1].empty());
  EXPECT_EQ((*frames)[2].size(), 2u);
  auto outside = GroupMotRowsByFrame(*rows, 2, "g.txt");
  ASSERT_FALSE(outside);
  EXPECT_NE(outside.error().message.find("frame 3 is outside the sequence (frames 1..2)"), std::string::npos)
      << outside.error().message;
}

TEST(SeqInfo, NominalRealFiles) {
  auto campus = ReadSeqInfo(testing::RequireData("mot-challenge/MOT15-train/TUD-Campus/seqinfo.ini"));
  ASSERT_TRUE(campus) << campus.error().ToString();
  EXPECT_EQ(campus->name, "TUD-Campus");
  EXPECT_EQ(campus->seq_length, 71);
  EXPECT_DOUBLE_EQ(campus->frame_rate.value_or(0), 25);
  EXPECT_EQ(campus->image_width_px.value_or(0), 640);
  EXPECT_EQ(campus->image_height_px.value_or(0), 480);
  EXPECT_EQ(campus->image_dir, "img1");
  EXPECT_EQ(campus->image_ext, ".jpg");
  auto mot04 = ReadSeqInfo(testing::RequireData("mot-challenge/MOT17-train/MOT17-04-FRCNN/seqinfo.ini"));
  ASSERT_TRUE(mot04) << mot04.error().ToString();
  EXPECT_EQ(mot04->seq_length, 1050);
  EXPECT_DOUBLE_EQ(mot04->frame_rate.value_or(0), 30);
}

TEST(SeqInfo, InvalidInput) {
  auto no_section = ParseSeqInfo("name=x\nseqLength=3\n", "s.ini");
  ASSERT_FALSE(no_section);
  EXPECT_NE(no_section.error().message.find("no [Sequence] section"), std::string::npos);
  auto no_length = ParseSeqInfo("[Sequence]\nname=x\n", "s.ini");
  ASSERT_FALSE(no_length);
  EXPECT_NE(no_length.error().message.find("seqLength"), std::string::npos);
  auto bad_length = ParseSeqInfo("[Sequence]\nseqLength=-4\n", "s.ini");
  ASSERT_FALSE(bad_length);
  EXPECT_NE(bad_length.error().message.find("s.ini:2: seqLength: '-4'"), std::string::npos)
      << bad_length.error().message;
  auto bad_rate = ParseSeqInfo("[Sequence]\nseqLength=4\nframeRate=fast\n", "s.ini");
  ASSERT_FALSE(bad_rate);
  EXPECT_NE(bad_rate.error().message.find("s.ini:3: frameRate"), std::string::npos);
  auto no_equals = ParseSeqInfo("[Sequence]\nseqLength 4\n", "s.ini");
  ASSERT_FALSE(no_equals);
  EXPECT_NE(no_equals.error().message.find("s.ini:2: expected key=value"), std::string::npos);
  auto other_section = ParseSeqInfo("[Other]\nseqLength=x\n[Sequence]\nseqLength=5\n", "s.ini");
  ASSERT_TRUE(other_section) << other_section.error().ToString();
  EXPECT_EQ(other_section->seq_length, 5);
}

}  // namespace
}  // namespace touchline
