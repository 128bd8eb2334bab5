#include "touchline/pipeline/write_stage.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

namespace touchline {

namespace {

// A row file back to the length it had at the checkpoint (rows written
// after it are written again by the resumed run).
Status CutBack(const std::filesystem::path& path, uint64_t bytes) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) return IoError(fmt::format("cannot resume: '{}': {}", path.string(), ec.message()));
  if (size < bytes) {
    return FailedPrecondition(fmt::format(
        "cannot resume: '{}' holds {} bytes, fewer than the {} the checkpoint saw written",
        path.string(), size, bytes));
  }
  std::filesystem::resize_file(path, bytes, ec);
  if (ec) return IoError(fmt::format("cannot cut '{}' back: {}", path.string(), ec.message()));
  return OkStatus();
}

Status SyncFile(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return IoError(fmt::format("cannot open '{}' to sync it", path.string()));
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) return IoError(fmt::format("cannot sync '{}' to the disk", path.string()));
  return OkStatus();
}

}  // namespace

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
  if (options.resume_at) {
    if (options.final_outputs) {
      return Unsupported("analyze: resuming is for the post-match mode only");
    }
    TL_RETURN_IF_ERROR(CutBack(frames_path, options.resume_at->frames_bytes));
    TL_RETURN_IF_ERROR(CutBack(stage->raw_tracks_path(), options.resume_at->raw_bytes));
    stage->frames_.open(frames_path, std::ios::out | std::ios::app);
    stage->raw_.open(stage->raw_tracks_path(), std::ios::out | std::ios::app);
    if (!stage->frames_ || !stage->raw_) {
      return IoError(fmt::format("cannot append to '{}' and '{}'", frames_path.string(),
                                 stage->raw_tracks_path().string()));
    }
    return stage;
  }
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

Result<WriteOffsets> WriteStage::Sync() {
  if (writer_ || closed_)
    return Unsupported("analyze: checkpoints are for the post-match mode only");
  frames_.flush();
  raw_.flush();
  if (!frames_ || !raw_) {
    return IoError(fmt::format("writing '{}' or '{}' failed", frames_path().string(),
                               raw_tracks_path().string()));
  }
  TL_RETURN_IF_ERROR(SyncFile(frames_path()));
  TL_RETURN_IF_ERROR(SyncFile(raw_tracks_path()));
  WriteOffsets offsets;
  offsets.frames_bytes = static_cast<uint64_t>(frames_.tellp());
  offsets.raw_bytes = static_cast<uint64_t>(raw_.tellp());
  return offsets;
}

void WriteStage::SaveState(StateWriter& out) const {
  out.Section("write");
  out.Pod(raw_rows_);
  out.Pod(record_);
}

Status WriteStage::LoadState(StateReader& in) {
  in.Section("write");
  in.Pod(&raw_rows_);
  in.Pod(&record_);
  return in.status();
}

}  // namespace touchline
