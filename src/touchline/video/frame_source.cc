#include "touchline/video/frame_source.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <fstream>
#include <system_error>
#include <vector>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "touchline/util/log.h"
#include "touchline/util/strings.h"

namespace touchline {
namespace {

std::string FourccToString(double fourcc_value) {
  const auto fourcc = static_cast<unsigned int>(fourcc_value);
  std::string s;
  for (int i = 0; i < 4; ++i) {
    const char c = static_cast<char>((fourcc >> (8 * i)) & 0xff);
    if (std::isprint(static_cast<unsigned char>(c))) s.push_back(c);
  }
  return s;
}

// Brings 4-channel or grey images to the BGR 8-bit layout Frame promises.
Result<cv::Mat> ToBgr8(const cv::Mat& image, const std::string& where) {
  if (image.empty()) return ParseError(fmt::format("{}: empty image", where));
  cv::Mat out = image;
  if (out.depth() != CV_8U) {
    double max_value = out.depth() == CV_16U ? 1.0 / 257.0 : 1.0;
    out.convertTo(out, CV_8U, max_value);
  }
  if (out.channels() == 1) {
    cv::cvtColor(out, out, cv::COLOR_GRAY2BGR);
  } else if (out.channels() == 4) {
    cv::cvtColor(out, out, cv::COLOR_BGRA2BGR);
  } else if (out.channels() != 3) {
    return Unsupported(fmt::format("{}: {} channels (expected 1, 3 or 4)", where, out.channels()));
  }
  return out;
}

// Why FFmpeg could not open a file, as far as the bytes tell: an empty file,
// or text (a log, a JSON or HTML page saved under a video name). OpenCV 4.6
// does not say whether a container has only audio.
std::string DescribeUnopenable(const std::string& uri) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(uri, ec);
  if (!ec && size == 0) return "empty file (0 bytes)";
  std::ifstream in(uri, std::ios::binary);
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<size_t>(std::max<std::streamsize>(in.gcount(), 0)));
  if (!head.empty()) {
    size_t text = 0;
    bool binary = false;
    for (unsigned char c : head) {
      if (c == 0) binary = true;
      if (c >= 0x20 || c == '\n' || c == '\r' || c == '\t') ++text;
    }
    if (!binary && text * 100 >= head.size() * 98) return "a text file, not a video";
  }
  return "no decodable video stream (an audio-only file, a damaged header, or a container or "
         "codec this FFmpeg build cannot read)";
}

// What a kind of timestamp repair means, for the first warning of its kind.
std::string DescribeRepair(TimestampRepairKind kind, double raw_ms, double previous_raw_ms) {
  switch (kind) {
    case TimestampRepairKind::kZero:
      return "no presentation timestamp (the decoder reports 0 ms)";
    case TimestampRepairKind::kMissing:
      return "no presentation timestamp";
    case TimestampRepairKind::kRepeated:
      return fmt::format("the same timestamp as the frame before ({:.3f} ms)", raw_ms);
    case TimestampRepairKind::kBackwards:
      return fmt::format("timestamp {:.3f} ms is not after the frame before ({:.3f} ms)", raw_ms,
                         previous_raw_ms);
    case TimestampRepairKind::kJump:
      return fmt::format("timestamp {:.3f} ms jumps {:.1f} s past the frame before ({:.3f} ms)",
                         raw_ms, (raw_ms - previous_raw_ms) / 1000.0, previous_raw_ms);
  }
  return "bad timestamp";
}

bool PlausibleFps(double fps) { return fps >= 1.0 && fps <= 1000.0; }

