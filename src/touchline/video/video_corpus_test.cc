// The robustness corpus (scripts/make_video_corpus.sh) read by FrameSource:
// every broken or unusual file either gives its frames with strictly
// increasing, repaired times and the right counts, or a clear error naming
// the file and the problem. The same files through `analyze` are in
// pipeline/analyze_corpus_test.cc.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "touchline/testing/test_data.h"
#include "touchline/video/frame_source.h"

namespace touchline {
namespace {

namespace fs = std::filesystem;

struct Decoded {
  VideoInfo info;
  std::vector<double> times_ms;
  std::vector<cv::Size> sizes;
  DecodeReport report;
};

Decoded Decode(const std::string& name) {
  const fs::path file = testing::VideoCorpusDir() / name;
  Decoded d;
  FrameSourceOptions options;
  options.uri = file.string();
  auto source = FrameSource::Create(options);
  EXPECT_TRUE(source.has_value()) << source.error().ToString();
  if (!source) return d;
  d.info = (*source)->Info();
  while (true) {
    auto next = (*source)->Next();
    EXPECT_TRUE(next.has_value()) << next.error().ToString();
    if (!next || !next->has_value()) break;
    d.times_ms.push_back((*next)->time_ms);
    d.sizes.push_back((*next)->image.size());
  }
  d.report = (*source)->Report();
  for (size_t i = 1; i < d.times_ms.size(); ++i) {
    EXPECT_GT(d.times_ms[i], d.times_ms[i - 1]) << name << " frame " << i;
  }
  return d;
}

// Frame i at i * step_ms (the clips' true clock), within the container's
// millisecond rounding.
void ExpectSteady(const Decoded& d, size_t frames, double step_ms) {
  ASSERT_EQ(d.times_ms.size(), frames);
  for (size_t i = 0; i < frames; ++i) EXPECT_NEAR(d.times_ms[i], i * step_ms, 0.5) << "frame " << i;
}

std::string OpenError(const std::string& name) {
  FrameSourceOptions options;
  options.uri = (testing::VideoCorpusDir() / name).string();
  auto source = FrameSource::Create(options);
  if (!source) return source.error().message;
  while (true) {
    auto next = (*source)->Next();
    if (!next) return next.error().message;
    if (!next->has_value()) return "";
  }
}

// The reproduction: OpenCV reports 0 ms for frames 167 and 168 of
// the libx264 re-encode of the DFL clip.
TEST(VideoCorpus, ZeroTimestampsAtTheEnd) {
  const Decoded d = Decode("pts_zero_end.mp4");
  ExpectSteady(d, 169, 40.0);
  EXPECT_EQ(d.report.timestamp_repairs[TimestampRepairKind::kZero], 2);
  EXPECT_EQ(d.report.timestamp_repairs.total(), 2);
  EXPECT_EQ(d.report.decode_errors, 0);
  EXPECT_FALSE(d.report.truncated);
}

TEST(VideoCorpus, RepeatedTimestampAtTheEnd) {
  const Decoded d = Decode("pts_repeated_end.mkv");
  ExpectSteady(d, 12, 40.0);
  EXPECT_EQ(d.report.timestamp_repairs[TimestampRepairKind::kRepeated], 1);
  EXPECT_EQ(d.report.timestamp_repairs.total(), 1);
  EXPECT_FALSE(d.report.truncated);
}

TEST(VideoCorpus, RepeatedTimestampInTheMiddle) {
  const Decoded d = Decode("pts_repeated_mid.mkv");
  ExpectSteady(d, 12, 40.0);
  EXPECT_EQ(d.report.timestamp_repairs[TimestampRepairKind::kRepeated], 1);
  EXPECT_EQ(d.report.timestamp_repairs.total(), 1);
}

// Two recordings concatenated: the clock restarts at 0 half-way. One repair,
// and the second part keeps its 40 ms steps from there. MPEG-TS also
// declares its 90 kHz clock as the frame rate, which is not used.
TEST(VideoCorpus, ZeroTimestampInTheMiddleRestartsTheClock) {
  const Decoded d = Decode("pts_reset_mid.ts");
  ExpectSteady(d, 16, 40.0);
  EXPECT_EQ(d.report.timestamp_repairs[TimestampRepairKind::kZero], 1);
  EXPECT_EQ(d.report.timestamp_repairs.total(), 1);
  EXPECT_EQ(d.info.fps, 0.0);
  EXPECT_EQ(d.info.frame_count, -1);
  EXPECT_FALSE(d.report.truncated);
}

TEST(VideoCorpus, ForwardJumpInTheMiddle) {
  const Decoded d = Decode("pts_jump_mid.ts");
  ExpectSteady(d, 16, 40.0);
  EXPECT_EQ(d.report.timestamp_repairs[TimestampRepairKind::kJump], 1);
  EXPECT_EQ(d.report.timestamp_repairs.total(), 1);
  EXPECT_FALSE(d.report.truncated);
}

TEST(VideoCorpus, VariableFrameRateKept) {
  const Decoded d = Decode("vfr.mkv");
  const std::vector<double> expected = {0, 40, 80, 120, 160, 200, 240, 360, 480, 600, 720, 840};
  ASSERT_EQ(d.times_ms.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) EXPECT_NEAR(d.times_ms[i], expected[i], 0.5);
  EXPECT_EQ(d.report.timestamp_repairs.total(), 0);
}

// 12.5 fps timestamps in a container that declares 25 fps (and so a frame
// count twice too high): times follow the timestamps, and the short count
// is not mistaken for truncation.
TEST(VideoCorpus, WrongContainerRateAndFrameCount) {
  const Decoded d = Decode("wrong_rate.mkv");
  EXPECT_NEAR(d.info.fps, 25.0, 1e-6);
  EXPECT_GT(d.info.frame_count, 20);
  ExpectSteady(d, 12, 80.0);
  EXPECT_EQ(d.report.timestamp_repairs.total(), 0);
  EXPECT_FALSE(d.report.truncated);
}

TEST(VideoCorpus, TruncatedFileGivesTheFramesBeforeTheCut) {
  const Decoded d = Decode("truncated.mp4");
  EXPECT_EQ(d.info.frame_count, 25);
  EXPECT_GE(d.times_ms.size(), 10u);
  EXPECT_LT(d.times_ms.size(), 20u);
  EXPECT_TRUE(d.report.truncated);
  // Frame i keeps time 40 i ms up to the cut, the last decoded ones repaired.
  for (size_t i = 0; i < d.times_ms.size(); ++i) EXPECT_NEAR(d.times_ms[i], 40.0 * i, 0.5);
}

// 4000 bytes overwritten a third of the way in: the frames whose packets
// were hit fail to decode and are skipped; the rest keep their own times,
// so the hole stays visible in the clock.
TEST(VideoCorpus, CorruptBytesInTheMiddleSkipFrames) {
  const Decoded d = Decode("corrupt_mid.mp4");
  EXPECT_GE(d.report.decode_errors, 1);
  EXPECT_EQ(static_cast<long long>(d.times_ms.size()) + d.report.decode_errors, 25);
  EXPECT_FALSE(d.report.truncated);
  ASSERT_GE(d.times_ms.size(), 10u);
  EXPECT_NEAR(d.times_ms.back(), 24 * 40.0, 0.5);
  bool hole = false;
  for (size_t i = 1; i < d.times_ms.size(); ++i) hole |= d.times_ms[i] - d.times_ms[i - 1] > 60;
  EXPECT_TRUE(hole);
}

TEST(VideoCorpus, OddSizes) {
  for (const auto& [name, size] :
       std::vector<std::pair<std::string, cv::Size>>{{"size_853x480.mp4", {853, 480}},
                                                     {"size_1x1.mp4", {1, 1}},
                                                     {"size_7680x128.mp4", {7680, 128}}}) {
    SCOPED_TRACE(name);
    const Decoded d = Decode(name);
    EXPECT_EQ(d.info.width_px, size.width);
    EXPECT_EQ(d.info.height_px, size.height);
    ASSERT_EQ(d.sizes.size(), 6u);
    for (const auto& s : d.sizes) EXPECT_EQ(s, size);
    ExpectSteady(d, 6, 40.0);
  }
}

// A phone video's display matrix: frames come upright (OpenCV applies the
// rotation), and the size reported up front is the rotated one.
TEST(VideoCorpus, RotationMetadataIsApplied) {
  const Decoded d = Decode("rotated_90.mp4");
  EXPECT_EQ(d.info.width_px, 180);
  EXPECT_EQ(d.info.height_px, 320);
  ASSERT_EQ(d.sizes.size(), 6u);
  for (const auto& s : d.sizes) EXPECT_EQ(s, cv::Size(180, 320));
}

// Interlaced MPEG-2: decoded as full frames (fields woven, not
// deinterlaced), at an even rate up to Matroska's millisecond rounding.
TEST(VideoCorpus, InterlacedDecodesAsFrames) {
  const Decoded d = Decode("interlaced.mkv");
  ASSERT_EQ(d.sizes.size(), 12u);
  EXPECT_EQ(d.sizes[0], cv::Size(320, 180));
  const double step_ms = d.times_ms.back() / 11;
  EXPECT_GT(step_ms, 70.0);
  for (size_t i = 0; i < d.times_ms.size(); ++i) EXPECT_NEAR(d.times_ms[i], step_ms * i, 1.0);
  EXPECT_EQ(d.report.timestamp_repairs.total(), 0);
}

TEST(VideoCorpus, InvalidInputAudioOnly) {
  const std::string message = OpenError("audio_only.mp4");
  EXPECT_NE(message.find("audio_only.mp4"), std::string::npos) << message;
  EXPECT_NE(message.find("no decodable video stream"), std::string::npos) << message;
}

TEST(VideoCorpus, InvalidInputZeroLength) {
  const std::string message = OpenError("zero_length.mp4");
  EXPECT_NE(message.find("zero_length.mp4"), std::string::npos) << message;
  EXPECT_NE(message.find("empty file (0 bytes)"), std::string::npos) << message;
}

TEST(VideoCorpus, InvalidInputTextFileWithAVideoName) {
  const std::string message = OpenError("not_video.mp4");
  EXPECT_NE(message.find("not_video.mp4"), std::string::npos) << message;
  EXPECT_NE(message.find("a text file, not a video"), std::string::npos) << message;
}

}  // namespace
}  // namespace touchline
