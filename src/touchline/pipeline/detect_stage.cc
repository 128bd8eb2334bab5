#include "touchline/pipeline/detect_stage.h"

#include <fmt/format.h>

#include "touchline/detect/detections_file.h"

namespace touchline {

Status DetectStageOptions::Validate() const {
  if (detections_file.empty()) return detector.Validate();
  return OkStatus();
}

Result<std::unique_ptr<DetectStage>> DetectStage::Create(const DetectStageOptions& options) {
  TL_RETURN_IF_ERROR(options.Validate());
  std::unique_ptr<DetectStage> stage(new DetectStage(options));
  if (options.detections_file.empty()) {
    TL_ASSIGN_OR_RETURN(stage->detector_, Detector::Create(options.detector));
  } else {
    stage->file_.open(options.detections_file);
    if (!stage->file_)
      return NotFound(fmt::format("cannot open detections file '{}'", options.detections_file));
  }
  return stage;
}

void SplitDetections(const std::vector<Detection>& detections, std::vector<Detection>* people,
                     std::vector<Detection>* balls) {
  for (const auto& d : detections) {
    if (d.role == Role::kBall) {
      balls->push_back(d);
    } else if (d.role == Role::kPerson || d.role == Role::kPlayer || d.role == Role::kGoalkeeper ||
               d.role == Role::kReferee) {
      people->push_back(d);
    }
  }
}

Result<std::vector<Detection>> DetectStage::ReadLine(const Frame& frame) {
  const std::string& path = options_.detections_file;
  std::string line;
  while (std::getline(file_, line)) {
    ++line_;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    TL_ASSIGN_OR_RETURN(FrameDetections fd,
                        ParseDetectionsLine(line, fmt::format("{}:{}", path, line_)));
    // Lines of frames that never reached this stage (dropped by a live run)
    // are skipped; a frame missing from the file is an error.
    if (fd.frame < frame.index && skip_earlier_) continue;
    if (fd.frame != frame.index) {
      return ParseError(fmt::format("{}:{}: detections of frame {} where frame {} was expected",
                                    path, line_, fd.frame, frame.index));
    }
    return fd.detections;
  }
  return ParseError(fmt::format("{}: no detections for frame {} (file ended)", path, frame.index));
}

Status WarmUpDetector(Detector& detector, cv::Size frame_size) {
  if (frame_size.width <= 0 || frame_size.height <= 0) {
    return InvalidArgument("detector warm-up: the frame size must be positive");
  }
  const cv::Mat grey(frame_size, CV_8UC3, cv::Scalar(128, 128, 128));
  TL_ASSIGN_OR_RETURN(auto ignored, detector.Detect(grey));
  (void)ignored;
  return OkStatus();
}

Status DetectStage::WarmUp(cv::Size frame_size) {
  return detector_ ? WarmUpDetector(*detector_, frame_size) : OkStatus();
}

Status DetectStage::Process(FrameWork& work) {
  work.people.clear();
  work.balls.clear();
  work.detected = false;
  Result<std::vector<Detection>> detections = std::vector<Detection>();
  if (detector_) {
    if (!work.plan.detect) return OkStatus();
    detections = detector_->Detect(work.frame.image);
  } else {
    // The file's lines follow the frames: read this frame's either way.
    detections = ReadLine(work.frame);
    if (detections && !work.plan.detect) return OkStatus();
  }
  if (!detections) {
    return std::unexpected(
        detections.error().WithContext(fmt::format("frame {}", work.frame.index)));
  }
  ++runs_;
  work.detected = true;
  SplitDetections(*detections, &work.people, &work.balls);
  return OkStatus();
}

Status DetectStage::Skip(const FrameWork& work) {
  if (!detector_) {
    auto line = ReadLine(work.frame);
    if (!line) return std::unexpected(line.error());
  }
  if (work.plan.detect) ++runs_;
  return OkStatus();
}

}  // namespace touchline
