// `analyze` on an image folder with undecodable images among good ones
// (doc/concepts.md, "Time"): the run completes, summary.json counts the
// skipped images in decode_errors, and the frames that decoded keep the
// times of their places in the folder. Detections come from a file, so no
// detector runs.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <vector>

#include "touchline/detect/detections_file.h"
#include "touchline/pipeline/analyze.h"
#include "touchline/testing/test_data.h"
#include "touchline/track/tracking_table.h"
#include "touchline/util/json.h"

namespace touchline {
namespace {

namespace fs = std::filesystem;

TEST(AnalyzeImageFolder, CorruptImagesAreSkippedAndCounted) {
  const fs::path dir = testing::TempDir();
  const fs::path images = dir / "frames";
  fs::create_directories(images);
  // 12 images, 320x180, a person-sized block drifting right; 4 and 9 are
  // not images (garbage bytes, an empty file).
  constexpr int kFiles = 12;
  const std::set<int> broken = {4, 9};
  for (int i = 0; i < kFiles; ++i) {
    const fs::path file = images / fmt::format("img{:03}.jpg", i);
    if (i == 4) {
      std::ofstream(file, std::ios::binary) << std::string(3000, '\x5a');
    } else if (i == 9) {
      std::ofstream(file, std::ios::binary);
    } else {
      cv::Mat image(180, 320, CV_8UC3, cv::Scalar(40, 140, 40));
      cv::rectangle(image, cv::Rect(60 + 2 * i, 70, 14, 40), cv::Scalar(200, 200, 200), cv::FILLED);
      ASSERT_TRUE(cv::imwrite(file.string(), image));
    }
  }
  // One detection line per frame that decodes (frames count decoded images).
  std::vector<FrameDetections> all;
  for (int f = 0; f < kFiles - static_cast<int>(broken.size()); ++f) {
    FrameDetections fd;
    fd.frame = f;
    fd.width_px = 320;
    fd.height_px = 180;
    fd.detections.push_back({Box{60.0 + 2 * f, 70, 14, 40}, 0.9f, Role::kPerson, 0});
    all.push_back(fd);
  }
  ASSERT_TRUE(WriteDetectionsFile(dir / "detections.jsonl", all));

  AnalyzeOptions o;
  o.video = images.string();
  o.out_dir = (dir / "out").string();
  o.detections = (dir / "detections.jsonl").string();
  o.auto_calibration = false;
  o.write_videos = false;
  o.team_fit_samples = 5;
  o.team_fit_min_frames = 3;
  const auto summary = RunAnalyze(o);
  ASSERT_TRUE(summary) << summary.error().ToString();

  const auto json = ReadJsonFile(dir / "out" / "summary.json");
  ASSERT_TRUE(json) << json.error().ToString();
  EXPECT_EQ((*json)["status"], "complete");
  EXPECT_EQ((*json)["decode_errors"], 2);
  EXPECT_EQ((*json)["frames"], kFiles - 2);
  // Frame times follow the files' places at the default 25 fps: the frame
  // after the first broken image (file 5) is at 200 ms, not 160 ms.
  const auto rows = ReadTrackingCsv(dir / "out" / "tracks.csv");
  ASSERT_TRUE(rows) << rows.error().ToString();
  std::set<double> times;
  for (const auto& r : *rows) times.insert(r.time_ms);
  std::set<double> expected;
  for (int i = 0; i < kFiles; ++i) {
    if (!broken.contains(i)) expected.insert(i * 40.0);
  }
  // Every row lies on a decoded image's time (none at 160 or 360 ms), and the
  // rows go on after each broken image.
  for (double t : times) EXPECT_TRUE(expected.contains(t)) << "row at " << t << " ms";
  EXPECT_TRUE(times.contains(200.0));
  EXPECT_TRUE(times.contains(400.0));
}

}  // namespace
}  // namespace touchline
