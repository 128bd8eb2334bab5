#include "touchline/video/frame_source.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "touchline/testing/test_data.h"
#include "touchline/video/video_writer.h"

namespace touchline {
namespace {

namespace fs = std::filesystem;

// Runs an ffmpeg command line; the test fails when ffmpeg is missing.
void RunFfmpeg(const std::string& args) {
  const std::string command = "ffmpeg -nostdin -hide_banner -loglevel error -y " + args;
  ASSERT_EQ(std::system(command.c_str()), 0) << "ffmpeg failed (is it installed?): " << command;
}

std::vector<Frame> ReadAll(FrameSource& source) {
  std::vector<Frame> frames;
  while (true) {
    auto next = source.Next();
    EXPECT_TRUE(next.has_value()) << next.error().ToString();
    if (!next || !next->has_value()) break;
    frames.push_back(std::move(**next));
  }
  return frames;
}

Result<std::unique_ptr<FrameSource>> OpenUri(const fs::path& uri) {
  FrameSourceOptions options;
  options.uri = uri.string();
  return FrameSource::Create(options);
}

TEST(FrameSource, NominalWrittenVideoHasCountAndTimestamps) {
  const fs::path dir = testing::TempDir();
  const fs::path file = dir / "written.mp4";
  {
    auto writer = VideoWriter::Open(file, cv::Size(64, 48), {.codec = "mp4v", .fps = 25.0});
    ASSERT_TRUE(writer.has_value()) << writer.error().ToString();
    for (int i = 0; i < 12; ++i) {
      cv::Mat image(48, 64, CV_8UC3, cv::Scalar(10 * i, 100, 200));
      ASSERT_TRUE(writer->Write(image).has_value());
    }
    ASSERT_TRUE(writer->Close().has_value());
    EXPECT_EQ(writer->frames_written(), 12);
  }
  auto source = OpenUri(file);
  ASSERT_TRUE(source.has_value()) << source.error().ToString();
  EXPECT_EQ((*source)->Info().kind, FrameSourceKind::kVideoFile);
  EXPECT_EQ((*source)->Info().width_px, 64);
  EXPECT_EQ((*source)->Info().height_px, 48);
  EXPECT_NEAR((*source)->Info().fps, 25.0, 1e-6);
  EXPECT_EQ((*source)->Info().frame_count, 12);
  const auto frames = ReadAll(**source);
  ASSERT_EQ(frames.size(), 12u);
  for (size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i].index, static_cast<frame_index_t>(i));
    EXPECT_NEAR(frames[i].time_ms, 40.0 * i, 1e-6);
    EXPECT_EQ(frames[i].image.type(), CV_8UC3);
  }
}

TEST(FrameSource, VariableFrameRateKeepsRealTimestamps) {
  const fs::path file = testing::TempDir() / "vfr.mkv";
  // Frames 0..4 every 100 ms, then every 300 ms: a clock that index * fps
  // cannot reproduce (multiples of the encoder's 100 ms time base, so no
  // rounding). Matroska declares no frame count, so this also checks that the
  // estimated count (duration x fps) is not mistaken for truncation.
  RunFfmpeg(fmt::format(
      "-f lavfi -i testsrc=size=64x48:rate=10 -frames:v 10 "
      "-vf \"setpts='if(lt(N,5),N,3*N-8)/(10*TB)'\" -fps_mode passthrough "
      "-c:v mpeg4 {}",
      file.string()));
  auto source = OpenUri(file);
  ASSERT_TRUE(source.has_value()) << source.error().ToString();
  const auto frames = ReadAll(**source);
  ASSERT_EQ(frames.size(), 10u);
  const double expected_ms[] = {0, 100, 200, 300, 400, 700, 1000, 1300, 1600, 1900};
  for (size_t i = 0; i < frames.size(); ++i) {
    EXPECT_NEAR(frames[i].time_ms, expected_ms[i], 1.0) << "frame " << i;
  }
}

