// Ball trackers on a real clip (no ground truth): the default detector on
// every frame, camera motion as in analyze, then the greedy and the Kalman
// ball trackers (with and without the detection window) on the same
// detections. Prints frames with a ball detection, frames each tracker gives
// a ball, window passes and times as JSON; with a folder, also writes every
// 20th frame (and every 5th predicted one) as PNG with the ball candidates
// (yellow), the greedy ball (red) and the Kalman ball (blue; thin when
// predicted) to look at.
//
//   build/bench/ball_tracker_bench VIDEO [PNG_DIR]
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "touchline/detect/detector.h"
#include "touchline/track/ball_tracker.h"
#include "touchline/track/camera_motion.h"
#include "touchline/util/log.h"

using namespace touchline;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: ball_tracker_bench VIDEO [PNG_DIR]\n";
    return 2;
  }
  const std::string png_dir = argc > 2 ? argv[2] : "";
  if (!png_dir.empty()) std::filesystem::create_directories(png_dir);
  DetectorOptions o;  // As analyze: default model at 960x544, pitch mask on.
  o.model_path = DefaultDetectorModel();
  o.input_width_px = 960;
  o.input_height_px = 544;
  o.pitch_mask.enabled = true;
  o.role_min_score[Role::kBall] = 0.1f;
  o.threads = 2;
  BallTrackerOptions greedy_options, kalman_options;
  greedy_options.kind = BallTrackerKind::kGreedy;
  kalman_options.kind = BallTrackerKind::kKalman;
  DetectorOptions w = o;
  w.pitch_mask.enabled = false;
  w.input_width_px = kalman_options.kalman.window_width_px;
  w.input_height_px = kalman_options.kalman.window_height_px;
  auto detector = Detector::Create(o);
  auto window = Detector::Create(w);
  if (!detector || !window) {
    std::cerr << (detector ? window.error() : detector.error()).ToString() << "\n";
    return 1;
  }
  auto greedy = CreateBallTracker(greedy_options);
  auto kalman = CreateBallTracker(kalman_options, window->get());
  auto kalman_no_window = CreateBallTracker(kalman_options);
  if (!greedy || !kalman || !kalman_no_window) return 1;
  CameraMotionTracker camera_motion{CameraMotionOptions{}};
  cv::VideoCapture cap(argv[1]);
  if (!cap.isOpened()) {
    std::cerr << "cannot open " << argv[1] << "\n";
    return 1;
  }
  const double fps = cap.get(cv::CAP_PROP_FPS) > 0 ? cap.get(cv::CAP_PROP_FPS) : 25.0;
  cv::Mat frame;
  int f = 0, with_detection = 0, greedy_out = 0, kalman_out = 0, kalman_visible = 0,
      no_window_out = 0;
  double detect_s = 0, kalman_s = 0;
  while (cap.read(frame)) {
    const double t0 = MonotonicSeconds();
    auto dets = (*detector)->Detect(frame);
    detect_s += MonotonicSeconds() - t0;
    if (!dets) return 1;
    std::vector<Detection> balls, people;
    std::vector<Box> boxes;
    for (const auto& d : *dets) {
      if (d.role == Role::kBall) {
        balls.push_back(d);
      } else {
        people.push_back(d);
        boxes.push_back(d.box);
      }
    }
    with_detection += !balls.empty();
    BallFrame bf;
    bf.frame = f;
    bf.time_ms = f * 1000.0 / fps;
    bf.balls = balls;
    bf.people = people;
    bf.image = &frame;
    if (auto m = camera_motion.Process(frame, boxes); m && m->valid)
      bf.image_from_previous = m->image_from_previous;
    auto g = (*greedy)->Update(bf);
    const double t1 = MonotonicSeconds();
    auto k = (*kalman)->Update(bf);
    kalman_s += MonotonicSeconds() - t1;
    auto n = (*kalman_no_window)->Update(bf);
    if (!g || !k || !n) return 1;
    greedy_out += g->has_value();
    kalman_out += k->has_value();
    kalman_visible += *k && (*k)->visible;
    no_window_out += n->has_value();
    const bool predicted = *k && !(*k)->visible;
    if (!png_dir.empty() && (f % 20 == 0 || (predicted && f % 5 == 0))) {
      cv::Mat out = frame.clone();
      for (const auto& b : balls) {
        cv::rectangle(out, cv::Rect(b.box.x_px - 3, b.box.y_px - 3, b.box.w_px + 6, b.box.h_px + 6),
                      {0, 255, 255}, 1);
      }
      if (*g) cv::circle(out, {int((*g)->foot_px.x), int((*g)->foot_px.y)}, 12, {0, 0, 255}, 2);
      if (*k)
        cv::circle(out, {int((*k)->foot_px.x), int((*k)->foot_px.y)}, 8, {255, 0, 0},
                   predicted ? 1 : 2);
      cv::putText(out,
                  fmt::format("frame {}: {} candidates, greedy {}, kalman {}", f, balls.size(),
                              *g ? "ball" : "-", *k ? (predicted ? "predicted" : "ball") : "-"),
                  {10, out.rows - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {255, 255, 255}, 1);
      cv::imwrite(fmt::format("{}/frame{:03d}.png", png_dir, f), out);
    }
    ++f;
  }
  std::cout << fmt::format(
      "{{\"frames\": {}, \"frames_with_ball_detection\": {}, \"greedy_frames\": {}, "
      "\"kalman_frames\": {}, "
      "\"kalman_visible_frames\": {}, \"kalman_without_window_frames\": {}, \"window_passes\": {}, "
      "\"detect_ms_per_frame\": {:.1f}, \"kalman_ms_per_frame\": {:.1f}}}\n",
      f, with_detection, greedy_out, kalman_out, kalman_visible, no_window_out,
      (*kalman)->WindowPasses(), f > 0 ? 1000 * detect_s / f : 0.0,
      f > 0 ? 1000 * kalman_s / f : 0.0);
  return 0;
}
