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
                                  const CarryStageOptions& options) {
  std::vector<Detection> out;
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
  }
  return out;
}

Status CarryStage::Process(FrameWork& work) {
  std::vector<cv::Mat> pyramid;
  if (!work.detected && !previous_people_.empty()) {
    if (previous_pyramid_.empty()) previous_pyramid_ = CarryPyramid(previous_gray_, options_);
    pyramid = CarryPyramid(work.Gray(), options_);
    work.people = CarryBoxes(previous_gray_, previous_pyramid_, pyramid, previous_people_, options_);
    carried_ += static_cast<long long>(work.people.size());
    lost_ += static_cast<long long>(previous_people_.size() - work.people.size());
  }
  previous_people_ = work.people;
  if (work.people.empty()) {
    previous_gray_.release();
    pyramid.clear();
  } else {
    previous_gray_ = work.Gray();
  }
  // A detected frame's pyramid is built when the next frame needs it.
  previous_pyramid_ = std::move(pyramid);
  return OkStatus();
}

void CarryStage::WarmUp(cv::Size frame_size) const {
  if (frame_size.width < 64 || frame_size.height < 64) return;
  const cv::Mat a = WarmUpGray(frame_size), b = WarmUpGray(frame_size, 2);
  const double w = frame_size.width / 20.0, h = frame_size.height / 8.0;
  const Detection box{Box{frame_size.width / 2.0, frame_size.height / 2.0, w, h}, 0.9f,
                      Role::kPerson, 0};
  (void)CarryBoxes(a, CarryPyramid(a, options_), CarryPyramid(b, options_), {box}, options_);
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