// A truncated file gives the frames that decode and says so; one cut so
// short that its header is gone is an error naming the file.
TEST(FrameSource, TruncatedVideoGivesWhatDecodes) {
  const fs::path dir = testing::TempDir();
  const fs::path good = dir / "good.mp4";
  RunFfmpeg(fmt::format(
      "-f lavfi -i testsrc=size=160x120:rate=25 -frames:v 50 -c:v mpeg4 -movflags +faststart {}",
      good.string()));
  std::ifstream in(good, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 1000u);
  const fs::path half = dir / "cut50.mp4";
  std::ofstream(half, std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  auto source = OpenUri(half);
  ASSERT_TRUE(source.has_value()) << source.error().ToString();
  const auto frames = ReadAll(**source);
  EXPECT_GT(frames.size(), 10u);
  EXPECT_LT(frames.size(), 40u);
  EXPECT_TRUE((*source)->Report().truncated);
  for (size_t i = 1; i < frames.size(); ++i) EXPECT_GT(frames[i].time_ms, frames[i - 1].time_ms);

  const fs::path stub = dir / "cut2.mp4";
  std::ofstream(stub, std::ios::binary)
      .write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 50));
  std::string message;
  auto opened = OpenUri(stub);
  if (!opened) {
    message = opened.error().ToString();
  } else {
    while (true) {
      auto next = (*opened)->Next();
      if (!next) {
        message = next.error().ToString();
        break;
      }
      if (!next->has_value()) break;
    }
  }
  EXPECT_NE(message.find(stub.string()), std::string::npos)
      << "expected an error naming the file, got '" << message << "'";
}

TEST(FrameSource, InvalidInputGarbageFileAndMissingFile) {
  const fs::path dir = testing::TempDir();
  const fs::path garbage = dir / "garbage.mp4";
  std::ofstream(garbage) << std::string(4096, 'x');
  auto source = OpenUri(garbage);
  ASSERT_FALSE(source.has_value());
  EXPECT_NE(source.error().message.find("garbage.mp4"), std::string::npos);

  auto missing = OpenUri(dir / "missing.mp4");
  ASSERT_FALSE(missing.has_value());
  EXPECT_EQ(missing.error().code, ErrorCode::kNotFound);
}

TEST(FrameSource, InvalidInputEmptyFolder) {
  auto source = OpenUri(testing::TempDir());
  ASSERT_FALSE(source.has_value());
  EXPECT_EQ(source.error().code, ErrorCode::kNotFound);
  EXPECT_NE(source.error().message.find("no image files"), std::string::npos);
}

TEST(FrameSource, NominalImageFolderNaturalOrderAndFolderFps) {
  const fs::path dir = testing::TempDir();
  for (int i : {10, 2, 1}) {
    cv::Mat image(20, 30, CV_8UC3, cv::Scalar(i, i, i));
    ASSERT_TRUE(cv::imwrite((dir / fmt::format("frame{}.png", i)).string(), image));
  }
  std::ofstream(dir / "notes.txt") << "not an image";
  FrameSourceOptions options;
  options.uri = dir.string();
  options.folder_fps = 10.0;
  auto source = FrameSource::Create(options);
  ASSERT_TRUE(source.has_value()) << source.error().ToString();
  EXPECT_EQ((*source)->Info().kind, FrameSourceKind::kImageFolder);
  EXPECT_EQ((*source)->Info().frame_count, 3);
  const auto frames = ReadAll(**source);
  ASSERT_EQ(frames.size(), 3u);
  const int expected_value[] = {1, 2, 10};
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(frames[i].image.at<cv::Vec3b>(0, 0)[0], expected_value[i]);
    EXPECT_NEAR(frames[i].time_ms, 100.0 * i, 1e-9);
  }
}

