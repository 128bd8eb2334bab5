#include "touchline/pipeline/calibrate_stage.h"

#include <fmt/format.h>

#include "touchline/calib/calibration_file.h"
#include "touchline/calib/image_calibration.h"
#include "touchline/util/log.h"

namespace touchline {

Status CalibrateStageOptions::Validate() const {
  TL_RETURN_IF_ERROR(pitch_tracker.Validate());
  return line_calibration.Validate();
}

Result<GivenCalibration> LoadGivenCalibration(const std::string& path, int width_px, int height_px,
                                              const std::string& video) {
  TL_ASSIGN_OR_RETURN(Calibration calib, LoadCalibration(path));
  if (calib.image_size_px.width > 0 &&
      (calib.image_size_px.width != width_px || calib.image_size_px.height != height_px)) {
    return InvalidArgument(fmt::format("{}: calibration is for {}x{} images but '{}' is {}x{}",
                                       path, calib.image_size_px.width, calib.image_size_px.height,
                                       video, width_px, height_px));
  }
  if (calib.HasDistortion()) {
    LogWarning("{}: lens distortion is ignored while tracking the camera (homography only)", path);
  }
  TL_ASSIGN_OR_RETURN(PitchModel pitch, MakePitchModel(calib.pitch));
  return GivenCalibration{calib.homography, std::move(pitch)};
}

CalibrateStage::CalibrateStage(PitchModel pitch, std::optional<Homography> given,
                               const CalibrateStageOptions& options)
    : pitch_(pitch),
      given_(given),
      options_(options),
      tracker_(std::move(pitch), options.pitch_tracker) {}

Result<Homography> CalibrateStage::CalibrateFromPitchLines(const FrameWork& work,
                                                           const std::vector<Box>& people) {
  // The pitch-landmark model first (any camera), the line search when the
  // model's result is refused (calib/image_calibration.h).
  ImageCalibrationOptions image;
  image.lines = options_.line_calibration;
  TL_ASSIGN_OR_RETURN(ImageCalibration found,
                      CalibrateFromImage(work.frame.image, pitch_, people, image));
  LogInfo(
      "frame {}: calibrated from the {} (landmarks {}, inliers {}, line precision {:.2f}, quality "
      "{:.2f})",
      work.frame.index,
      found.source == ImageCalibrationMethod::kLines ? "pitch lines" : "landmark model",
      found.landmarks, found.landmark_inliers, found.precision, found.quality);
  return found.homography;
}

Status CalibrateStage::TryLast(FrameWork& work, const std::vector<Box>& people) {
  if (work.calibration.valid || !tracker_.LastHomography()) return OkStatus();
  const Homography guess = *tracker_.LastHomography();
  TL_ASSIGN_OR_RETURN(work.calibration, tracker_.Anchor(work.frame.image, guess, people));
  if (work.calibration.valid) {
    // A try of the lines just before still counts as the lines' try.
    if (work.calibration_step != CalibrationStep::kFromLines)
      work.calibration_step = CalibrationStep::kFromLast;
  } else {
    tracker_.Reset();
  }
  return OkStatus();
}

Status CalibrateStage::TryLines(FrameWork& work, const std::vector<Box>& people) {
  if (work.calibration.valid) return OkStatus();
  if (!work.plan.try_lines) {
    work.calibration_step = CalibrationStep::kLastFailed;
    return OkStatus();
  }
  work.calibration_step = CalibrationStep::kFromLines;
  ++line_tries_;
  auto found = CalibrateFromPitchLines(work, people);
  if (!found) {
    LogDebug("frame {}: {}", work.frame.index, found.error().message);
    return OkStatus();
  }
  TL_ASSIGN_OR_RETURN(work.calibration, tracker_.Anchor(work.frame.image, *found, people));
  if (work.calibration.valid) {
    ++line_calibrations_;
  } else {
    tracker_.Reset();
  }
  return OkStatus();
}

Status CalibrateStage::Process(FrameWork& work) {
  const std::vector<Box> people = work.PeopleBoxes();
  const FramePlan& plan = work.plan;
  work.calibration = PitchTrackState{};
  work.calibration_step = CalibrationStep::kNone;
  if (plan.drop_calibration) tracker_.Reset();  // Misaligned for too long.
  if (plan.anchor_given && given_) {
    TL_ASSIGN_OR_RETURN(work.calibration, tracker_.Anchor(work.frame.image, *given_, people));
    work.calibration_step = CalibrationStep::kGiven;
  } else if (tracker_.HasCalibration()) {
    TL_ASSIGN_OR_RETURN(work.calibration,
                        tracker_.Track(work.frame.image, people, plan.refine_lines));
    work.calibration_step = CalibrationStep::kTracked;
  } else if (plan.lines_first) {
    TL_RETURN_IF_ERROR(TryLines(work, people));
    TL_RETURN_IF_ERROR(TryLast(work, people));
  } else {
    TL_RETURN_IF_ERROR(TryLast(work, people));
    TL_RETURN_IF_ERROR(TryLines(work, people));
  }
  work.homography.reset();
  work.region.reset();
  if (work.calibration.valid) {
    work.homography = work.calibration.homography;
    if (auto r = ComputeValidityRegion(*work.homography, work.frame.image.size(), pitch_.length_m(),
                                       pitch_.width_m())) {
      work.region = *r;
    }
    ++calibrated_frames_;
  }
  return OkStatus();
}

}  // namespace touchline