// Video file or stream through cv::VideoCapture with the FFmpeg back end.
class CaptureSource final : public FrameSource {
 public:
  static Result<std::unique_ptr<FrameSource>> Open(const FrameSourceOptions& options,
                                                   FrameSourceKind kind) {
    const char* what = kind == FrameSourceKind::kStream ? "stream" : "video file";
    if (kind == FrameSourceKind::kVideoFile) {
      std::error_code ec;
      if (std::filesystem::file_size(options.uri, ec) == 0 && !ec) {
        return ParseError(
            fmt::format("{}: cannot open video file: empty file (0 bytes)", options.uri));
      }
    }
    auto source = std::unique_ptr<CaptureSource>(new CaptureSource(options, kind));
    try {
      if (!source->capture_.open(options.uri, cv::CAP_FFMPEG)) {
        return ParseError(fmt::format("{}: cannot open {}: {}", options.uri, what,
                                      kind == FrameSourceKind::kStream
                                          ? "unreachable, or no decodable video stream"
                                          : DescribeUnopenable(options.uri)));
      }
    } catch (const cv::Exception& e) {
      return ParseError(fmt::format("{}: cannot open {}: {}", options.uri, what, e.what()));
    }
    VideoInfo& info = source->info_;
    info.kind = kind;
    info.width_px = static_cast<int>(source->capture_.get(cv::CAP_PROP_FRAME_WIDTH));
    info.height_px = static_cast<int>(source->capture_.get(cv::CAP_PROP_FRAME_HEIGHT));
    source->declared_fps_ = source->capture_.get(cv::CAP_PROP_FPS);
    const double count = source->capture_.get(cv::CAP_PROP_FRAME_COUNT);
    if (kind == FrameSourceKind::kVideoFile && count > 0 && std::isfinite(count)) {
      source->declared_count_ = std::llround(count);
    }
    if (PlausibleFps(source->declared_fps_)) {
      info.fps = source->declared_fps_;
      info.frame_count = source->declared_count_;
    } else if (source->declared_fps_ > 0 && options.log_warnings) {
      // OpenCV falls back to the codec's time base (90 kHz in MPEG-TS) and
      // derives the frame count from it: neither is a frame rate.
      LogWarning(
          "{}: the container declares {:g} fps, not a frame rate; frame times come from "
          "the timestamps",
          options.uri, source->declared_fps_);
    }
    info.codec = FourccToString(source->capture_.get(cv::CAP_PROP_FOURCC));
    if (info.width_px <= 0 || info.height_px <= 0) {
      return ParseError(fmt::format("{}: no video stream with a valid frame size", options.uri));
    }
    source->repairer_ = TimestampRepairer(options.timestamps, info.fps);
    return std::unique_ptr<FrameSource>(std::move(source));
  }

  const VideoInfo& Info() const override { return info_; }
  const std::string& Uri() const override { return options_.uri; }
  DecodeReport Report() const override {
    DecodeReport report;
    report.timestamp_repairs = repairer_.counts();
    report.decode_errors = decode_errors_;
    report.truncated = truncated_;
    return report;
  }

  Result<std::optional<Frame>> Next() override {
    if (finished_) return std::optional<Frame>();
    Frame frame;
    long long failed = 0;
    std::string failure;
    while (true) {
      bool ok = false;
      try {
        ok = capture_.read(frame.image);
      } catch (const cv::Exception& e) {
        failure = e.what();
      }
      if (ok && !frame.image.empty()) break;
      ++failed;
      if (ReachedDeclaredEnd(next_index_ + decode_errors_ + failed - 1) ||
          failed > options_.max_consecutive_decode_errors) {
        return Finish(failure);
      }
    }
    if (failed > 0) {
      if (options_.log_warnings && decode_errors_ == 0) {
        LogWarning(
            "{}: {} frame(s) {} failed to decode{}{} and were skipped; later ones are "
            "skipped and counted without a warning",
            options_.uri, failed,
            next_index_ == 0 ? std::string("before the first frame")
                             : fmt::format("after frame {}", next_index_ - 1),
            failure.empty() ? "" : ": ", failure);
      }
      decode_errors_ += failed;
    }
    frame.index = next_index_++;
    const double raw_ms = capture_.get(cv::CAP_PROP_POS_MSEC);
    const TimestampRepairer::Repaired repaired = repairer_.Next(raw_ms);
    frame.time_ms = repaired.time_ms;
    if (repaired.repair && options_.log_warnings && !warned_[static_cast<int>(*repaired.repair)]) {
      warned_[static_cast<int>(*repaired.repair)] = true;
      LogWarning(
          "{}: frame {}: {}; using {:.3f} ms, one typical frame step after the frame "
          "before. Later '{}' timestamps are repaired and counted without a warning",
          options_.uri, frame.index, DescribeRepair(*repaired.repair, raw_ms, last_raw_ms_),
          frame.time_ms, ToString(*repaired.repair));
    }
    if (std::isfinite(raw_ms)) last_raw_ms_ = raw_ms;
    TL_ASSIGN_OR_RETURN(
        frame.image, ToBgr8(frame.image, fmt::format("{}: frame {}", options_.uri, frame.index)));
    return std::optional<Frame>(std::move(frame));
  }

 private:
  CaptureSource(const FrameSourceOptions& options, FrameSourceKind kind)
      : options_(options), repairer_(options.timestamps) {
    info_.kind = kind;
  }

