#include "touchline/pipeline/decode_stage.h"

#include <fmt/format.h>

#include <chrono>
#include <thread>

#include "touchline/util/log.h"

namespace touchline {

Status DecodeStageOptions::Validate() const {
  if (video.empty()) return InvalidArgument("analyze: the input video is required");
  if (max_frames < 0) return InvalidArgument("analyze: max_frames must be >= 0");
  if (min_side_px < 1) return InvalidArgument("analyze: decode min_side_px must be >= 1");
  return OkStatus();
}

Result<std::unique_ptr<DecodeStage>> DecodeStage::Open(const DecodeStageOptions& options) {
  TL_RETURN_IF_ERROR(options.Validate());
  std::unique_ptr<DecodeStage> stage(new DecodeStage(options));
  FrameSourceOptions source_options;
  source_options.uri = options.video;
  source_options.log_warnings = options.log_warnings;
  TL_ASSIGN_OR_RETURN(stage->source_, FrameSource::Create(source_options));
  const VideoInfo& info = stage->source_->Info();
  if (info.width_px < options.min_side_px || info.height_px < options.min_side_px) {
    return Unsupported(fmt::format("{}: frames are {}x{} px; analyze needs at least {}x{}",
                                   options.video, info.width_px, info.height_px,
                                   options.min_side_px, options.min_side_px));
  }
  stage->live_ = options.live || info.kind == FrameSourceKind::kStream;
  stage->pace_ = options.live && info.kind != FrameSourceKind::kStream;
  return stage;
}

Result<std::optional<Frame>> DecodeStage::Next(double* arrival_s) {
  if (options_.max_frames > 0 && frames_ >= options_.max_frames) return std::optional<Frame>();
  TL_ASSIGN_OR_RETURN(auto frame, source_->Next());
  if (!frame) return frame;
  double arrival = MonotonicSeconds();
  if (frames_ == 0) {
    start_s_ = arrival;
    first_ms_ = frame->time_ms;
  } else if (pace_) {
    const double due = start_s_ + (frame->time_ms - first_ms_) / 1000.0;
    // A frame decoded late still arrived at its time on a live feed: the
    // lateness counts in its latency.
    if (due > arrival) {
      std::this_thread::sleep_for(std::chrono::duration<double>(due - arrival));
      waited_s_ += due - arrival;
    }
    arrival = due;
  }
  ++frames_;
  if (arrival_s) *arrival_s = arrival;
  return frame;
}

}  // namespace touchline
