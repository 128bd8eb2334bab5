#include "touchline/pipeline/write_stage.h"

#include <fmt/format.h>

namespace touchline {

Status WriteStageOptions::Validate() const {
  if (dir.empty()) return InvalidArgument("analyze: write stage needs an output folder");
  if (!(pitch_length_m > 0) || !(pitch_width_m > 0))
    return InvalidArgument("analyze: write pitch size must be > 0");
  return OkStatus();
}

Result<std::unique_ptr<WriteStage>> WriteStage::Open(const WriteStageOptions& options) {
  TL_RETURN_IF_ERROR(options.Validate());
  std::unique_ptr<WriteStage> stage(new WriteStage(options));
  const auto frames_path = stage->frames_path();
  stage->frames_.open(frames_path, std::ios::out | std::ios::trunc);
  if (!stage->frames_) return IoError(fmt::format("cannot write '{}'", frames_path.string()));
  stage->frames_ << FormatFrameRecordHeader();
  if (options.final_outputs) {
    TL_ASSIGN_OR_RETURN(auto w, OutputWriter::Open(options.dir, options.video_name,
                                                   options.pitch_length_m, options.pitch_width_m));
    stage->writer_.emplace(std::move(w));
  } else {
    const auto raw_path = stage->raw_tracks_path();
    stage->raw_.open(raw_path, std::ios::out | std::ios::trunc);
    if (!stage->raw_) return IoError(fmt::format("cannot write '{}'", raw_path.string()));
    stage->raw_ << FormatTrackingCsvHeader();
  }
  return stage;
}

Status WriteStage::Process(FrameWork& work) {
  FrameRecord record;
  record.frame = work.frame.index;
  record.time_ms = work.frame.time_ms;
  record.cut = work.cut;
  record.calibrated = work.homography.has_value();
  record.alignment = work.calibration.alignment.value_or(-1);
  if (work.homography) record.image_from_pitch = work.homography->image_from_pitch;
  frames_ << FormatFrameRecord(record);
  if (writer_) {
    TL_RETURN_IF_ERROR(writer_->WriteFrame(record, work.rows));
    for (const auto& r : work.rows) AccumulateStats(r, options_.stats, &players_);
  } else {
    for (const auto& r : work.rows) raw_ << FormatTrackingCsvRow(r);
    raw_rows_ += static_cast<long long>(work.rows.size());
  }
  record_ = std::move(record);
  return OkStatus();
}

long long WriteStage::rows_written() const { return writer_ ? writer_->rows_written() : raw_rows_; }

Status WriteStage::Close() {
  if (closed_) return OkStatus();
  closed_ = true;
  if (frames_.is_open()) {
    frames_.close();
    if (!frames_) return IoError(fmt::format("writing '{}' failed", frames_path().string()));
  }
  if (writer_) {
    TL_RETURN_IF_ERROR(writer_->Close());
  } else if (raw_.is_open()) {
    raw_.close();
    if (!raw_) return IoError(fmt::format("writing '{}' failed", raw_tracks_path().string()));
  }
  return OkStatus();
}

}  // namespace touchline
