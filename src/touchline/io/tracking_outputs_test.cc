#include "touchline/io/tracking_outputs.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "touchline/io/mot.h"
#include "touchline/testing/test_data.h"
#include "touchline/util/json.h"

namespace touchline {
namespace {

TrackingRow Row(frame_index_t frame, track_id_t id, Role role, double x_px) {
  TrackingRow r;
  r.frame = frame;
  r.time_ms = frame * 40.0;
  r.track_id = id;
  r.role = role;
  r.box = {x_px, 100, 20, 50};
  r.foot_px = {x_px + 10, 150};
  r.confidence = 0.9;
  return r;
}

void WriteText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

// Two frames through the writer, then back through the files: tracks.csv and
// frames.csv by the streaming reader, mot_results.txt by the MOT reader, and
// soccernet_gsr.json as JSON in the SoccerNet game-state layout (1-based
// image ids, categories 1 player .. 4 ball, pitch coordinates from the
// centre spot with y up).
TEST(TrackingOutputs, WrittenRowsReadBackInEveryFormat) {
  const auto dir = testing::TempDir();
  auto writer = OutputWriter::Open(dir, "clip.mp4", 105, 68);
  ASSERT_TRUE(writer) << writer.error().ToString();
  TrackingRow player = Row(0, 7, Role::kPlayer, 300);
  player.team = "A";
  player.x_m = 60.0;
  player.y_m = 20.0;
  const TrackingRow ball = Row(0, 9, Role::kBall, 500);
  const cv::Matx33d h(2, 0, 10, 0, 2, 20, 0, 0, 1);
  ASSERT_TRUE(writer->WriteFrame({0, 0.0, true, true, 0.8, h}, {player, ball}));
  ASSERT_TRUE(writer->WriteFrame({1, 40.0, false, false, -1, std::nullopt}, {}));
  TrackingRow later = Row(2, 7, Role::kGoalkeeper, 310);
  ASSERT_TRUE(writer->WriteFrame({2, 80.0, false, false, -1, std::nullopt}, {later}));
  ASSERT_TRUE(writer->Close());
  EXPECT_EQ(writer->rows_written(), 3);

  std::string frames_csv = FormatFrameRecordHeader();
  frames_csv += FormatFrameRecord({0, 0.0, true, true, 0.8, h});
  frames_csv += FormatFrameRecord({1, 40.0, false, false, -1, std::nullopt});
  frames_csv += FormatFrameRecord({2, 80.0, false, false, -1, std::nullopt});
  WriteText(dir / "frames.csv", frames_csv);
  auto reader = TrackingStreamReader::Open(dir / "frames.csv", dir / "tracks.csv");
  ASSERT_TRUE(reader) << reader.error().ToString();
  auto first = reader->Next();
  ASSERT_TRUE(first && *first) << (first ? "" : first.error().ToString());
  EXPECT_EQ((*first)->first.frame, 0);
  EXPECT_TRUE((*first)->first.cut);
  ASSERT_TRUE((*first)->first.image_from_pitch);
  EXPECT_DOUBLE_EQ((*(*first)->first.image_from_pitch)(1, 2), 20.0);
  ASSERT_EQ((*first)->second.size(), 2u);
  EXPECT_EQ((*first)->second[0].track_id, 7);
  EXPECT_EQ((*first)->second[0].team, "A");
  EXPECT_NEAR(*(*first)->second[0].x_m, 60.0, 1e-6);
  auto second = reader->Next();
  ASSERT_TRUE(second && *second);
  EXPECT_EQ((*second)->first.frame, 1);
  EXPECT_FALSE((*second)->first.image_from_pitch);
  EXPECT_TRUE((*second)->second.empty());
  auto third = reader->Next();
  ASSERT_TRUE(third && *third);
  ASSERT_EQ((*third)->second.size(), 1u);
  EXPECT_EQ((*third)->second[0].role, Role::kGoalkeeper);
  auto end = reader->Next();
  ASSERT_TRUE(end);
  EXPECT_FALSE(*end);

  auto mot = ReadMotFile(dir / "mot_results.txt");
  ASSERT_TRUE(mot) << mot.error().ToString();
  ASSERT_EQ(mot->size(), 3u);
  EXPECT_EQ((*mot)[0].frame, 1);  // MOTChallenge frames are 1-based.
  EXPECT_EQ((*mot)[2].frame, 3);
  EXPECT_EQ((*mot)[0].id, 7);

  auto gsr = ReadJsonFile(dir / "soccernet_gsr.json");
  ASSERT_TRUE(gsr) << gsr.error().ToString();
  EXPECT_EQ((*gsr)["info"]["name"], "clip.mp4");
  ASSERT_EQ((*gsr)["images"].size(), 3u);
  EXPECT_EQ((*gsr)["images"][0]["image_id"], "1");
  EXPECT_EQ((*gsr)["images"][0]["file_name"], "000001.jpg");
  EXPECT_EQ((*gsr)["images"][1]["calibrated"], false);
  const auto& annotations = (*gsr)["annotations"];
  ASSERT_EQ(annotations.size(), 3u);
  EXPECT_EQ(annotations[0]["category_id"], 1);
  EXPECT_EQ(annotations[1]["category_id"], 4);
  EXPECT_EQ(annotations[2]["category_id"], 2);
  EXPECT_EQ(annotations[2]["image_id"], "3");
  // 60 m along, 20 m across a 105 x 68 pitch: 7.5 m right of the centre
  // spot, 14 m up (towards the far touchline).
  EXPECT_NEAR(annotations[0]["bbox_pitch"]["x_bottom_middle"].get<double>(), 7.5, 1e-9);
  EXPECT_NEAR(annotations[0]["bbox_pitch"]["y_bottom_middle"].get<double>(), 14.0, 1e-9);
  EXPECT_TRUE(annotations[1]["bbox_pitch"].is_null());
  EXPECT_EQ(annotations[0]["attributes"]["team"], "A");
  EXPECT_DOUBLE_EQ(annotations[0]["bbox_image"]["x_center"].get<double>(), 310.0);
  // The streamed parts are gone once the JSON is assembled.
  EXPECT_FALSE(std::filesystem::exists(dir / "soccernet_gsr.images.part"));
  EXPECT_FALSE(std::filesystem::exists(dir / "soccernet_gsr.annotations.part"));
}

// A frame without rows still closes into valid JSON (empty arrays).
TEST(TrackingOutputs, NoRowsGiveValidEmptyJson) {
  const auto dir = testing::TempDir();
  auto writer = OutputWriter::Open(dir, "empty.mp4", 105, 68);
  ASSERT_TRUE(writer);
  ASSERT_TRUE(writer->Close());
  auto gsr = ReadJsonFile(dir / "soccernet_gsr.json");
  ASSERT_TRUE(gsr) << gsr.error().ToString();
  EXPECT_TRUE((*gsr)["images"].empty());
  EXPECT_TRUE((*gsr)["annotations"].empty());
}

TEST(TrackingOutputs, BadFilesAreErrorsNamingFileAndLine) {
  const auto dir = testing::TempDir();
  const std::string tracks =
      FormatTrackingCsvHeader() + FormatTrackingCsvRow(Row(0, 1, Role::kPlayer, 5));
  WriteText(dir / "tracks.csv", tracks);

  auto missing = TrackingStreamReader::Open(dir / "nope.csv", dir / "tracks.csv");
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("nope.csv"), std::string::npos);