  // True when `frames` (decoded, skipped and failing) reach the frame count
  // the container declares, or the time covered reaches its duration. The
  // count is exact in MP4/MOV (sample table) but only duration x rate in
  // Matroska, MPEG-TS or variable-frame-rate files, so either is enough.
  bool ReachedDeclaredEnd(long long frames) const {
    if (declared_count_ <= 0) return false;
    const long long tolerance = options_.frame_count_tolerance;
    if (frames + tolerance >= declared_count_) return true;
    if (!(declared_fps_ > 0)) return false;
    const double declared_ms = static_cast<double>(declared_count_) * 1000.0 / declared_fps_;
    return repairer_.CoveredMs() + static_cast<double>(1 + tolerance) * repairer_.TypicalStepMs() >=
           declared_ms;
  }

  // The end of the source: an error when nothing decoded, else the report
  // of what was repaired, skipped or missing.
  Result<std::optional<Frame>> Finish(const std::string& failure) {
    finished_ = true;
    if (next_index_ == 0) {
      return ParseError(fmt::format("{}: no frame could be decoded{}{}", options_.uri,
                                    failure.empty() ? " (corrupt file?)" : ": ", failure));
    }
    truncated_ = !ReachedDeclaredEnd(next_index_ + decode_errors_);
    if (!options_.log_warnings) return std::optional<Frame>();
    if (truncated_) {
      LogWarning(
          "{}: decoding stopped after {} frames ({:.2f} s), before the end the container "
          "declares ({} frames, {:.2f} s): the file is truncated or its end is unreadable; "
          "the frames that decoded are used",
          options_.uri, next_index_, repairer_.CoveredMs() / 1000.0, declared_count_,
          declared_fps_ > 0 ? static_cast<double>(declared_count_) / declared_fps_ : 0.0);
    }
    const TimestampRepairCounts& repairs = repairer_.counts();
    if (repairs.total() > 0 || decode_errors_ > 0) {
      LogWarning(
          "{}: {} frames decoded; {} timestamps repaired ({}); {} frames skipped as "
          "undecodable",
          options_.uri, next_index_, repairs.total(), repairs.ToString(), decode_errors_);
    }
    // A declared rate the timestamps contradict (the times are right, the
    // header is not): worth knowing when comparing with other tools. The
    // median step, so that a hole of skipped frames does not count.
    if (info_.fps > 0 && next_index_ >= 10) {
      const double measured_fps = 1000.0 / repairer_.TypicalStepMs();
      if (std::abs(measured_fps / info_.fps - 1.0) > 0.2) {
        LogWarning(
            "{}: the container declares {:.3g} fps but the last frames come at {:.3g} fps; "
            "frame times follow the timestamps",
            options_.uri, info_.fps, measured_fps);
      }
    }
    return std::optional<Frame>();
  }

  FrameSourceOptions options_;
  cv::VideoCapture capture_;
  VideoInfo info_;
  double declared_fps_ = 0;        // As the container says, even when implausible.
  long long declared_count_ = -1;  // As the container says; -1 unknown.
  TimestampRepairer repairer_;
  frame_index_t next_index_ = 0;
  double last_raw_ms_ = 0;
  long long decode_errors_ = 0;
  bool finished_ = false;
  bool truncated_ = false;
  std::array<bool, kTimestampRepairKindCount> warned_{};
};

// A list of image files read one by one (a folder, or one image).
class ImageListSource final : public FrameSource {
 public:
  static Result<std::unique_ptr<FrameSource>> Open(const FrameSourceOptions& options,
                                                   FrameSourceKind kind,
                                                   std::vector<std::filesystem::path> files) {
    auto source = std::unique_ptr<ImageListSource>(new ImageListSource(options, std::move(files)));
    source->info_.kind = kind;
    TL_ASSIGN_OR_RETURN(cv::Mat first, source->ReadFirstImage());
    VideoInfo& info = source->info_;
    info.kind = kind;
    info.width_px = first.cols;
    info.height_px = first.rows;
    info.fps = kind == FrameSourceKind::kImageFolder ? options.folder_fps : 0.0;
    info.frame_count = static_cast<long long>(source->files_.size());
    info.codec = "image";
    source->first_ = std::move(first);
    return std::unique_ptr<FrameSource>(std::move(source));
  }

  const VideoInfo& Info() const override { return info_; }
  const std::string& Uri() const override { return options_.uri; }
  // Image times come from the folder rate and always increase. In a folder,
  // an image that does not decode (corrupt, truncated, not an image) is
  // skipped with a warning and counted in decode_errors, as a corrupt packet
  // of a video is; its time stays unused, so later images keep theirs. A
  // single image that does not decode is an error naming it.
  DecodeReport Report() const override {
    DecodeReport report;
    report.decode_errors = skipped_;
    return report;
  }

