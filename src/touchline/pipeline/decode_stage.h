// Decode stage of the online pass: frames with presentation timestamps from
// a file, folder or stream (video/frame_source.h), at most max_frames of
// them. A live source is read at its own frame rate: a file with `live`
// set is paced by its timestamps as if it arrived from a camera, and a
// stream always is; the runner (online_pass.h) drops the frames that arrive
// while the pipeline is still busy with earlier ones.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "touchline/util/status.h"
#include "touchline/video/frame_source.h"

namespace touchline {

struct DecodeStageOptions {
  std::string video;         // File, folder or stream URL.
  long long max_frames = 0;  // 0 = all.
  // Pace a file by its timestamps (a live feed); streams are live anyway.
  bool live = false;
  // Smaller frames show no player worth tracking, and the image stages
  // work on shrunk copies (camera motion, shot cuts) that would be empty.
  int min_side_px = 32;
  bool log_warnings = true;  // Timestamp repairs, skipped frames, truncation.

  Status Validate() const;
};

class DecodeStage {
 public:
  // Opens the source; errors name the file (missing, unreadable, frames
  // smaller than min_side_px).
  static Result<std::unique_ptr<DecodeStage>> Open(const DecodeStageOptions& options);

  const VideoInfo& Info() const { return source_->Info(); }
  DecodeReport Report() const { return source_->Report(); }
  bool live() const { return live_; }
  // The next frame; nullopt at the end or after max_frames. A live file
  // waits until the frame's time has come (first frame at the first call).
  // *arrival_s: monotonic seconds when the frame was (or would have been)
  // available.
  Result<std::optional<Frame>> Next(double* arrival_s = nullptr);
  long long frames_read() const { return frames_; }
  // Seconds spent waiting for a live file's frames to come due.
  double waited_s() const { return waited_s_; }

 private:
  explicit DecodeStage(DecodeStageOptions options) : options_(std::move(options)) {}
  DecodeStageOptions options_;
  std::unique_ptr<FrameSource> source_;
  bool live_ = false;
  bool pace_ = false;  // Sleep until each frame's time (live files).
  long long frames_ = 0;
  double start_s_ = 0;
  time_ms_t first_ms_ = 0;
  double waited_s_ = 0;
};

}  // namespace touchline
