#include "touchline/pipeline/cut_stage.h"

#include "touchline/util/log.h"

namespace touchline {

Status CutStage::Process(FrameWork& work) {
  TL_ASSIGN_OR_RETURN(ShotCutMeasure cut, detector_.Push(work.frame.image));
  work.cut = cut.cut;
  if (cut.cut) {
    ++cuts_;
    LogInfo("camera cut at frame {} ({:.0f} ms)", work.frame.index, work.frame.time_ms);
  }
  return OkStatus();
}

}  // namespace touchline
