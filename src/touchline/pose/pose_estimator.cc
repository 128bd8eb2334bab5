#include "touchline/pose/pose_estimator.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include "touchline/util/log.h"
#include "touchline/util/paths.h"

namespace touchline {

Status PoseOptions::Validate() const {
  if (input_width_px <= 0 || input_height_px <= 0 || input_width_px % 4 != 0 ||
      input_height_px % 4 != 0) {
    return InvalidArgument(
        fmt::format("pose input size {}x{}: both sides must be positive multiples of 4",
                    input_width_px, input_height_px));
  }
  for (int c = 0; c < 3; ++c) {
    if (!(std_rgb[c] > 0))
      return InvalidArgument(fmt::format("pose std_rgb[{}] = {} must be > 0", c, std_rgb[c]));
  }
  if (!(box_padding >= 1.0 && box_padding <= 3.0)) {
    return InvalidArgument(fmt::format("pose box_padding {} must lie in [1, 3]", box_padding));
  }
  if (!(min_box_height_px >= 1)) {
    return InvalidArgument(
        fmt::format("pose min_box_height_px {} must be >= 1", min_box_height_px));
  }
  if (!(reliable_min_height_px >= min_box_height_px)) {
    return InvalidArgument(
        fmt::format("pose reliable_min_height_px {} must be >= min_box_height_px {}",
                    reliable_min_height_px, min_box_height_px));
  }
  if (!(keypoint_threshold >= 0 && keypoint_threshold < 1)) {
    return InvalidArgument(
        fmt::format("pose keypoint_threshold {} must lie in [0, 1)", keypoint_threshold));
  }
  if (batch_size < 1 || batch_size > 64) {
    return InvalidArgument(fmt::format("pose batch_size {} must lie in [1, 64]", batch_size));
  }
  return OkStatus();
}

cv::Matx23d CropFromImage(const Box& box, double padding, cv::Size input_size) {
  const double aspect = static_cast<double>(input_size.width) / input_size.height;
  double w = std::max(box.w_px, 1.0) * padding;
  double h = std::max(box.h_px, 1.0) * padding;
  if (w > h * aspect) {
    h = w / aspect;
  } else {
    w = h * aspect;
  }
  const Point2 c = box.Center();
  const double s = input_size.width / w;
  const double x0 = c.x - 0.5 * w, y0 = c.y - 0.5 * h;
  // Continuous coordinates (pixel centres at +0.5, doc/concepts.md) map as
  // u = s (x - x0); warpAffine works in pixel indices (centres at 0).
  return cv::Matx23d(s, 0, s * (0.5 - x0) - 0.5, 0, s, s * (0.5 - y0) - 0.5);
}

namespace {

class HeatmapPoseEstimator final : public PoseEstimator {
 public:
  HeatmapPoseEstimator(PoseOptions options, cv::dnn::Net net)
      : o_(std::move(options)), net_(std::move(net)) {}

  // Runs a probe through the network: checks the output layout and whether
  // a batch of two gives the same heatmaps as two single passes.
  Status Probe() {
    cv::Mat a(o_.input_height_px, o_.input_width_px, CV_8UC3), b = a.clone();
    cv::randu(a, 0, 255);
    cv::randu(b, 0, 255);
    TL_ASSIGN_OR_RETURN(cv::Mat single_a, Forward({a}));
    timing_ = {};
    if (single_a.dims != 4 || single_a.size[1] != kNumCocoKeypoints) {
      std::string shape;
      for (int i = 0; i < single_a.dims; ++i)
        shape += (i ? "x" : "") + std::to_string(single_a.size[i]);
      return Unsupported(
          fmt::format("pose model '{}': output {} is not 1x17xHxW heatmaps", o_.model_path, shape));
    }
    heatmap_size_ = cv::Size(single_a.size[3], single_a.size[2]);
    if (o_.batch_size > 1) {
      // OpenCV logs an error for models that refuse batches (e.g. BatchNorm
      // layers exported in training mode); that is an answer, not a fault.
      const auto level = cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_SILENT);
      auto both = Forward({a, b});
      cv::utils::logging::setLogLevel(level);
      batch_ok_ = false;
      if (both && both->dims == 4 && both->size[0] == 2) {
        const cv::Mat first(3, &both->size[1], CV_32F, both->ptr<float>(0));
        batch_ok_ = cv::norm(first, single_a.reshape(1, 3, &single_a.size[1]), cv::NORM_INF) < 1e-3;
      }
      if (!batch_ok_)
        LogDebug("pose model '{}': batches not supported by OpenCV DNN, one crop per pass",
                 o_.model_path);
    }
    return OkStatus();
  }

