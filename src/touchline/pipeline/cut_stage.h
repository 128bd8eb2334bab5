// Cut stage: camera cuts (video/shot_cut.h). A cut makes the runner call
// every later stage's OnCut before the frame (frame_policy.h says what that
// resets) and makes the policy detect the frame.
#pragma once

#include "touchline/pipeline/stage.h"
#include "touchline/video/shot_cut.h"

namespace touchline {

struct CutStageOptions {
  ShotCutOptions shot_cut;
  Status Validate() const { return shot_cut.Validate(); }
};

class CutStage : public Stage {
 public:
  explicit CutStage(const CutStageOptions& options) : detector_(options.shot_cut) {}
  std::string_view Name() const override { return "shot_cut"; }
  // Sets work.cut.
  Status Process(FrameWork& work) override;
  int cuts() const { return cuts_; }

 private:
  ShotCutDetector detector_;
  int cuts_ = 0;
};

}  // namespace touchline
