#include "touchline/calib/pitch_landmarks.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <opencv2/imgproc.hpp>

namespace touchline {

Status PitchLandmarkOptions::Validate() const {
  if (!(min_confidence > 0 && min_confidence < 1)) {
    return InvalidArgument("pitch_landmarks.min_confidence must be in (0, 1)");
  }
  return OkStatus();
}

std::string DefaultPitchLandmarkModelPath() {
  const char* env = std::getenv("TOUCHLINE_PITCH_LANDMARK_MODEL");
  if (env != nullptr && *env != '\0') return env;
  return (std::filesystem::path(TOUCHLINE_SOURCE_MODEL_DIR) / "pitch-landmarks" /
          "pitch_landmarks.onnx")
      .string();
}

PitchLandmarkModel::PitchLandmarkModel(PitchLandmarkOptions options, cv::dnn::Net net)
    : options_(std::move(options)), net_(std::move(net)) {}

Result<std::unique_ptr<PitchLandmarkModel>> PitchLandmarkModel::Load(
    const PitchLandmarkOptions& options) {
  TL_RETURN_IF_ERROR(options.Validate());
  PitchLandmarkOptions o = options;
  if (o.model_path.empty()) o.model_path = DefaultPitchLandmarkModelPath();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(o.model_path, ec)) {
    return NotFound(
        fmt::format("pitch landmark model '{}' not found (set --landmark-model or "
                    "TOUCHLINE_PITCH_LANDMARK_MODEL)",
                    o.model_path));
  }
  cv::dnn::Net net;
  try {
    net = cv::dnn::readNetFromONNX(o.model_path);
  } catch (const cv::Exception& e) {
    return Unsupported(fmt::format("pitch landmark model '{}': OpenCV DNN cannot read it: {}",
                                   o.model_path, e.what()));
  }
  if (net.empty())
    return Unsupported(fmt::format("pitch landmark model '{}': empty network", o.model_path));
  net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  auto model = std::unique_ptr<PitchLandmarkModel>(new PitchLandmarkModel(o, std::move(net)));
  // One dry run checks the output shape now rather than on the first frame.
  cv::Mat probe(kPitchLandmarkInputHeight, kPitchLandmarkInputWidth, CV_8UC3,
                cv::Scalar(40, 120, 40));
  auto hm = model->Heatmaps(probe);
  if (!hm) return std::unexpected(hm.error());
  return model;
}

Result<cv::Mat> PitchLandmarkModel::Heatmaps(const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    return InvalidArgument("pitch landmarks: the frame must be a non-empty BGR image");
  }
  cv::Mat resized;
  cv::resize(bgr, resized, cv::Size(kPitchLandmarkInputWidth, kPitchLandmarkInputHeight), 0, 0,
             bgr.cols > kPitchLandmarkInputWidth ? cv::INTER_AREA : cv::INTER_LINEAR);
  // RGB / 255, then (x - 0.5) / 0.25, as train/pitch_landmarks/train.py.
  const cv::Mat blob =
      cv::dnn::blobFromImage(resized, 4.0 / 255.0, cv::Size(), cv::Scalar(127.5, 127.5, 127.5),
                             /*swapRB=*/true, /*crop=*/false, CV_32F);
  cv::Mat out;
  try {
    net_.setInput(blob);
    out = net_.forward();
  } catch (const cv::Exception& e) {
    return Unsupported(fmt::format("pitch landmark model '{}': inference failed: {}",
                                   options_.model_path, e.what()));
  }
  const int h = kPitchLandmarkInputHeight / kPitchLandmarkStride,
            w = kPitchLandmarkInputWidth / kPitchLandmarkStride;
  if (out.dims != 4 || out.size[0] != 1 || out.size[1] != kPitchLandmarkCount || out.size[2] != h ||
      out.size[3] != w) {
    return Unsupported(fmt::format("pitch landmark model '{}': output is not 1x{}x{}x{} heatmaps",
                                   options_.model_path, kPitchLandmarkCount, h, w));
  }
  const int sizes[] = {kPitchLandmarkCount, h, w};
  return cv::Mat(3, sizes, CV_32F, out.ptr<float>()).clone();
}

Result<std::vector<PitchLandmark>> PitchLandmarkModel::Detect(const cv::Mat& bgr) {
  TL_ASSIGN_OR_RETURN(cv::Mat hm, Heatmaps(bgr));
  return DecodeLandmarkHeatmaps(hm, bgr.size(), kPitchLandmarkStride, options_.min_confidence);
}

namespace {

// Offset (-0.5..0.5) of the peak of a parabola through the log values at
// -1, 0, +1 (a Gaussian's log is a parabola).
double ParabolaOffset(float left, float centre, float right) {
  const double eps = 1e-6;
  const double l = std::log(std::max<double>(left, eps)),
               c = std::log(std::max<double>(centre, eps)),
               r = std::log(std::max<double>(right, eps));
  const double denom = l - 2 * c + r;
  if (!(denom < -1e-9)) return 0;
  return std::clamp(0.5 * (l - r) / denom, -0.5, 0.5);
}

}  // namespace

std::vector<PitchLandmark> DecodeLandmarkHeatmaps(const cv::Mat& heatmaps, cv::Size image_size,
                                                  int stride, double min_confidence) {
  std::vector<PitchLandmark> out;
  if (heatmaps.dims != 3 || heatmaps.type() != CV_32F) return out;
  const int n = heatmaps.size[0], h = heatmaps.size[1], w = heatmaps.size[2];
  const double input_w = static_cast<double>(w) * stride, input_h = static_cast<double>(h) * stride;
  for (int k = 0; k < n; ++k) {
    const cv::Mat m(h, w, CV_32F, const_cast<float*>(heatmaps.ptr<float>(k)));
    double peak = 0;
    cv::Point at;
    cv::minMaxLoc(m, nullptr, &peak, nullptr, &at);
    if (peak < min_confidence) continue;
    double u = at.x, v = at.y;
    if (at.x > 0 && at.x < w - 1) {
      u += ParabolaOffset(m.at<float>(at.y, at.x - 1), m.at<float>(at.y, at.x),
                          m.at<float>(at.y, at.x + 1));
    }
    if (at.y > 0 && at.y < h - 1) {
      v += ParabolaOffset(m.at<float>(at.y - 1, at.x), m.at<float>(at.y, at.x),
                          m.at<float>(at.y + 1, at.x));
    }
    // Output cell -> input pixel (cell centres) -> normalised -> frame, the
    // inverse of the training targets' mapping.
    const double px = (u + 0.5) * stride - 0.5, py = (v + 0.5) * stride - 0.5;
    PitchLandmark l;
    l.index = k;
    l.image_px = cv::Point2d(px / input_w * image_size.width, py / input_h * image_size.height);
    l.confidence = peak;
    out.push_back(l);
  }
  return out;
}

}  // namespace touchline
