// `touchline detect`: a detector over every frame of a video, image folder or
// image, written to detections.jsonl (detect/detections_file.h) with each
// frame's index and presentation timestamp. Other writers (MOTChallenge
// det.txt, which lives in io/) plug in through a per-frame sink.
#pragma once

#include <functional>
#include <string>

#include "touchline/detect/detections_file.h"
#include "touchline/detect/detector.h"
#include "touchline/util/status.h"
#include "touchline/video/frame_source.h"

namespace touchline {

struct RunDetectionOptions {
  DetectorOptions detector;
  FrameSourceOptions source;
  // detections.jsonl to write; empty = do not write one (sink only).
  std::string out_path;
  // Stop after this many frames; 0 = all.
  long long max_frames = 0;

  Status Validate() const;
};

struct RunDetectionSummary {
  long long frames = 0;
  long long detections = 0;
  VideoInfo source;
  DetectorTiming total;  // Summed over frames.
  double seconds = 0;    // Wall time including decoding and writing.
  // Frames or images of the source skipped because they did not decode.
  long long decode_errors = 0;
};

// Called once per frame after detection, in frame order; an error stops the run.
using FrameDetectionsSink = std::function<Status(const FrameDetections&)>;

// Runs the detector over the source. Errors name the frame and file; the
// output file appears only when the whole run succeeds.
Result<RunDetectionSummary> RunDetection(const RunDetectionOptions& options,
                                         const FrameDetectionsSink& sink = {});

}  // namespace touchline
