#include "touchline/calib/image_calibration.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <opencv2/imgproc.hpp>

#include "touchline/calib/homography_estimation.h"
#include "touchline/calib/pitch_tracker.h"

namespace touchline {

std::string_view ToString(ImageCalibrationMethod method) {
  switch (method) {
    case ImageCalibrationMethod::kLines:
      return "lines";
    case ImageCalibrationMethod::kModel:
      return "model";
    case ImageCalibrationMethod::kBoth:
      return "both";
  }
  return "both";
}

Result<ImageCalibrationMethod> ImageCalibrationMethodFromString(std::string_view text) {
  if (text == "lines") return ImageCalibrationMethod::kLines;
  if (text == "model") return ImageCalibrationMethod::kModel;
  if (text == "both") return ImageCalibrationMethod::kBoth;
  return InvalidArgument(
      fmt::format("unknown calibration method '{}' (expected lines, model or both)", text));
}

Status ImageCalibrationOptions::Validate() const {
  TL_RETURN_IF_ERROR(landmarks.Validate());
  TL_RETURN_IF_ERROR(lines.Validate());
  if (min_landmarks < 4) return InvalidArgument("image_calibration.min_landmarks must be >= 4");
  if (!(inlier_threshold_px > 0))
    return InvalidArgument("image_calibration.inlier_threshold_px must be > 0");
  if (min_inliers < 4) return InvalidArgument("image_calibration.min_inliers must be >= 4");
  if (!(min_inlier_share >= 0 && min_inlier_share <= 1) ||
      !(min_strong_precision_wide >= 0 && min_strong_precision_wide <= 1)) {
    return InvalidArgument(
        "image_calibration.min_inlier_share and min_strong_precision_wide must be in [0, 1]");
  }
  if (min_strong_inliers < min_inliers) {
    return InvalidArgument("image_calibration.min_strong_inliers must be >= min_inliers");
  }
  if (working_width_px < 160)
    return InvalidArgument("image_calibration.working_width_px must be >= 160");
  for (double g : refine_gates_px) {
    if (!(g > 0)) return InvalidArgument("image_calibration.refine_gates_px values must be > 0");
  }
  if (!(band_px > 0)) return InvalidArgument("image_calibration.band_px must be > 0");
  if (!(min_precision >= 0 && min_precision <= 1)) {
    return InvalidArgument("image_calibration.min_precision must be in [0, 1]");
  }
  if (min_supported_markings < 0 || min_marking_support < 1) {
    return InvalidArgument(
        "image_calibration: min_supported_markings must be >= 0 and min_marking_support >= 1");
  }
  return OkStatus();
}

Result<std::unique_ptr<ImageCalibrator>> ImageCalibrator::Create(
    const ImageCalibrationOptions& options) {
  TL_RETURN_IF_ERROR(options.Validate());
  auto c = std::unique_ptr<ImageCalibrator>(new ImageCalibrator(options));
  if (options.method != ImageCalibrationMethod::kLines) {
    TL_ASSIGN_OR_RETURN(c->model_, PitchLandmarkModel::Load(options.landmarks));
  }
  return c;
}

namespace {

cv::Matx33d Scaling(double s) { return {s, 0, 0, 0, s, 0, 0, 0, 1}; }

// Inliers of the landmarks under h (full-frame px) and their RMS.
int CountInliers(const Homography& h, const std::vector<Correspondence>& points,
                 double threshold_px, double* rms) {
  int n = 0;
  double sq = 0;
  for (const auto& c : points) {
    const auto q = ProjectToImage(h, c.pitch_m);
    if (!q) continue;
    const double d = cv::norm(*q - c.image_px);
    if (d <= threshold_px) {
      ++n;
      sq += d * d;
    }
  }
  *rms = n ? std::sqrt(sq / n) : 0;
  return n;
}

// Distinct markings with at least min_support samples within band_px.
int SupportedMarkings(const cv::Mat& dist, const PitchModel& pitch, const Homography& h,
                      double band_px, int min_support) {
  auto markings = SampleMarkings(pitch, 1.0);
  if (!markings) return 0;
  int supported = 0;
  for (const auto& m : *markings) {
    int support = 0;
    for (const auto& p : m.points_m) {
      const auto q = ProjectToImage(h, p);
      if (!q || q->x < 0 || q->y < 0 || q->x > dist.cols - 1 || q->y > dist.rows - 1) continue;
      if (dist.at<float>(static_cast<int>(q->y), static_cast<int>(q->x)) <= band_px) ++support;
    }
    if (support >= min_support) ++supported;
  }
  return supported;
}

}  // namespace

Result<ImageCalibration> ImageCalibrator::FromModel(const cv::Mat& bgr, const PitchModel& pitch,
                                                    const std::vector<Box>& exclude,
                                                    ImageCalibration* attempt) {
  const ImageCalibrationOptions& o = options_;
  ImageCalibration scratch;
  ImageCalibration& out = attempt ? *attempt : scratch;
  out = ImageCalibration{};
  out.source = ImageCalibrationMethod::kModel;
  TL_ASSIGN_OR_RETURN(cv::Mat heatmaps, model_->Heatmaps(bgr));
  out.detected = DecodeLandmarkHeatmaps(heatmaps, bgr.size(), kPitchLandmarkStride,
                                        o.landmarks.min_confidence);
  out.landmarks = static_cast<int>(out.detected.size());
  if (out.landmarks < o.min_landmarks) {
    return NotFound(fmt::format("landmark model: only {} pitch landmarks found (need {})",
                                out.landmarks, o.min_landmarks));
  }
  // Two keypoints found at one image point (the model hesitating between
  // symmetric ones, e.g. the left and right box arcs): keep the more
  // confident, since the pair would make the fit degenerate.
  std::vector<PitchLandmark> kept;
  const double same_px = 0.01 * bgr.cols;
  for (const auto& l : out.detected) {
    bool drop = false;
    for (const auto& other : out.detected) {
      if (&other == &l || cv::norm(other.image_px - l.image_px) > same_px) continue;
      if (other.confidence > l.confidence ||
          (other.confidence == l.confidence && other.index < l.index))
        drop = true;
    }
    if (!drop) kept.push_back(l);
  }
  std::vector<Correspondence> points;
  for (const auto& l : kept) {
    const auto kp = FindDataset32Keypoint(pitch, l.index);
    if (!kp) continue;
    points.push_back({l.image_px, kp->position_m, kp->name});
  }
  if (static_cast<int>(points.size()) < o.min_landmarks) {
    return NotFound(fmt::format("landmark model: only {} distinct pitch landmarks found (need {})",
                                points.size(), o.min_landmarks));
  }
  const double threshold = o.inlier_threshold_px * bgr.cols / 1920.0;
  HomographyOptions ho;
  ho.method = HomographyMethod::kMagsac;
  ho.reprojection_threshold_px = threshold;
  ho.max_iterations = 2000;
  auto fit = EstimateHomography(points, ho);
  if (!fit)
    return NotFound(fmt::format("landmark model: no homography from {} landmarks: {}",
                                points.size(), fit.error().message));
  Homography h = fit->homography;

  // Lines at the working scale; the polish there, the result back in full-frame px.
  const double scale = std::min(1.0, static_cast<double>(o.working_width_px) / bgr.cols);
  cv::Mat work = bgr;
  std::vector<Box> work_exclude = exclude;
  if (scale < 1.0) {
    cv::resize(bgr, work, cv::Size(), scale, scale, cv::INTER_AREA);
    for (Box& b : work_exclude)
      b = Box{b.x_px * scale, b.y_px * scale, b.w_px * scale, b.h_px * scale};
  }
  const cv::Mat mask =
      KeepLineShapedComponents(DetectPitchLinePixels(work, work_exclude, o.lines.lines), o.lines);
  out.line_pixels = cv::countNonZero(mask);
  const cv::Mat dist = LineDistanceMap(mask);
  auto to_work = Homography::FromImageFromPitch(Scaling(scale) * h.image_from_pitch);
  if (!to_work) return NotFound("landmark model: singular homography");
  Homography hw = *to_work;
  double rms0 = 0;
  const int inliers0 = CountInliers(h, points, threshold, &rms0);
  const auto align0 = AlignmentScore(dist, pitch, hw, work_exclude, o.band_px);
  PitchTrackerOptions polish;
  polish.lines = o.lines.lines;
  polish.refine_gates_px = o.refine_gates_px;
  polish.min_refine_samples = 20;
  if (auto refined = RefineHomographyToLines(dist, pitch, hw, work_exclude, polish)) {
    const auto align1 = AlignmentScore(dist, pitch, *refined, work_exclude, o.band_px);
    auto full = Homography::FromImageFromPitch(Scaling(1.0 / scale) * refined->image_from_pitch);
    if (full && align1 && (!align0 || *align1 >= *align0)) {
      double rms1 = 0;
      const int inliers1 = CountInliers(*full, points, threshold, &rms1);
      // The polish must keep the landmarks: lines alone can slide the fit
      // onto a neighbouring marking.
      if (inliers1 >= inliers0) {
        h = *full;
        hw = *refined;
        out.polished = true;
      }
    }
  }
  out.homography = h;
  out.landmark_inliers = CountInliers(h, points, threshold, &out.landmark_rms_px);
  out.precision = AlignmentScore(dist, pitch, hw, work_exclude, o.band_px).value_or(0);
  out.precision_wide = AlignmentScore(dist, pitch, hw, work_exclude, 2 * o.band_px).value_or(0);
  out.supported_markings = SupportedMarkings(dist, pitch, hw, o.band_px, o.min_marking_support);
  const double inlier_share =
      static_cast<double>(out.landmark_inliers) / std::max(1, out.landmarks);
  out.quality = out.precision + inlier_share > 0
                    ? 2 * out.precision * inlier_share / (out.precision + inlier_share)
                    : 0;
  if (out.landmark_inliers < o.min_inliers || inlier_share < o.min_inlier_share) {
    return NotFound(
        fmt::format("landmark model: only {} of {} landmarks agree with one homography (need {} "
                    "and a share of {:.2f})",
                    out.landmark_inliers, out.landmarks, o.min_inliers, o.min_inlier_share));
  }
  const bool lines_agree =
      out.precision >= o.min_precision && out.supported_markings >= o.min_supported_markings;
  const bool strong = out.landmark_inliers >= o.min_strong_inliers &&
                      out.precision_wide >= o.min_strong_precision_wide;
  if (!lines_agree && !strong) {
    return NotFound(fmt::format(
        "landmark model: {} inlier landmarks, and the pitch lines do not confirm the fit "
        "(precision {:.2f} on {} "
        "marking(s); need {:.2f} on {}, or {} inliers and {:.2f} within twice the band)",
        out.landmark_inliers, out.precision, out.supported_markings, o.min_precision,
        o.min_supported_markings, o.min_strong_inliers, o.min_strong_precision_wide));
  }
  return out;
}

Result<ImageCalibration> ImageCalibrator::Calibrate(const cv::Mat& bgr, const PitchModel& pitch,
                                                    const std::vector<Box>& exclude,
                                                    ImageCalibration* model_attempt) {
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    return InvalidArgument("calibration from the image: the frame must be a non-empty BGR image");
  }
  std::string refusal;
  if (options_.method != ImageCalibrationMethod::kLines) {
    auto m = FromModel(bgr, pitch, exclude, model_attempt);
    if (m) return m;
    if (m.error().code != ErrorCode::kNotFound ||
        options_.method == ImageCalibrationMethod::kModel) {
      return std::unexpected(m.error());
    }
    refusal = m.error().message;
  }
  auto lines = CalibrateFromLines(bgr, pitch, exclude, options_.lines);
  if (!lines) {
    if (refusal.empty()) return std::unexpected(lines.error());
    return NotFound(fmt::format("{}; {}", refusal, lines.error().message));
  }
  ImageCalibration out;
  out.source = ImageCalibrationMethod::kLines;
  out.homography = lines->homography;
  out.precision = lines->precision;
  out.recall = lines->recall;
  out.quality = lines->score;
  out.supported_markings = lines->supported_markings;
  out.line_pixels = lines->line_pixels;
  out.model_refusal = refusal;
  return out;
}

Result<ImageCalibration> CalibrateFromImage(const cv::Mat& bgr, const PitchModel& pitch,
                                            const std::vector<Box>& exclude,
                                            const ImageCalibrationOptions& options) {
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<ImageCalibrator>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  TL_RETURN_IF_ERROR(options.Validate());
  // One loaded model per model path; the options of this call apply.
  const std::string key =
      options.method == ImageCalibrationMethod::kLines
          ? std::string("<lines>")
          : (options.landmarks.model_path.empty() ? DefaultPitchLandmarkModelPath()
                                                  : options.landmarks.model_path);
  auto it = cache.find(key);
  if (it == cache.end()) {
    TL_ASSIGN_OR_RETURN(auto calibrator, ImageCalibrator::Create(options));
    it = cache.emplace(key, std::move(calibrator)).first;
  }
  it->second->options_ = options;
  return it->second->Calibrate(bgr, pitch, exclude);
}

}  // namespace touchline