TEST(FrameSource, CorruptImagesInFolderAreSkippedAndCounted) {
  const fs::path dir = testing::TempDir();
  // a1 corrupt before the first good image, a3 garbage, a4 a truncated PNG
  // (the first 40 bytes of a real one), a5 empty.
  std::ofstream(dir / "a1.png") << "not a png";
  for (int i : {2, 6}) {
    ASSERT_TRUE(cv::imwrite((dir / fmt::format("a{}.png", i)).string(),
                            cv::Mat(8, 8, CV_8UC3, cv::Scalar(i, i, i))));
  }
  std::ofstream(dir / "a3.jpg") << std::string(2000, '\x17');
  {
    std::ifstream good(dir / "a2.png", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(good)), std::istreambuf_iterator<char>());
    std::ofstream(dir / "a4.png", std::ios::binary) << bytes.substr(0, 40);
  }
  std::ofstream(dir / "a5.png");
  FrameSourceOptions options;
  options.uri = dir.string();
  options.folder_fps = 10.0;
  auto source = FrameSource::Create(options);
  ASSERT_TRUE(source.has_value()) << source.error().ToString();
  EXPECT_EQ((*source)->Info().width_px, 8);
  const auto frames = ReadAll(**source);
  ASSERT_EQ(frames.size(), 2u);
  // Frames are numbered as decoded; times keep the images' places in the
  // folder (a2 is the second file, a6 the sixth).
  EXPECT_EQ(frames[0].index, 0);
  EXPECT_EQ(frames[1].index, 1);
  EXPECT_EQ(frames[0].image.at<cv::Vec3b>(0, 0)[0], 2);
  EXPECT_EQ(frames[1].image.at<cv::Vec3b>(0, 0)[0], 6);
  EXPECT_NEAR(frames[0].time_ms, 100.0, 1e-9);
  EXPECT_NEAR(frames[1].time_ms, 500.0, 1e-9);
  EXPECT_EQ((*source)->Report().decode_errors, 4);
}

TEST(FrameSource, InvalidInputFolderWithoutADecodableImage) {
  const fs::path dir = testing::TempDir();
  std::ofstream(dir / "a1.png") << "not a png";
  std::ofstream(dir / "a2.jpg") << "not a jpeg";
  auto source = OpenUri(dir);
  ASSERT_FALSE(source.has_value());
  EXPECT_EQ(source.error().code, ErrorCode::kParse);
  EXPECT_NE(source.error().message.find("none of its 2 image files could be decoded"),
            std::string::npos)
      << source.error().message;
  EXPECT_NE(source.error().message.find("a2.jpg"), std::string::npos) << source.error().message;
}

TEST(FrameSource, InvalidInputCorruptSingleImageNamesFile) {
  const fs::path file = testing::TempDir() / "broken.png";
  std::ofstream(file) << "not a png";
  auto source = OpenUri(file);
  ASSERT_FALSE(source.has_value());
  EXPECT_NE(source.error().message.find("broken.png"), std::string::npos);
}

TEST(FrameSource, NominalSingleImage) {
  const fs::path file = testing::TempDir() / "one.jpg";
  ASSERT_TRUE(cv::imwrite(file.string(), cv::Mat(10, 12, CV_8UC3, cv::Scalar(5, 6, 7))));
  auto source = OpenUri(file);
  ASSERT_TRUE(source.has_value()) << source.error().ToString();
  EXPECT_EQ((*source)->Info().kind, FrameSourceKind::kImage);
  const auto frames = ReadAll(**source);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].time_ms, 0.0);
  EXPECT_EQ(frames[0].image.cols, 12);
}

