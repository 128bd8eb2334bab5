// Seek-friendly proxy of a match video for the web UI's frame stepping.
// Broadcast files have a keyframe every few seconds, so every frame step
// decodes up to a whole GOP (about 100 ms per step on a 10 s GOP even at
// 320x180, bench/RESULTS.md). The proxy is the same frames re-encoded with
// a keyframe every few frames and no B-frames, written beside the video as
// VIDEO.proxy.mp4, with VIDEO.proxy.json holding the presentation timestamp
// of every frame in the original and in the proxy, so the page maps proxy
// frame i to the original's PTS exactly (tags stay on the original's time).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "touchline/util/status.h"

namespace touchline::tagging {

struct SeekProxyOptions {
  // Keyframe interval of the proxy, frames: a step decodes at most this
  // many frames. 5 keeps a 90 min 720p proxy near the source's size.
  int gop_frames = 5;
  // Largest height of the proxy, px (the aspect ratio stays); 0: keep.
  int max_height_px = 720;
  std::string ffmpeg = "ffmpeg";
  std::string ffprobe = "ffprobe";
  Status Validate() const;
};

struct SeekProxySummary {
  std::filesystem::path proxy;  // VIDEO.proxy.mp4
  std::filesystem::path index;  // VIDEO.proxy.json
  long long frames = 0;
  // Largest |proxy PTS - original PTS| over the frames, ms (the page maps by
  // frame index, so this is informational).
  double max_offset_ms = 0;
  bool reused = false;  // An up-to-date proxy was already there.
};

// Paths of the proxy and its index for a video.
std::filesystem::path SeekProxyPath(const std::filesystem::path& video);
std::filesystem::path SeekProxyIndexPath(const std::filesystem::path& video);

// Makes (or reuses, when its index names the video's current size and
// modification time) the proxy of `video`. Refuses a proxy whose frame
// count differs from the original's: then frames could not be mapped.
Result<SeekProxySummary> MakeSeekProxy(const std::filesystem::path& video, const SeekProxyOptions& options);

// Whether the proxy index beside `video` belongs to the video as it is now.
bool SeekProxyIsCurrent(const std::filesystem::path& video);

}  // namespace touchline::tagging
