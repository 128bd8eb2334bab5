// The seek proxy on short generated videos: one keyframe per GOP of 5, the
// same frame count, every frame's PTS of the original in the index (also
// when the original starts late), reuse while the original is unchanged,
// and bad input.
#include "touchline/tagging/seek_proxy.h"

#include <gtest/gtest.h>

#include "touchline/tagging/internal/process.h"
#include "touchline/testing/test_data.h"
#include "touchline/util/file.h"
#include "touchline/util/json.h"
#include "touchline/util/strings.h"

namespace touchline::tagging {
namespace {

// 4 s, 25 fps, one keyframe every 50 frames, starting at `offset_s`.
std::filesystem::path MakeVideo(const std::filesystem::path& dir, const std::string& name, double offset_s) {
  auto path = dir / name;
  auto r = internal::RunProcess({"ffmpeg", "-hide_banner", "-loglevel", "error", "-y", "-f", "lavfi", "-i",
                                 "testsrc=duration=4:size=160x120:rate=25", "-c:v", "libx264", "-g", "50",
                                 "-pix_fmt", "yuv420p", "-output_ts_offset", std::to_string(offset_s),
                                 path.string()});
  EXPECT_TRUE(r && r->exit_code == 0) << (r ? r->err : r.error().ToString());
  return path;
}

int KeyframesOf(const std::filesystem::path& file) {
  auto r = internal::RunProcess({"ffprobe", "-v", "error", "-select_streams", "v:0", "-show_entries",
                                 "packet=flags", "-of", "csv=p=0", file.string()});
  EXPECT_TRUE(r && r->exit_code == 0);
  int keys = 0;
  for (const auto& line : Split(r ? r->out : "", '\n')) keys += line.find('K') != std::string::npos;
  return keys;
}

TEST(SeekProxy, Nominal) {
  auto dir = testing::TempDir();
  const auto video = MakeVideo(dir, "late start.mp4", 0.3);
  auto made = MakeSeekProxy(video, SeekProxyOptions{});
  ASSERT_TRUE(made) << made.error().ToString();
  EXPECT_FALSE(made->reused);
  EXPECT_EQ(made->frames, 100);
  EXPECT_EQ(made->proxy, SeekProxyPath(video));
  EXPECT_EQ(KeyframesOf(made->proxy), 20);  // 100 frames / GOP 5.
  auto index = ParseJson(*ReadFileToString(made->index), "index");
  ASSERT_TRUE(index);
  const auto& source = (*index)["source_pts_ms"];
  const auto& proxy = (*index)["proxy_pts_ms"];
  ASSERT_EQ(source.size(), 100u);
  ASSERT_EQ(proxy.size(), 100u);
  for (int i = 0; i < 100; ++i) EXPECT_DOUBLE_EQ(source[i].get<double>(), 300.0 + 40.0 * i) << i;
  EXPECT_TRUE(SeekProxyIsCurrent(video));
  auto again = MakeSeekProxy(video, SeekProxyOptions{});
  ASSERT_TRUE(again);
  EXPECT_TRUE(again->reused);
  // A rewritten original makes the proxy stale.
  MakeVideo(dir, "late start.mp4", 0.0);
  EXPECT_FALSE(SeekProxyIsCurrent(video));
}

TEST(SeekProxy, InvalidInput) {
  auto dir = testing::TempDir();
  auto missing = MakeSeekProxy(dir / "none.mp4", SeekProxyOptions{});
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().message.find("none.mp4"), std::string::npos);
  ASSERT_TRUE(WriteFileAtomic(dir / "text.mp4", "not a video"));
  auto text = MakeSeekProxy(dir / "text.mp4", SeekProxyOptions{});
  ASSERT_FALSE(text);
  EXPECT_NE(text.error().message.find("text.mp4"), std::string::npos);
  EXPECT_FALSE(SeekProxyIsCurrent(dir / "text.mp4"));
  SeekProxyOptions bad;
  bad.gop_frames = 0;
  EXPECT_FALSE(bad.Validate());
}

}  // namespace
}  // namespace touchline::tagging
