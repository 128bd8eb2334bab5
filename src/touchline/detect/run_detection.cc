#include "touchline/detect/run_detection.h"

#include <fmt/format.h>

#include "touchline/util/log.h"

namespace touchline {

Status RunDetectionOptions::Validate() const {
  if (max_frames < 0) {
    return InvalidArgument(fmt::format("RunDetectionOptions.max_frames: {} (must be >= 0)",
                                       max_frames));
  }
  TL_RETURN_IF_ERROR(detector.Validate());
  TL_RETURN_IF_ERROR(source.Validate());
  return OkStatus();
}

Result<RunDetectionSummary> RunDetection(const RunDetectionOptions& options,
                                         const FrameDetectionsSink& sink) {
  TL_RETURN_IF_ERROR(options.Validate());
  const double start_s = MonotonicSeconds();
  TL_ASSIGN_OR_RETURN(std::unique_ptr<FrameSource> source, FrameSource::Create(options.source));
  TL_ASSIGN_OR_RETURN(std::unique_ptr<Detector> detector, Detector::Create(options.detector));
  std::optional<DetectionsWriter> writer;
  if (!options.out_path.empty()) {
    TL_ASSIGN_OR_RETURN(writer, DetectionsWriter::Open(options.out_path));
  }
  RunDetectionSummary summary;
  summary.source = source->Info();
  long long total = summary.source.frame_count;
  if (options.max_frames > 0 && (total < 0 || total > options.max_frames)) total = options.max_frames;
  Progress progress("frames", total);
  while (options.max_frames == 0 || summary.frames < options.max_frames) {
    TL_ASSIGN_OR_RETURN(std::optional<Frame> frame, source->Next());
    if (!frame) break;
    auto dets = detector->Detect(frame->image);
    if (!dets) {
      return std::unexpected(
          dets.error().WithContext(fmt::format("{}: frame {}", source->Uri(), frame->index)));
    }
    FrameDetections out;
    out.frame = frame->index;
    out.time_ms = frame->time_ms;
    out.width_px = frame->image.cols;
    out.height_px = frame->image.rows;
    out.detections = std::move(*dets);
    const DetectorTiming& t = detector->LastTiming();
    summary.total.pre_ms += t.pre_ms;
    summary.total.forward_ms += t.forward_ms;
    summary.total.post_ms += t.post_ms;
    summary.total.passes += t.passes;
    summary.detections += static_cast<long long>(out.detections.size());
    if (writer) TL_RETURN_IF_ERROR(writer->Write(out));
    if (sink) TL_RETURN_IF_ERROR(sink(out));
    ++summary.frames;
    progress.Update(summary.frames);
  }
  progress.Finish();
  summary.decode_errors = source->Report().decode_errors;
  if (writer) TL_RETURN_IF_ERROR(writer->Close());
  summary.seconds = MonotonicSeconds() - start_s;
  return summary;
}

}  // namespace touchline