  Result<std::vector<std::optional<PoseKeypoints>>> Estimate(
      const cv::Mat& frame, const std::vector<Box>& boxes) override {
    if (frame.empty()) return InvalidArgument("pose: empty frame");
    if (frame.type() != CV_8UC3) return InvalidArgument("pose: frame must be 8-bit BGR");
    timing_ = {};
    std::vector<std::optional<PoseKeypoints>> out(boxes.size());
    const cv::Size input(o_.input_width_px, o_.input_height_px);
    std::vector<size_t> todo;
    std::vector<cv::Matx23d> crops;
    std::vector<cv::Mat> images;
    double t = MonotonicSeconds();
    for (size_t i = 0; i < boxes.size(); ++i) {
      const Box& b = boxes[i];
      if (!(b.h_px >= o_.min_box_height_px) || !(b.w_px >= 1)) continue;
      if (b.Right() <= 0 || b.Bottom() <= 0 || b.x_px >= frame.cols || b.y_px >= frame.rows)
        continue;
      const cv::Matx23d m = CropFromImage(b, o_.box_padding, input);
      cv::Mat crop;
      cv::warpAffine(frame, crop, m, input, cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                     cv::Scalar(0, 0, 0));
      todo.push_back(i);
      crops.push_back(m);
      images.push_back(std::move(crop));
    }
    timing_.crop_ms = 1000 * (MonotonicSeconds() - t);
    const size_t batch = batch_ok_ ? static_cast<size_t>(o_.batch_size) : 1;
    for (size_t start = 0; start < images.size(); start += batch) {
      const size_t end = std::min(images.size(), start + batch);
      std::vector<cv::Mat> chunk(images.begin() + static_cast<long>(start),
                                 images.begin() + static_cast<long>(end));
      t = MonotonicSeconds();
      TL_ASSIGN_OR_RETURN(cv::Mat heat, Forward(chunk));
      cv::Mat heat_flipped;
      if (o_.flip_test) {
        std::vector<cv::Mat> mirrored(chunk.size());
        for (size_t j = 0; j < chunk.size(); ++j) cv::flip(chunk[j], mirrored[j], 1);
        TL_ASSIGN_OR_RETURN(heat_flipped, Forward(mirrored));
      }
      timing_.forward_ms += 1000 * (MonotonicSeconds() - t);
      t = MonotonicSeconds();
      for (size_t j = 0; j < chunk.size(); ++j) {
        const size_t box_index = todo[start + j];
        out[box_index] =
            Decode(heat, heat_flipped, static_cast<int>(j), crops[start + j], boxes[box_index]);
      }
      timing_.decode_ms += 1000 * (MonotonicSeconds() - t);
    }
    timing_.persons = static_cast<int>(images.size());
    return out;
  }

  const PoseOptions& Options() const override { return o_; }
  const PoseTiming& LastTiming() const override { return timing_; }

 private:
  Result<cv::Mat> Forward(const std::vector<cv::Mat>& crops) {
    // blobFromImages: BGR -> RGB, scale to [0, 1]; mean and std applied per
    // channel afterwards (blobFromImages has one scale for all channels).
    cv::Mat blob = cv::dnn::blobFromImages(crops, 1.0 / 255.0, cv::Size(), cv::Scalar(),
                                           /*swapRB=*/true, false, CV_32F);
    const int n = blob.size[0];
    const size_t plane = static_cast<size_t>(o_.input_width_px) * o_.input_height_px;
    for (int i = 0; i < n; ++i) {
      for (int c = 0; c < 3; ++c) {
        float* p = blob.ptr<float>(i, c);
        const float mean = static_cast<float>(o_.mean_rgb[c]);
        const float inv_std = static_cast<float>(1.0 / o_.std_rgb[c]);
        for (size_t k = 0; k < plane; ++k) p[k] = (p[k] - mean) * inv_std;
      }
    }
    try {
      net_.setInput(blob);
      cv::Mat out = net_.forward().clone();
      ++timing_.passes;
      return out;
    } catch (const cv::Exception& e) {
      return Unsupported(
          fmt::format("pose model '{}': forward pass failed: {}", o_.model_path, e.what()));
    }
  }