  WriteText(dir / "frames.csv", "frame,time\n0,0\n");
  auto header = TrackingStreamReader::Open(dir / "frames.csv", dir / "tracks.csv");
  ASSERT_FALSE(header);
  EXPECT_NE(header.error().message.find("frames.csv:1"), std::string::npos)
      << header.error().message;

  WriteText(dir / "frames.csv", FormatFrameRecordHeader() + "0,0.000,0,1,0.5,1;2;3\n");
  auto reader = TrackingStreamReader::Open(dir / "frames.csv", dir / "tracks.csv");
  ASSERT_TRUE(reader);
  auto bad = reader->Next();
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("frames.csv:2"), std::string::npos) << bad.error().message;
  EXPECT_NE(bad.error().message.find("image_from_pitch"), std::string::npos);

  // A row of frame 0 after frame 1's record: tracks.csv is out of order.
  WriteText(dir / "frames.csv", FormatFrameRecordHeader() + "1,40.000,0,0,-1.0000,\n");
  auto order = TrackingStreamReader::Open(dir / "frames.csv", dir / "tracks.csv");
  ASSERT_TRUE(order);
  auto out_of_order = order->Next();
  ASSERT_FALSE(out_of_order);
  EXPECT_NE(out_of_order.error().message.find("out of order"), std::string::npos);

  auto unwritable = OutputWriter::Open(dir / "no" / "such" / "dir", "x", 105, 68);
  ASSERT_FALSE(unwritable);
  EXPECT_NE(unwritable.error().message.find("tracks.csv"), std::string::npos);
}

}  // namespace
}  // namespace touchline
