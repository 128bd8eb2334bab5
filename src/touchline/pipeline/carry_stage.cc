#include "touchline/pipeline/carry_stage.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace touchline {

Status CarryStageOptions::Validate() const {
  if (points_per_box < 1) return InvalidArgument("analyze: carry points_per_box must be >= 1");
  if (!(feature_quality > 0 && feature_quality < 1)) {
    return InvalidArgument("analyze: carry feature_quality must be in (0, 1)");
  }
  if (!(feature_spacing_px >= 1))
    return InvalidArgument("analyze: carry feature_spacing_px must be >= 1");
  if (min_points < 1) return InvalidArgument("analyze: carry min_points must be >= 1");
  if (!(max_fb_error_px > 0)) return InvalidArgument("analyze: carry max_fb_error_px must be > 0");
  if (window_px < 3) return InvalidArgument("analyze: carry window_px must be >= 3");
  if (pyramid_levels < 0) return InvalidArgument("analyze: carry pyramid_levels must be >= 0");
  if (!(score_decay > 0 && score_decay <= 1))
    return InvalidArgument("analyze: carry score_decay must be in (0, 1]");
  if (!(min_box_height_px >= 0))
    return InvalidArgument("analyze: carry min_box_height_px must be >= 0");
  if (max_width_px < 0) return InvalidArgument("analyze: carry max_width_px must be >= 0 (0: none)");
  return OkStatus();
}

namespace {

double Median(std::vector<double> v) {
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  double m = v[mid];
  if (v.size() % 2 == 0) {
    m = (m + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid))) / 2;
  }
  return m;
}

// Where a box's corners are looked for: the box itself grown by two
// pixels (its outline against the grass has corners too, which a player in
// a plain shirt needs), clipped to the image.
cv::Rect SearchRect(const Box& b, cv::Size size) {
  const cv::Rect r(static_cast<int>(std::floor(b.x_px - 2)), static_cast<int>(std::floor(b.y_px - 2)),
                   static_cast<int>(std::ceil(b.w_px + 4)), static_cast<int>(std::ceil(b.h_px + 4)));
  return r & cv::Rect(0, 0, size.width, size.height);
}

}  // namespace

double CarryScale(const CarryStageOptions& options, int width) {
  if (options.max_width_px <= 0 || width <= options.max_width_px) return 1.0;
  return static_cast<double>(options.max_width_px) / width;
}

std::vector<cv::Mat> CarryPyramid(const cv::Mat& gray, const CarryStageOptions& options) {
  std::vector<cv::Mat> pyramid;
  if (gray.empty()) return pyramid;
  // With the derivatives: the forward pass needs them on the previous
  // frame, the backward pass on this one.
  cv::buildOpticalFlowPyramid(gray, pyramid, cv::Size(options.window_px, options.window_px),
                              options.pyramid_levels, /*withDerivatives=*/true);
  return pyramid;
}

std::vector<Detection> CarryBoxes(const cv::Mat& previous_gray, const cv::Mat& gray,
                                  const std::vector<Detection>& people,
                                  const CarryStageOptions& options) {
  if (previous_gray.empty() || gray.empty() || previous_gray.size() != gray.size()) return {};
  return CarryBoxes(previous_gray, CarryPyramid(previous_gray, options), CarryPyramid(gray, options),
                    people, options);
}

std::vector<Detection> CarryBoxes(const cv::Mat& previous_gray,
                                  const std::vector<cv::Mat>& previous_pyramid,
                                  const std::vector<cv::Mat>& pyramid,
                                  const std::vector<Detection>& people,
                                  const CarryStageOptions& options,
                                  std::vector<size_t>* carried_from) {
  std::vector<Detection> out;
  if (carried_from) carried_from->clear();
  if (previous_gray.empty() || previous_pyramid.empty() || pyramid.empty() ||
      previous_pyramid[0].size() != pyramid[0].size() ||
      previous_gray.size() != previous_pyramid[0].size())
    return out;
  const cv::Size size = previous_gray.size();
  std::vector<cv::Point2f> from;
  std::vector<int> owner;
  for (size_t i = 0; i < people.size(); ++i) {
    const Box& b = people[i].box;
    if (b.h_px < options.min_box_height_px) continue;
    const cv::Rect r = SearchRect(b, size);
    if (r.width < 2 || r.height < 2) continue;
    std::vector<cv::Point2f> corners;
    cv::goodFeaturesToTrack(previous_gray(r), corners, options.points_per_box,
                            options.feature_quality, options.feature_spacing_px);
    for (const auto& c : corners) {
      from.emplace_back(c.x + r.x, c.y + r.y);
      owner.push_back(static_cast<int>(i));
    }
  }
  if (from.empty()) return out;
  const cv::Size window(options.window_px, options.window_px);
  std::vector<cv::Point2f> to, back;
  std::vector<uchar> ok, ok_back;
  std::vector<float> err;
  cv::calcOpticalFlowPyrLK(previous_pyramid, pyramid, from, to, ok, err, window,
                           options.pyramid_levels);
  cv::calcOpticalFlowPyrLK(pyramid, previous_pyramid, to, back, ok_back, err, window,
                           options.pyramid_levels);
  std::vector<std::vector<double>> dx(people.size()), dy(people.size());
  for (size_t k = 0; k < from.size(); ++k) {
    if (!ok[k] || !ok_back[k]) continue;
    if (std::hypot(back[k].x - from[k].x, back[k].y - from[k].y) > options.max_fb_error_px)
      continue;
    dx[owner[k]].push_back(to[k].x - from[k].x);
    dy[owner[k]].push_back(to[k].y - from[k].y);
  }
  for (size_t i = 0; i < people.size(); ++i) {
    if (static_cast<int>(dx[i].size()) < options.min_points) continue;
    Detection d = people[i];
    d.box.x_px += Median(dx[i]);
    d.box.y_px += Median(dy[i]);
    d.score = static_cast<float>(d.score * options.score_decay);
    out.push_back(d);
    if (carried_from) carried_from->push_back(i);
  }
  return out;
}