  // The heatmaps of crop j, averaged with the mirrored pass when there is
  // one, decoded and mapped back to frame pixels.
  PoseKeypoints Decode(const cv::Mat& heat, const cv::Mat& heat_flipped, int j,
                       const cv::Matx23d& crop, const Box& box) const {
    const int hh = heat.size[2], hw = heat.size[3];
    const double stride_x = static_cast<double>(o_.input_width_px) / hw;
    const double stride_y = static_cast<double>(o_.input_height_px) / hh;
    cv::Matx23d image_from_crop;
    cv::invertAffineTransform(crop, image_from_crop);
    PoseKeypoints pose;
    pose.box = box;
    pose.reliable = box.h_px >= o_.reliable_min_height_px;
    double score_sum = 0;
    int score_n = 0;
    for (int k = 0; k < kNumCocoKeypoints; ++k) {
      cv::Mat map(hh, hw, CV_32F, const_cast<float*>(heat.ptr<float>(j, k)));
      cv::Mat averaged;
      if (!heat_flipped.empty()) {
        // The mirrored crop's heatmap of the other side's joint, flipped
        // back. In pixel indices the flip maps input u to W-1-u, i.e. cell h
        // to (W-1)/stride - h = (hw - 1) - h + (1 - 1/stride): after
        // cv::flip, a shift of 1 - 1/stride cells to the right.
        const int kf = FlippedKeypointIndex(k);
        cv::Mat mirrored(hh, hw, CV_32F, const_cast<float*>(heat_flipped.ptr<float>(j, kf))), back;
        cv::flip(mirrored, back, 1);
        const double shift = 1.0 - 1.0 / stride_x;
        cv::warpAffine(back, back, cv::Matx23d(1, 0, shift, 0, 1, 0), back.size(), cv::INTER_LINEAR,
                       cv::BORDER_REPLICATE);
        averaged = 0.5 * (map + back);
        map = averaged;
      }
      Keypoint& kp = pose.keypoints[static_cast<size_t>(k)];
      const auto peak = DecodeHeatmap(map, o_.decoding);
      if (!peak) continue;
      // Training targets put cell h at input pixel index stride * h.
      const double u = stride_x * peak->x, v = stride_y * peak->y;
      kp.x_px = image_from_crop(0, 0) * u + image_from_crop(0, 1) * v + image_from_crop(0, 2) + 0.5;
      kp.y_px = image_from_crop(1, 0) * u + image_from_crop(1, 1) * v + image_from_crop(1, 2) + 0.5;
      kp.score = std::clamp(peak->score, 0.0, 1.0);
      if (kp.score >= o_.keypoint_threshold) {
        score_sum += kp.score;
        ++score_n;
      }
    }
    pose.score = score_n > 0 ? score_sum / score_n : 0.0;
    return pose;
  }

  PoseOptions o_;
  cv::dnn::Net net_;
  cv::Size heatmap_size_;
  bool batch_ok_ = false;
  PoseTiming timing_;
};

}  // namespace

Result<std::unique_ptr<PoseEstimator>> PoseEstimator::Create(const PoseOptions& options) {
  TL_RETURN_IF_ERROR(options.Validate());
  PoseOptions o = options;
  if (o.model_path.empty()) {
    o.model_path = ModelPath("ultralight-simplepose/ultralight-nano-simplepose.onnx").string();
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(o.model_path, ec)) {
    return NotFound(fmt::format(
        "pose model '{}' not found (set --pose-model or TOUCHLINE_MODEL_DIR)", o.model_path));
  }
  cv::dnn::Net net;
  try {
    net = cv::dnn::readNet(o.model_path);
  } catch (const cv::Exception& e) {
    return Unsupported(
        fmt::format("pose model '{}': OpenCV DNN cannot read it: {}", o.model_path, e.what()));
  }
  if (net.empty())
    return Unsupported(
        fmt::format("pose model '{}': OpenCV DNN read an empty network", o.model_path));
  net.enableFusion(o.enable_fusion);
  net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  auto estimator = std::make_unique<HeatmapPoseEstimator>(o, std::move(net));
  TL_RETURN_IF_ERROR(estimator->Probe());
  return std::unique_ptr<PoseEstimator>(std::move(estimator));
}

}  // namespace touchline
