#include "touchline/pipeline/calibrate_stage.h"

#include <fmt/format.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <thread>

#include "touchline/calib/calibration_file.h"
#include "touchline/calib/image_calibration.h"
#include "touchline/util/log.h"

namespace touchline {

Status CalibrateStageOptions::Validate() const {
  if (handover_frames < 0)
    return InvalidArgument("analyze: calibration handover_frames must be >= 0");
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

cv::Matx23d AffineFromHomography(const cv::Matx33d& h, cv::Size image_size) {
  // Normal equations of x' = A x + t over the grid: one 3x3 system per row.
  constexpr int kSteps = 5;
  cv::Matx33d ata = cv::Matx33d::zeros();
  cv::Vec3d atx(0, 0, 0), aty(0, 0, 0);
  for (int i = 0; i < kSteps; ++i) {
    for (int j = 0; j < kSteps; ++j) {
      const double x = image_size.width * i / (kSteps - 1.0);
      const double y = image_size.height * j / (kSteps - 1.0);
      const cv::Vec3d p = h * cv::Vec3d(x, y, 1);
      if (std::abs(p[2]) < 1e-12) continue;
      const cv::Vec3d a(x, y, 1);
      ata += a * a.t();
      atx += a * (p[0] / p[2]);
      aty += a * (p[1] / p[2]);
    }
  }
  cv::Vec3d rx, ry;
  if (!cv::solve(ata, atx, rx, cv::DECOMP_CHOLESKY) ||
      !cv::solve(ata, aty, ry, cv::DECOMP_CHOLESKY)) {
    return cv::Matx23d(1, 0, 0, 0, 1, 0);
  }
  return cv::Matx23d(rx[0], rx[1], rx[2], ry[0], ry[1], ry[2]);
}

struct CalibrateStage::Background {
  ~Background() {
    if (thread.joinable()) thread.join();
  }
  long long frames_since_start = 0;
  std::optional<PitchTracker> scout;
  cv::Matx33d motion = cv::Matx33d::eye();  // Image motion since the start frame.
  bool scout_lost = false;
  bool abandoned = false;  // A cut, or calibrated otherwise: the result is dropped.
  std::thread thread;
  std::atomic<bool> done{false};
  std::optional<Result<ImageCalibration>> result;  // Written by the thread before `done`.
};

CalibrateStage::CalibrateStage(PitchModel pitch, std::optional<Homography> given,
                               const CalibrateStageOptions& options)
    : pitch_(pitch),
      given_(given),
      options_(options),
      tracker_(std::move(pitch), options.pitch_tracker) {}

CalibrateStage::~CalibrateStage() = default;

void CalibrateStage::OnCut() {
  tracker_.Reset();
  if (background_) background_->abandoned = true;
}

namespace {

constexpr int kBackgroundNice = 10;

// The pitch-landmark model first (any camera), the line search when the
// model's result is refused and line_search is set (the policy's
// FramePlan::line_search; calib/image_calibration.h). Thread-safe: it reads
// only its arguments.
Result<ImageCalibration> CalibrateImage(const cv::Mat& image, long long frame,
                                        const PitchModel& pitch, const std::vector<Box>& people,
                                        const LineCalibrationOptions& lines, bool line_search) {
  ImageCalibrationOptions options;
  options.lines = lines;
  options.method = line_search ? ImageCalibrationMethod::kBoth : ImageCalibrationMethod::kModel;
  TL_ASSIGN_OR_RETURN(ImageCalibration found, CalibrateFromImage(image, pitch, people, options));
  LogInfo(
      "frame {}: calibrated from the {} (landmarks {}, inliers {}, line precision {:.2f}, quality "
      "{:.2f})",
      frame, found.source == ImageCalibrationMethod::kLines ? "pitch lines" : "landmark model",
      found.landmarks, found.landmark_inliers, found.precision, found.quality);
  return found;
}

}  // namespace

Status CalibrateStage::WarmUp(cv::Size frame_size) const {
  if (frame_size.width < 64 || frame_size.height < 64) return OkStatus();
  auto found = CalibrateImage(WarmUpFrame(frame_size), -1, pitch_, {}, options_.line_calibration,
                              /*line_search=*/false);
  if (!found && found.error().code != ErrorCode::kNotFound) return std::unexpected(found.error());
  return OkStatus();
}

Result<ImageCalibration> CalibrateStage::CalibrateFromPitchLines(const FrameWork& work,
                                                                 const std::vector<Box>& people) {
  return CalibrateImage(work.frame.image, work.frame.index, pitch_, people,
                        options_.line_calibration, work.plan.line_search);
}

Status CalibrateStage::HandOver(FrameWork& work, const std::vector<Box>& people,
                                Result<ImageCalibration> found) {
  work.calibration_step = CalibrationStep::kFromLines;
  if (!found) {
    LogDebug("frame {}: {}", work.frame.index, found.error().message);
    return OkStatus();
  }
  // The homography of the start frame, carried along the camera's motion
  // since (when the flow kept it) to this frame; the anchor's line
  // re-anchoring takes out what the flow missed.
  Homography now = found->homography;
  if (!background_->scout_lost) {
    if (auto moved = Homography::FromImageFromPitch(background_->motion *
                                                    found->homography.image_from_pitch))
      now = *moved;
  }
  TL_ASSIGN_OR_RETURN(work.calibration, tracker_.Anchor(work.frame.image, now, people));
  if (work.calibration.valid) {
    CountAccepted(found->source);
  } else {
    tracker_.Reset();
  }
  return OkStatus();
}

Status CalibrateStage::TryLinesInBackground(FrameWork& work, const std::vector<Box>& people) {
  // A finished run that is no longer wanted goes (a deterministic hand-over
  // waits for it, so that the next start does not depend on timing).
  if (background_ && background_->abandoned &&
      (background_->done.load() || options_.handover_frames > 0)) {
    background_.reset();
  }
  if (work.calibration.valid) {
    // Calibrated otherwise (the last homography): a run in flight is moot.
    if (background_) background_->abandoned = true;
    start_pending_ = false;
    return OkStatus();
  }
  if (background_ && !background_->abandoned) {
    Background& b = *background_;
    ++b.frames_since_start;
    if (!b.scout_lost) {
      auto followed = b.scout->Track(work.frame.image, people, /*use_lines=*/false);
      if (!followed) return std::unexpected(followed.error());
      if (followed->tracked && followed->homography) {
        b.motion = followed->homography->image_from_pitch;
      } else {
        b.scout_lost = true;
      }
    }
    const bool due = options_.handover_frames > 0 ? b.frames_since_start >= options_.handover_frames
                                                  : b.done.load();
    if (!due) {
      work.calibration_step = CalibrationStep::kLastFailed;
      return OkStatus();
    }
    b.thread.join();  // Done, or (deterministic hand-over) wait for it.
    Result<ImageCalibration> found = std::move(*b.result);
    TL_RETURN_IF_ERROR(HandOver(work, people, std::move(found)));
    background_.reset();
    return OkStatus();
  }
  // Nothing in flight. A try that fell due while an abandoned run still
  // held the thread starts as soon as the thread is free.
  if (work.plan.try_lines) start_pending_ = true;
  if (!start_pending_ || background_) {
    work.calibration_step = CalibrationStep::kLastFailed;
    return OkStatus();
  }
  start_pending_ = false;
  work.calibration_step = CalibrationStep::kFromLines;
  ++line_tries_;
  auto b = std::make_unique<Background>();
  // The scout only chains the flow until the hand-over, whose anchoring
  // re-anchors on the lines at full working size: half the working width
  // and fewer features keep its per-frame cost small.
  PitchTrackerOptions scout_options = options_.pitch_tracker;
  scout_options.working_width_px = std::max(160, scout_options.working_width_px / 2);
  scout_options.max_features =
      std::max(scout_options.min_inliers * 4, scout_options.max_features / 2);
  b->scout.emplace(pitch_, scout_options);
  // Anchored on the identity: the scout's homography is the image motion
  // since this frame.
  auto anchored = b->scout->Anchor(work.frame.image, Homography{}, people, /*use_lines=*/false);
  if (!anchored) return std::unexpected(anchored.error());
  Background* raw = b.get();
  b->thread =
      std::thread([raw, image = work.frame.image.clone(), frame = work.frame.index, pitch = pitch_,
                   people, lines = options_.line_calibration, line_search = work.plan.line_search] {
        // Below the pipeline's threads: on a busy machine the frames keep the
        // cores and the calibration takes what is left (Linux: a thread's nice).
        setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), kBackgroundNice);
        raw->result.emplace(CalibrateImage(image, frame, pitch, people, lines, line_search));
        raw->done.store(true);
      });
  background_ = std::move(b);
  return OkStatus();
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
  TL_ASSIGN_OR_RETURN(work.calibration,
                      tracker_.Anchor(work.frame.image, found->homography, people));
  if (work.calibration.valid) {
    CountAccepted(found->source);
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
  work.camera_motion.reset();
  if (plan.drop_calibration) tracker_.Reset();  // Misaligned for too long.
  if (plan.anchor_given && given_) {
    TL_ASSIGN_OR_RETURN(work.calibration, tracker_.Anchor(work.frame.image, *given_, people));
    work.calibration_step = CalibrationStep::kGiven;
  } else if (tracker_.HasCalibration()) {
    TL_ASSIGN_OR_RETURN(work.calibration,
                        tracker_.Track(work.frame.image, people, plan.refine_lines));
    work.calibration_step = CalibrationStep::kTracked;
    // The flow fit is the camera motion: the track stage need not estimate
    // it again.
    if (work.calibration.image_from_previous) {
      work.camera_motion =
          AffineFromHomography(*work.calibration.image_from_previous, work.frame.image.size());
    }
  } else if (options_.background) {
    // The last homography (cheap) on this frame; the image calibration in
    // the background, its result handed over on a later frame.
    TL_RETURN_IF_ERROR(TryLast(work, people));
    TL_RETURN_IF_ERROR(TryLinesInBackground(work, people));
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

void CalibrateStage::CountAccepted(ImageCalibrationMethod source) {
  ++line_calibrations_;
  if (source == ImageCalibrationMethod::kModel) ++model_calibrations_;
}

void CalibrateStage::SaveState(StateWriter& out) const {
  out.Section("calibrate");
  tracker_.SaveState(out);
  out.Pod(line_tries_);
  out.Pod(line_calibrations_);
  out.Pod(model_calibrations_);
  out.Pod(calibrated_frames_);
  out.Pod(start_pending_);
}

Status CalibrateStage::LoadState(StateReader& in) {
  in.Section("calibrate");
  TL_RETURN_IF_ERROR(tracker_.LoadState(in));
  in.Pod(&line_tries_);
  in.Pod(&line_calibrations_);
  in.Pod(&model_calibrations_);
  in.Pod(&calibrated_frames_);
  in.Pod(&start_pending_);
  return in.status();
}

}  // namespace touchline