namespace {

// The frame's grey image at the carry stage's working scale.
cv::Mat WorkedGray(const cv::Mat& gray, double scale) {
  if (scale >= 1.0 || gray.empty()) return gray;
  cv::Mat small;
  cv::resize(gray, small,
             cv::Size(std::max(1, static_cast<int>(std::lround(gray.cols * scale))),
                      std::max(1, static_cast<int>(std::lround(gray.rows * scale)))),
             0, 0, cv::INTER_AREA);
  return small;
}

// Carries full-frame `people` between two worked images (scale s): boxes
// are shrunk for the search and their motion is scaled back, so a carried
// box keeps its detection's size exactly.
std::vector<Detection> CarryScaled(const cv::Mat& previous_small, const std::vector<cv::Mat>& previous_pyramid,
                                   const std::vector<cv::Mat>& pyramid, const std::vector<Detection>& people,
                                   const CarryStageOptions& options, double s) {
  if (s >= 1.0) return CarryBoxes(previous_small, previous_pyramid, pyramid, people, options);
  std::vector<Detection> shrunk = people;
  for (Detection& d : shrunk) d.box = Box{d.box.x_px * s, d.box.y_px * s, d.box.w_px * s, d.box.h_px * s};
  CarryStageOptions o = options;
  o.min_box_height_px = options.min_box_height_px * s;
  std::vector<size_t> from;
  std::vector<Detection> moved = CarryBoxes(previous_small, previous_pyramid, pyramid, shrunk, o, &from);
  std::vector<Detection> out;
  out.reserve(moved.size());
  for (size_t k = 0; k < moved.size(); ++k) {
    const size_t i = from[k];
    Detection d = people[i];
    d.box.x_px += (moved[k].box.x_px - shrunk[i].box.x_px) / s;
    d.box.y_px += (moved[k].box.y_px - shrunk[i].box.y_px) / s;
    d.score = moved[k].score;
    out.push_back(d);
  }
  return out;
}

}  // namespace

Status CarryStage::Process(FrameWork& work) {
  std::vector<cv::Mat> pyramid;
  const double s = CarryScale(options_, work.frame.image.cols);
  cv::Mat gray;  // At the working scale; made only when needed.
  if (!work.detected && !previous_people_.empty()) {
    gray = WorkedGray(work.Gray(), s);
    if (previous_pyramid_.empty()) previous_pyramid_ = CarryPyramid(previous_gray_, options_);
    pyramid = CarryPyramid(gray, options_);
    work.people = CarryScaled(previous_gray_, previous_pyramid_, pyramid, previous_people_, options_, s);
    carried_ += static_cast<long long>(work.people.size());
    lost_ += static_cast<long long>(previous_people_.size() - work.people.size());
  }
  previous_people_ = work.people;
  if (work.people.empty()) {
    previous_gray_.release();
    pyramid.clear();
  } else {
    previous_gray_ = gray.empty() ? WorkedGray(work.Gray(), s) : gray;
  }
  // A detected frame's pyramid is built when the next frame needs it.
  previous_pyramid_ = std::move(pyramid);
  return OkStatus();
}

void CarryStage::WarmUp(cv::Size frame_size) const {
  if (frame_size.width < 64 || frame_size.height < 64) return;
  const double s = CarryScale(options_, frame_size.width);
  const cv::Mat a = WorkedGray(WarmUpGray(frame_size), s), b = WorkedGray(WarmUpGray(frame_size, 2), s);
  const double w = frame_size.width / 20.0, h = frame_size.height / 8.0;
  const Detection box{Box{frame_size.width / 2.0, frame_size.height / 2.0, w, h}, 0.9f,
                      Role::kPerson, 0};
  (void)CarryScaled(a, CarryPyramid(a, options_), CarryPyramid(b, options_), {box}, options_, s);
}

void CarryStage::OnCut() {
  previous_gray_.release();
  previous_pyramid_.clear();
  previous_people_.clear();
}

void CarryStage::SaveState(StateWriter& out) const {
  out.Section("carry");
  out.Mat(previous_gray_);
  out.PodVector(previous_people_);
  out.Pod(carried_);
  out.Pod(lost_);
}

Status CarryStage::LoadState(StateReader& in) {
  in.Section("carry");
  in.Mat(&previous_gray_);
  previous_pyramid_.clear();  // Rebuilt from previous_gray_ when needed.
  in.PodVector(&previous_people_);
  in.Pod(&carried_);
  in.Pod(&lost_);
  return in.status();
}

}  // namespace touchline
