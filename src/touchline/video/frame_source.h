// Frame sources: where decoded frames come from (a video file, a live stream,
// an image folder or a single image), each frame with its presentation
// timestamp. Video files and streams are decoded by OpenCV's FFmpeg back end
// and keep the container's real PTS (CAP_PROP_POS_MSEC after each read), so
// variable-frame-rate files and dropped frames keep their true times. Bad
// timestamps (zero, missing, repeated, backwards, jumping) are repaired and
// counted (timestamp_repair.h), frames that fail to decode are skipped and
// counted, and a truncated file gives the frames that decode, so real-world
// files never stop a run half-way (doc/concepts.md, "Time").
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "touchline/util/status.h"
#include "touchline/video/frame.h"
#include "touchline/video/timestamp_repair.h"

namespace touchline {

enum class FrameSourceKind {
  kAuto,  // Chosen from the URI: "scheme://" stream, directory, image extension, else video file.
  kVideoFile,    // A file any FFmpeg demuxer/decoder reads (H.264, HEVC, MPEG-4, ...).
  kStream,       // A URL (rtsp://, http://, udp://, ...) passed to FFmpeg as is.
  kImageFolder,  // Every image file in one folder, in natural sort order.
  kImage,        // One still image (one frame at time 0).
};

std::string_view ToString(FrameSourceKind kind);
// Accepts the names ToString returns: "auto", "video", "stream", "folder", "image".
Result<FrameSourceKind> FrameSourceKindFromString(std::string_view name);

struct FrameSourceOptions {
  // File path, folder path or stream URL.
  std::string uri;
  // kAuto picks the kind from `uri`.
  FrameSourceKind kind = FrameSourceKind::kAuto;
  // Frame rate used to give image-folder frames timestamps (frame i at
  // i * 1000 / folder_fps ms): a folder of images has no clock of its own, so
  // this is the one place where time comes from an index. 25 fps is the
  // European broadcast rate.
  double folder_fps = 25.0;
  // A video file that stops decoding before both the frame count and the
  // duration its container declares is reported as truncated (a warning and
  // DecodeReport::truncated; the frames that decoded are used). Allow this
  // many frames of slack, because some muxers round the count.
  int frame_count_tolerance = 1;
  // Repair policy for bad presentation timestamps (video files and streams).
  TimestampRepairOptions timestamps;
  // A read that fails before the declared end is retried: a frame that does
  // not decode (a corrupt packet) is skipped and counted in
  // DecodeReport::decode_errors. After this many failed reads in a row the
  // rest is taken as unreadable and the source ends. OpenCV's reader loses
  // about one frame per failed read, so 250 is 10 s of 25 fps video.
  int max_consecutive_decode_errors = 250;
  // Warnings (first repair of each kind, skipped frames, truncation, a
  // declared rate that the timestamps contradict) go to the log. Off for a
  // second read of a file already reported (analyze's render pass).
  bool log_warnings = true;

  Status Validate() const;
};

// What is known about a source before reading it.
struct VideoInfo {
  FrameSourceKind kind = FrameSourceKind::kAuto;
  int width_px = 0;  // Size of the first frame.
  int height_px = 0;
  // Nominal rate (container average); informational only (frame times come
  // from the timestamps). 0 when unknown or outside 1-1000 fps (MPEG-TS files
  // often declare their 90 kHz clock as the rate).
  double fps = 0;
  // Declared number of frames; -1 when unknown (streams, or a count derived
  // from an implausible rate). May be wrong: only for progress and the
  // truncation check.
  long long frame_count = -1;
  std::string codec;  // FourCC or "image".
};

// What a source repaired or skipped; final once Next() returned the end.
struct DecodeReport {
  TimestampRepairCounts timestamp_repairs;
  // Frames skipped because they failed to decode (corrupt packets), counted
  // only when decoding went on after them.
  long long decode_errors = 0;
  // Decoding stopped before the end the container declares (frame count and
  // duration): a truncated file or an unreadable tail.
  bool truncated = false;
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;

  // Opens the source; errors name the file/URL (missing file, unreadable or
  // corrupt container, empty folder, unknown format).
  static Result<std::unique_ptr<FrameSource>> Create(const FrameSourceOptions& options);

  virtual const VideoInfo& Info() const = 0;
  // The next frame in decode order, std::nullopt at the end of the source.
  // Times strictly increase (repaired where the source's are bad). Errors:
  // a video with no decodable frame at all, an unreadable image.
  virtual Result<std::optional<Frame>> Next() = 0;
  virtual DecodeReport Report() const = 0;
  // File or URL for messages.
  virtual const std::string& Uri() const = 0;
};

// Natural ordering of file names: digit runs compare as numbers, so
// "frame2.png" sorts before "frame10.png". Used for image folders.
bool NaturalLess(std::string_view a, std::string_view b);

// True for file extensions OpenCV's imread reads (.jpg .jpeg .png .bmp .tif
// .tiff .webp, any case).
bool IsImageExtension(const std::filesystem::path& path);

}  // namespace touchline