  Result<std::optional<Frame>> Next() override {
    Frame frame;
    if (!first_.empty()) {
      frame.image = std::move(first_);
      first_.release();
    } else {
      while (true) {
        if (next_ >= files_.size()) return Finish();
        auto image = ReadImage(next_);
        if (image) {
          frame.image = std::move(*image);
          break;
        }
        if (info_.kind != FrameSourceKind::kImageFolder) return std::unexpected(image.error());
        Skip(image.error());
      }
    }
    if (frame.image.cols != info_.width_px || frame.image.rows != info_.height_px) {
      return InvalidArgument(fmt::format("{}: image is {}x{} but the first image is {}x{}",
                                         files_[next_].string(), frame.image.cols, frame.image.rows,
                                         info_.width_px, info_.height_px));
    }
    frame.index = decoded_++;
    frame.time_ms = info_.kind == FrameSourceKind::kImageFolder
                        ? static_cast<double>(next_) * 1000.0 / options_.folder_fps
                        : 0.0;
    ++next_;
    return std::optional<Frame>(std::move(frame));
  }

 private:
  ImageListSource(const FrameSourceOptions& options, std::vector<std::filesystem::path> files)
      : options_(options), files_(std::move(files)) {}

  // The first image that decodes (a folder skips undecodable ones before
  // it); next_ is left on it. An error when none does.
  Result<cv::Mat> ReadFirstImage() {
    while (true) {
      auto image = ReadImage(next_);
      if (image || info_.kind != FrameSourceKind::kImageFolder) return image;
      Skip(image.error());
      if (next_ >= files_.size()) {
        return ParseError(fmt::format("{}: none of its {} image files could be decoded (last: {})",
                                      options_.uri, files_.size(), image.error().message));
      }
    }
  }

  // Skips the undecodable image at next_: a warning for the first few, the
  // count for all.
  void Skip(const Error& error) {
    constexpr long long kNamedWarnings = 5;
    if (options_.log_warnings && skipped_ < kNamedWarnings) {
      LogWarning("{}; skipped{}", error.message,
                 skipped_ + 1 == kNamedWarnings ? " (later undecodable images are skipped and "
                                                  "counted without a warning)"
                                                : "");
    }
    ++skipped_;
    ++next_;
  }

  Result<std::optional<Frame>> Finish() {
    if (skipped_ > 0 && options_.log_warnings && !finished_) {
      LogWarning("{}: {} images decoded; {} skipped as undecodable", options_.uri, decoded_,
                 skipped_);
    }
    finished_ = true;
    return std::optional<Frame>();
  }

  Result<cv::Mat> ReadImage(size_t i) const {
    const std::string name = files_[i].string();
    cv::Mat image;
    try {
      image = cv::imread(name, cv::IMREAD_COLOR);
    } catch (const cv::Exception& e) {
      return ParseError(fmt::format("{}: cannot decode image: {}", name, e.what()));
    }
    if (image.empty()) {
      return ParseError(
          fmt::format("{}: cannot decode image (corrupt or unsupported format)", name));
    }
    return ToBgr8(image, name);
  }

  FrameSourceOptions options_;
  std::vector<std::filesystem::path> files_;
  VideoInfo info_;
  cv::Mat first_;
  size_t next_ = 0;            // File to read next.
  frame_index_t decoded_ = 0;  // Frames returned.
  long long skipped_ = 0;      // Undecodable images skipped.
  bool finished_ = false;
};

bool LooksLikeUrl(std::string_view uri) { return uri.find("://") != std::string_view::npos; }

}  // namespace

std::string_view ToString(FrameSourceKind kind) {
  switch (kind) {
    case FrameSourceKind::kAuto:
      return "auto";
    case FrameSourceKind::kVideoFile:
      return "video";
    case FrameSourceKind::kStream:
      return "stream";
    case FrameSourceKind::kImageFolder:
      return "folder";
    case FrameSourceKind::kImage:
      return "image";
  }
  return "auto";
}

Result<FrameSourceKind> FrameSourceKindFromString(std::string_view name) {
  for (FrameSourceKind k :
       {FrameSourceKind::kAuto, FrameSourceKind::kVideoFile, FrameSourceKind::kStream,
        FrameSourceKind::kImageFolder, FrameSourceKind::kImage}) {
    if (ToString(k) == name) return k;
  }
  return InvalidArgument(fmt::format(
      "unknown frame source kind '{}' (expected auto, video, stream, folder or image)", name));
}