TEST(FrameSource, RealHevcWideCamera) {
  const fs::path file = testing::RequireData("soccertrack-wide-cameras/left_camera.mp4");
  auto source = OpenUri(file);
  ASSERT_TRUE(source.has_value()) << source.error().ToString();
  EXPECT_EQ((*source)->Info().width_px, 3072);
  EXPECT_EQ((*source)->Info().height_px, 1728);
  EXPECT_EQ((*source)->Info().frame_count, 250);  // ffprobe nb_frames (SOURCES.md).
  for (int i = 0; i < 3; ++i) {
    auto frame = (*source)->Next();
    ASSERT_TRUE(frame.has_value()) << frame.error().ToString();
    ASSERT_TRUE(frame->has_value());
    EXPECT_EQ((*frame)->image.cols, 3072);
    EXPECT_NEAR((*frame)->time_ms, 40.0 * i, 0.5);
    // A decoded wide shot is not flat: a failed decode would give a constant image.
    cv::Scalar mean, stddev;
    cv::meanStdDev((*frame)->image, mean, stddev);
    EXPECT_GT(stddev[0], 10.0);
  }
}

TEST(FrameSource, RealBroadcastClipAllFrames) {
  const fs::path file = testing::RequireData("videos/dfl-bundesliga-08fd33_4/08fd33_4.mp4");
  auto source = OpenUri(file);
  ASSERT_TRUE(source.has_value()) << source.error().ToString();
  EXPECT_EQ((*source)->Info().width_px, 848);
  EXPECT_EQ((*source)->Info().height_px, 478);
  EXPECT_NEAR((*source)->Info().fps, 25.0, 0.1);  // Container average, 25.02.
  const auto frames = ReadAll(**source);
  ASSERT_EQ(frames.size(), 169u);  // ffprobe: 169 frames, 6.75 s (SOURCES.md).
  EXPECT_NEAR(frames.back().time_ms, 168 * 40.0, 0.5);
}

TEST(FrameSourceOptions, InvalidInput) {
  FrameSourceOptions options;
  EXPECT_FALSE(options.Validate().has_value());
  options.uri = "x.mp4";
  options.folder_fps = 0;
  auto status = options.Validate();
  ASSERT_FALSE(status.has_value());
  EXPECT_NE(status.error().message.find("folder_fps"), std::string::npos);
}

TEST(FrameSourceKind, RoundTrip) {
  for (auto k : {FrameSourceKind::kAuto, FrameSourceKind::kVideoFile, FrameSourceKind::kStream,
                 FrameSourceKind::kImageFolder, FrameSourceKind::kImage}) {
    EXPECT_EQ(FrameSourceKindFromString(ToString(k)).value(), k);
  }
  EXPECT_FALSE(FrameSourceKindFromString("tape").has_value());
}

TEST(NaturalLess, Nominal) {
  EXPECT_TRUE(NaturalLess("frame2.png", "frame10.png"));
  EXPECT_FALSE(NaturalLess("frame10.png", "frame2.png"));
  EXPECT_TRUE(NaturalLess("a", "b"));
  EXPECT_TRUE(NaturalLess("img", "img1"));
  EXPECT_TRUE(NaturalLess("f002", "f10"));
  EXPECT_FALSE(NaturalLess("x", "x"));
  // Digit runs longer than any integer type still compare correctly.
  EXPECT_TRUE(NaturalLess("n99999999999999999999998", "n99999999999999999999999"));
}

TEST(VideoWriter, InvalidInput) {
  const fs::path dir = testing::TempDir();
  EXPECT_FALSE(VideoWriter::Open(dir / "a.mp4", cv::Size(0, 10)).has_value());
  auto bad_codec = VideoWriter::Open(dir / "b.mp4", cv::Size(64, 48), {.codec = "toolong"});
  ASSERT_FALSE(bad_codec.has_value());
  EXPECT_NE(bad_codec.error().message.find("codec"), std::string::npos);
  auto writer = VideoWriter::Open(dir / "c.mp4", cv::Size(64, 48));
  ASSERT_TRUE(writer.has_value()) << writer.error().ToString();
  auto wrong_size = writer->Write(cv::Mat(10, 10, CV_8UC3));
  ASSERT_FALSE(wrong_size.has_value());
  EXPECT_NE(wrong_size.error().message.find("64x48"), std::string::npos);
}

}  // namespace
}  // namespace touchline
