#include "touchline/tagging/seek_proxy.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "touchline/tagging/internal/process.h"
#include "touchline/util/file.h"
#include "touchline/util/json.h"
#include "touchline/util/strings.h"

namespace touchline::tagging {
namespace {

namespace fs = std::filesystem;

struct FileStamp {
  std::uintmax_t size = 0;
  long long mtime_ns = 0;
};

Result<FileStamp> StampOf(const fs::path& file) {
  std::error_code ec;
  FileStamp s;
  s.size = fs::file_size(file, ec);
  if (ec) return NotFound(fmt::format("{}: {}", file.string(), ec.message()));
  const auto t = fs::last_write_time(file, ec);
  if (ec) return IoError(fmt::format("{}: {}", file.string(), ec.message()));
  s.mtime_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
  return s;
}

// Presentation timestamps of the video stream's packets, ms, sorted (packets
// come in decode order; sorted they are the frames in display order).
Result<std::vector<double>> PacketTimesMs(const fs::path& file, const SeekProxyOptions& o) {
  TL_ASSIGN_OR_RETURN(auto r, internal::RunProcess({o.ffprobe, "-v", "error", "-select_streams", "v:0",
                                                    "-show_entries", "packet=pts_time", "-of", "csv=p=0",
                                                    file.string()}));
  if (r.exit_code != 0) {
    return IoError(fmt::format("{}: ffprobe failed (exit {}): {}", file.string(), r.exit_code, Trim(r.err)));
  }
  std::vector<double> times;
  for (const std::string& line : Split(r.out, '\n')) {
    const std::string_view v = Trim(line);
    if (v.empty() || v == "N/A") continue;
    try {
      times.push_back(std::round(std::stod(std::string(v)) * 1e6) / 1e3);
    } catch (const std::exception&) {
      return ParseError(fmt::format("{}: ffprobe gave '{}' for a packet time", file.string(), v));
    }
  }
  std::sort(times.begin(), times.end());
  if (times.empty()) return ParseError(fmt::format("{}: no video frames", file.string()));
  return times;
}

}  // namespace

Status SeekProxyOptions::Validate() const {
  if (gop_frames < 1 || gop_frames > 250) {
    return InvalidArgument(fmt::format("SeekProxyOptions.gop_frames: must be in [1, 250], got {}", gop_frames));
  }
  if (max_height_px < 0) {
    return InvalidArgument(fmt::format("SeekProxyOptions.max_height_px: must be >= 0, got {}", max_height_px));
  }
  return OkStatus();
}

fs::path SeekProxyPath(const fs::path& video) { return fs::path(video.string() + ".proxy.mp4"); }
fs::path SeekProxyIndexPath(const fs::path& video) { return fs::path(video.string() + ".proxy.json"); }

bool SeekProxyIsCurrent(const fs::path& video) {
  auto stamp = StampOf(video);
  if (!stamp) return false;
  std::error_code ec;
  if (!fs::is_regular_file(SeekProxyPath(video), ec)) return false;
  auto text = ReadFileToString(SeekProxyIndexPath(video));
  if (!text) return false;
  auto j = ParseJson(*text, "proxy index");
  if (!j || !j->is_object()) return false;
  return j->value("source_size", std::uintmax_t{0}) == stamp->size &&
         j->value("source_mtime_ns", 0LL) == stamp->mtime_ns;
}

Result<SeekProxySummary> MakeSeekProxy(const fs::path& video, const SeekProxyOptions& o) {
  TL_RETURN_IF_ERROR(o.Validate());
  TL_ASSIGN_OR_RETURN(FileStamp stamp, StampOf(video));
  SeekProxySummary summary;
  summary.proxy = SeekProxyPath(video);
  summary.index = SeekProxyIndexPath(video);
  if (SeekProxyIsCurrent(video)) {
    summary.reused = true;
    auto j = ParseJson(*ReadFileToString(summary.index), "proxy index");
    summary.frames = j->value("frames", 0LL);
    summary.max_offset_ms = j->value("max_offset_ms", 0.0);
    return summary;
  }
  const fs::path tmp = fs::path(summary.proxy.string() + ".partial.mp4");
  std::vector<std::string> argv = {o.ffmpeg, "-hide_banner", "-loglevel", "error", "-y", "-i", video.string(),
                                   "-map", "0:v:0", "-an", "-sn", "-dn",
                                   // Every source frame once, at its own timestamp.
                                   "-fps_mode", "passthrough",
                                   "-c:v", "libx264", "-preset", "veryfast", "-crf", "23",
                                   "-g", std::to_string(o.gop_frames), "-keyint_min", "1", "-bf", "0",
                                   "-pix_fmt", "yuv420p", "-movflags", "+faststart"};
  if (o.max_height_px > 0) {
    argv.push_back("-vf");
    argv.push_back(fmt::format("scale=-2:'min({},ih)'", o.max_height_px));
  }
  argv.push_back(tmp.string());
  TL_ASSIGN_OR_RETURN(auto r, internal::RunProcess(argv));
  if (r.exit_code != 0) {
    std::error_code ec;
    fs::remove(tmp, ec);
    return IoError(fmt::format("proxy of {}: ffmpeg failed (exit {}): {}", video.string(), r.exit_code, Trim(r.err)));
  }
  TL_ASSIGN_OR_RETURN(auto source_ms, PacketTimesMs(video, o));
  TL_ASSIGN_OR_RETURN(auto proxy_ms, PacketTimesMs(tmp, o));
  if (source_ms.size() != proxy_ms.size()) {
    std::error_code ec;
    fs::remove(tmp, ec);
    return IoError(fmt::format("proxy of {}: {} frames, the original has {}: frames cannot be mapped", video.string(),
                               proxy_ms.size(), source_ms.size()));
  }
  for (size_t i = 0; i < source_ms.size(); ++i) {
    summary.max_offset_ms = std::max(summary.max_offset_ms, std::abs(proxy_ms[i] - source_ms[i]));
  }
  summary.frames = static_cast<long long>(source_ms.size());
  const Json index = {{"source", video.filename().string()},
                      {"source_size", stamp.size},
                      {"source_mtime_ns", stamp.mtime_ns},
                      {"proxy", summary.proxy.filename().string()},
                      {"gop_frames", o.gop_frames},
                      {"frames", summary.frames},
                      {"max_offset_ms", summary.max_offset_ms},
                      {"source_pts_ms", source_ms},
                      {"proxy_pts_ms", proxy_ms}};
  std::error_code ec;
  fs::rename(tmp, summary.proxy, ec);
  if (ec) return IoError(fmt::format("{}: {}", summary.proxy.string(), ec.message()));
  TL_RETURN_IF_ERROR(WriteFileAtomic(summary.index, index.dump()));
  return summary;
}

}  // namespace touchline::tagging