Status FrameSourceOptions::Validate() const {
  if (uri.empty()) return InvalidArgument("FrameSourceOptions.uri: empty");
  if (!(folder_fps > 0) || !std::isfinite(folder_fps)) {
    return InvalidArgument(
        fmt::format("FrameSourceOptions.folder_fps: {} (must be > 0)", folder_fps));
  }
  if (frame_count_tolerance < 0) {
    return InvalidArgument(fmt::format(
        "FrameSourceOptions.frame_count_tolerance: {} (must be >= 0)", frame_count_tolerance));
  }
  if (max_consecutive_decode_errors < 0) {
    return InvalidArgument(
        fmt::format("FrameSourceOptions.max_consecutive_decode_errors: {} (must be >= 0)",
                    max_consecutive_decode_errors));
  }
  return timestamps.Validate();
}

bool IsImageExtension(const std::filesystem::path& path) {
  const std::string ext = ToLower(path.extension().string());
  return ext == ".jpg" || ext == ".jpeg" || ext == ".png" || ext == ".bmp" || ext == ".tif" ||
         ext == ".tiff" || ext == ".webp";
}

bool NaturalLess(std::string_view a, std::string_view b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const bool da = std::isdigit(static_cast<unsigned char>(a[i]));
    const bool db = std::isdigit(static_cast<unsigned char>(b[j]));
    if (da && db) {
      size_t ie = i, je = j;
      while (ie < a.size() && std::isdigit(static_cast<unsigned char>(a[ie]))) ++ie;
      while (je < b.size() && std::isdigit(static_cast<unsigned char>(b[je]))) ++je;
      // Compare numerically without overflow: strip leading zeros, then by length.
      size_t is = i, js = j;
      while (is + 1 < ie && a[is] == '0') ++is;
      while (js + 1 < je && b[js] == '0') ++js;
      if (ie - is != je - js) return ie - is < je - js;
      const int c = a.substr(is, ie - is).compare(b.substr(js, je - js));
      if (c != 0) return c < 0;
      i = ie;
      j = je;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  if (a.size() - i != b.size() - j) return a.size() - i < b.size() - j;
  return a < b;
}

Result<std::unique_ptr<FrameSource>> FrameSource::Create(const FrameSourceOptions& options) {
  TL_RETURN_IF_ERROR(options.Validate());
  FrameSourceKind kind = options.kind;
  const std::filesystem::path path(options.uri);
  std::error_code ec;
  if (kind == FrameSourceKind::kAuto) {
    if (LooksLikeUrl(options.uri)) {
      kind = FrameSourceKind::kStream;
    } else if (std::filesystem::is_directory(path, ec)) {
      kind = FrameSourceKind::kImageFolder;
    } else if (IsImageExtension(path)) {
      kind = FrameSourceKind::kImage;
    } else {
      kind = FrameSourceKind::kVideoFile;
    }
  }
  if (kind != FrameSourceKind::kStream && !std::filesystem::exists(path, ec)) {
    return NotFound(fmt::format("{}: no such file or folder", options.uri));
  }
  switch (kind) {
    case FrameSourceKind::kStream:
    case FrameSourceKind::kVideoFile:
      if (kind == FrameSourceKind::kVideoFile && std::filesystem::is_directory(path, ec)) {
        return InvalidArgument(fmt::format("{}: is a folder, not a video file", options.uri));
      }
      return CaptureSource::Open(options, kind);
    case FrameSourceKind::kImage:
      return ImageListSource::Open(options, kind, {path});
    case FrameSourceKind::kImageFolder: {
      if (!std::filesystem::is_directory(path, ec)) {
        return InvalidArgument(fmt::format("{}: not a folder", options.uri));
      }
      std::vector<std::filesystem::path> files;
      for (const auto& entry : std::filesystem::directory_iterator(path, ec)) {
        if (entry.is_regular_file() && IsImageExtension(entry.path()))
          files.push_back(entry.path());
      }
      if (ec) return IoError(fmt::format("{}: cannot list folder: {}", options.uri, ec.message()));
      if (files.empty()) {
        return NotFound(fmt::format(
            "{}: folder has no image files (.jpg .jpeg .png .bmp .tif .tiff .webp)", options.uri));
      }
      std::sort(files.begin(), files.end(), [](const auto& a, const auto& b) {
        return NaturalLess(a.filename().string(), b.filename().string());
      });
      return ImageListSource::Open(options, kind, std::move(files));
    }
    case FrameSourceKind::kAuto:
      break;
  }
  return InternalError("frame source kind not resolved");
}

}  // namespace touchline
