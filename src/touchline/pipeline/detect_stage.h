// Detect stage: people and balls of the frames the policy chose
// (FramePlan::detect), from the detector (detect/detector.h) or from a
// detections.jsonl file written earlier (detect/detections_file.h, read in
// step with the video: its frames must match the video's, and the lines of
// frames not detected are read and skipped).
#pragma once

#include <fstream>
#include <memory>
#include <string>

#include "touchline/detect/detector.h"
#include "touchline/pipeline/stage.h"

namespace touchline {

struct DetectStageOptions {
  DetectorOptions detector;
  // detections.jsonl to use instead of the detector; empty = the detector.
  std::string detections_file;
  Status Validate() const;
};

class DetectStage : public Stage {
 public:
  // Loads the model, or opens the detections file; errors name the file.
  static Result<std::unique_ptr<DetectStage>> Create(const DetectStageOptions& options);
  std::string_view Name() const override { return "detect"; }
  // When work.plan.detect: fills work.people and work.balls and sets
  // work.detected. Otherwise leaves them empty (the carry stage fills the
  // people).
  Status Process(FrameWork& work) override;
  long long runs() const { return runs_; }
  // A live run drops frames: let the file skip the lines of frames that
  // never reach this stage (otherwise a gap is an error).
  void SkipDroppedFrames(bool skip) { skip_earlier_ = skip; }
  // A frame before a checkpoint that a resumed run passes over (its
  // results are in the checkpoint): counts a planned detector run without
  // running the detector, and reads the frame's line of a detections file,
  // so the stage stands where it stood when the checkpoint was taken.
  Status Skip(const FrameWork& work);
  // Runs the detector once on a mid-grey frame of this size, results
  // discarded and not counted: OpenCV DNN's first forward pass allocates
  // and tunes its layers and takes several times a normal one, which a
  // live feed would see as a stall of its first frames. Nothing to do with
  // a detections file.
  Status WarmUp(cv::Size frame_size);

 private:
  explicit DetectStage(DetectStageOptions options) : options_(std::move(options)) {}
  Result<std::vector<Detection>> ReadLine(const Frame& frame);
  DetectStageOptions options_;
  std::unique_ptr<Detector> detector_;
  std::ifstream file_;
  int line_ = 0;
  long long runs_ = 0;
  bool skip_earlier_ = false;
};

// Runs `detector` once on a mid-grey frame of this size, results discarded
// (DetectStage::WarmUp; also the ball tracker's window detector).
Status WarmUpDetector(Detector& detector, cv::Size frame_size);

// Splits detections into people (person, player, goalkeeper, referee) and
// balls; other roles are dropped.
void SplitDetections(const std::vector<Detection>& detections, std::vector<Detection>* people,
                     std::vector<Detection>* balls);

}  // namespace touchline
