#include "touchline/pipeline/ball_tracking_eval.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <set>

#include "touchline/detect/yolo_dataset.h"
#include "touchline/io/soccertrack.h"
#include "touchline/util/log.h"
#include "touchline/util/random.h"

namespace touchline {
namespace {

// SoccerTrack's ball object (io/soccertrack.h: id = 100 * TeamID + PlayerID).
constexpr std::int64_t kSoccerTrackBallId = 300;

double Distance(Point2 a, Point2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

Status CheckProbability(std::string_view field, double v) {
  if (!std::isfinite(v) || v < 0 || v > 1) {
    return InvalidArgument(fmt::format("eval ball: {} = {}: must be in [0, 1]", field, v));
  }
  return OkStatus();
}

Status CheckPositive(std::string_view field, double v) {
  if (!std::isfinite(v) || v <= 0)
    return InvalidArgument(fmt::format("eval ball: {} = {}: must be > 0", field, v));
  return OkStatus();
}

void Finish(BallTrackScore* s, double error_sum, const std::set<track_id_t>& ids) {
  s->recall = s->truth_frames > 0 ? static_cast<double>(s->true_positives) / s->truth_frames : 0.0;
  s->precision =
      s->output_frames > 0 ? static_cast<double>(s->true_positives) / s->output_frames : 1.0;
  s->mean_error_px = s->true_positives > 0 ? error_sum / s->true_positives : 0.0;
  s->tracks = static_cast<int>(ids.size());
}

OrderedJson ScoreToJson(const BallTrackScore& s) {
  OrderedJson j;
  j["tracker"] = s.tracker;
  j["frames"] = s.frames;
  j["truth_frames"] = s.truth_frames;
  j["output_frames"] = s.output_frames;
  j["true_positives"] = s.true_positives;
  j["recall"] = s.recall;
  j["precision"] = s.precision;
  j["predicted_outputs"] = s.predicted_outputs;
  j["predicted_true_positives"] = s.predicted_true_positives;
  j["mean_error_px"] = s.mean_error_px;
  j["tracks"] = s.tracks;
  return j;
}

}  // namespace

Status SoccerTrackBallEvalOptions::Validate() const {
  if (bbdf_path.empty()) return InvalidArgument("eval ball: no SoccerTrack bbdf file given");
  if (first_frame < 0 || last_frame < 0 || (last_frame > 0 && last_frame < first_frame)) {
    return InvalidArgument(
        fmt::format("eval ball: frame range {}-{}: must be 1-based with first <= last", first_frame,
                    last_frame));
  }
  TL_RETURN_IF_ERROR(CheckPositive("fps", fps));
  TL_RETURN_IF_ERROR(ball.Validate());
  TL_RETURN_IF_ERROR(players.Validate());
  TL_RETURN_IF_ERROR(CheckProbability("occlusion_miss_rate", occlusion_miss_rate));
  if (!std::isfinite(clutter_per_frame) || clutter_per_frame < 0 || clutter_per_frame > 100) {
    return InvalidArgument(
        fmt::format("eval ball: clutter_per_frame = {}: must be in [0, 100]", clutter_per_frame));
  }
  TL_RETURN_IF_ERROR(CheckPositive("match_radius_px", match_radius_px));
  return OkStatus();
}

Result<BallEvalReport> EvaluateBallTrackersOnSoccerTrack(
    const SoccerTrackBallEvalOptions& o,
    const std::vector<std::pair<std::string, BallTrackerOptions>>& trackers) {
  TL_RETURN_IF_ERROR(o.Validate());
  for (const auto& [name, t] : trackers) {
    if (auto s = t.Validate(); !s)
      return std::unexpected(s.error().WithContext(fmt::format("tracker {}", name)));
  }
  TL_ASSIGN_OR_RETURN(std::vector<MotRow> rows, ReadSoccerTrackBoxes(o.bbdf_path));
  std::vector<MotRow> ball_gt, player_gt;
  for (const auto& r : rows) {
    if (o.first_frame > 0 && r.frame < o.first_frame) continue;
    if (o.last_frame > 0 && r.frame > o.last_frame) continue;
    (r.id == kSoccerTrackBallId ? ball_gt : player_gt).push_back(r);
  }
  if (ball_gt.empty()) {
    return InvalidArgument(fmt::format("{}: no ball (object {}) in frames {}-{}", o.bbdf_path,
                                       kSoccerTrackBallId, o.first_frame, o.last_frame));
  }
  SynthDetectionsOptions ball_synth = o.ball;
  ball_synth.fp_rate = 0;  // False balls come from the clutter model below.
  TL_ASSIGN_OR_RETURN(std::vector<MotRow> ball_det, SynthesizeDetections(ball_gt, ball_synth));
  TL_ASSIGN_OR_RETURN(std::vector<MotRow> player_det, SynthesizeDetections(player_gt, o.players));

  std::map<frame_index_t, Box> truth;
  std::map<frame_index_t, std::vector<Box>> players_truth;
  std::map<frame_index_t, std::vector<Detection>> balls, people;
  for (const auto& r : ball_gt) truth[r.frame] = r.box;
  for (const auto& r : player_gt) players_truth[r.frame].push_back(r.box);
  for (const auto& r : player_det)
    people[r.frame].push_back({r.box, static_cast<float>(r.conf), Role::kPlayer, 2});
  Rng rng(o.seed ^ 0x9e3779b97f4a7c15ULL);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (const auto& r : ball_det) {
    // Hidden at the feet: the ball's centre inside a player's box.
    const Point2 c = r.box.Center();
    bool occluded = false;
    for (const auto& b : players_truth[r.frame]) {
      occluded = occluded || (c.x >= b.x_px && c.x <= b.x_px + b.w_px && c.y >= b.y_px &&
                              c.y <= b.y_px + b.h_px);
    }
    if (occluded && u01(rng) < o.occlusion_miss_rate) continue;
    balls[r.frame].push_back({r.box, static_cast<float>(r.conf), Role::kBall, 0});
  }
  std::poisson_distribution<int> clutter(o.clutter_per_frame);
  long long det_total = 0, det_true = 0, det_frames_hit = 0;
  for (const auto& [frame, gt] : truth) {
    const auto& ps = players_truth[frame];
    const int n = o.clutter_per_frame > 0 && !ps.empty() ? clutter(rng) : 0;
    for (int k = 0; k < n; ++k) {
      const Box& p = ps[std::uniform_int_distribution<size_t>(0, ps.size() - 1)(rng)];
      const bool feet = u01(rng) < 0.7;
      const double cx = p.x_px + p.w_px * u01(rng);
      const double cy =
          feet ? p.y_px + p.h_px - 0.1 * p.h_px * u01(rng) : p.y_px + 0.15 * p.h_px * u01(rng);
      const float score = static_cast<float>(0.05 + 0.65 * u01(rng));
      balls[frame].push_back({Box::FromCenter(cx, cy, gt.w_px, gt.h_px), score, Role::kBall, 0});
    }
    bool hit = false;
    for (const auto& d : balls[frame]) {
      ++det_total;
      const bool t = Distance(d.box.Center(), gt.Center()) <= o.match_radius_px;
      det_true += t;
      hit = hit || t;
    }
    det_frames_hit += hit;
  }

  BallEvalReport report;
  report.source = o.bbdf_path;
  report.detection_recall = static_cast<double>(det_frames_hit) / truth.size();
  report.detection_precision = det_total > 0 ? static_cast<double>(det_true) / det_total : 1.0;
  const frame_index_t first = truth.begin()->first, last = truth.rbegin()->first;
  for (const auto& [name, topt] : trackers) {
    TL_ASSIGN_OR_RETURN(auto tracker, CreateBallTracker(topt, nullptr));
    BallTrackScore s;
    s.tracker = name;
    double error_sum = 0;
    std::set<track_id_t> ids;
    for (frame_index_t f = first; f <= last; ++f) {
      BallFrame bf;
      bf.frame = f;
      bf.time_ms = (f - first) * 1000.0 / o.fps;
      const auto& b = balls[f];
      const auto& p = people[f];
      bf.balls = b;
      bf.people = p;
      TL_ASSIGN_OR_RETURN(auto out, tracker->Update(bf));
      ++s.frames;
      const auto gt = truth.find(f);
      if (gt != truth.end()) ++s.truth_frames;
      if (!out) continue;
      ++s.output_frames;
      ids.insert(out->track_id);
      if (!out->visible) ++s.predicted_outputs;
      if (gt == truth.end()) continue;
      const double e = Distance(out->foot_px, gt->second.Center());
      if (e <= o.match_radius_px) {
        ++s.true_positives;
        error_sum += e;
        if (!out->visible) ++s.predicted_true_positives;
      }
    }
    Finish(&s, error_sum, ids);
    report.trackers.push_back(s);
  }
  return report;
}

Status WindowBallEvalOptions::Validate() const {
  if (dataset_dir.empty()) return InvalidArgument("eval ball: no --dataset given");
  if (!std::isfinite(prior_error_px) || prior_error_px < 0) {
    return InvalidArgument(
        fmt::format("eval ball: prior_error_px = {}: must be >= 0", prior_error_px));
  }
  if (!std::isfinite(match_radius_px) || match_radius_px < 0) {
    return InvalidArgument(
        fmt::format("eval ball: match_radius_px = {}: must be >= 0", match_radius_px));
  }
  TL_RETURN_IF_ERROR(CheckProbability("min_score", min_score));
  if ((unstretch_width_px > 0) != (unstretch_height_px > 0) || unstretch_width_px < 0 ||
      unstretch_height_px < 0) {
    return InvalidArgument(fmt::format("eval ball: unstretch size {}x{}: give both sides, positive",
                                       unstretch_width_px, unstretch_height_px));
  }
  const int ww = window_detector.input_width_px, wh = window_detector.input_height_px;
  if (ww <= 0 || wh <= 0)
    return InvalidArgument("eval ball: the window detector needs an input size");
  if (prior_error_px * std::sqrt(2.0) >= std::min(ww, wh) / 2.0) {
    return InvalidArgument(
        fmt::format("eval ball: prior_error_px = {}: the ball would fall outside a {}x{} window",
                    prior_error_px, ww, wh));
  }
  return OkStatus();
}

Result<WindowBallEvalReport> EvaluateBallWindow(const WindowBallEvalOptions& o) {
  TL_RETURN_IF_ERROR(o.Validate());
  TL_ASSIGN_OR_RETURN(YoloDataset dataset, OpenYoloDataset(o.dataset_dir));
  TL_ASSIGN_OR_RETURN(auto samples, dataset.Samples(o.split));
  int ball_class = -1;
  for (size_t k = 0; k < dataset.yaml.class_names.size(); ++k) {
    const auto& n = dataset.yaml.class_names[k];
    if (n == "ball" || n == "football" || n == "sports ball") ball_class = static_cast<int>(k);
  }
  if (ball_class < 0)
    return InvalidArgument(fmt::format("{}: data.yaml has no ball class", o.dataset_dir));
  DetectorOptions fo = o.frame_detector, wo = o.window_detector;
  wo.tiling.enabled = false;
  wo.pitch_mask.enabled = false;
  TL_ASSIGN_OR_RETURN(auto frame_detector, Detector::Create(fo));
  TL_ASSIGN_OR_RETURN(auto window_detector, Detector::Create(wo));
  const int ww = wo.input_width_px, wh = wo.input_height_px;
  Rng rng(o.seed);
  std::uniform_real_distribution<double> u(-o.prior_error_px, o.prior_error_px);
  WindowBallEvalReport r;
  int frame_out = 0, frame_tp = 0, window_out = 0, window_tp = 0;
  double frame_ms = 0, window_ms = 0;
  int window_passes = 0;
  auto best_ball = [&](const std::vector<Detection>& dets) -> std::optional<Detection> {
    std::optional<Detection> best;
    for (const auto& d : dets) {
      if (d.role == Role::kBall && d.score >= o.min_score && (!best || d.score > best->score))
        best = d;
    }
    return best;
  };
  for (const auto& sample : samples) {
    if (o.max_images > 0 && r.images >= o.max_images) break;
    cv::Mat image = cv::imread(sample.image_path.string(), cv::IMREAD_COLOR);
    if (image.empty())
      return IoError(fmt::format("cannot read image '{}'", sample.image_path.string()));
    if (o.unstretch_width_px > 0) {
      cv::resize(image, image, cv::Size(o.unstretch_width_px, o.unstretch_height_px), 0, 0,
                 cv::INTER_LINEAR);
    }
    TL_ASSIGN_OR_RETURN(
        auto labels,
        ReadYoloLabels(sample.label_path, static_cast<int>(dataset.yaml.class_names.size())));
    ++r.images;
    std::vector<Box> gt;
    for (const auto& l : labels) {
      if (l.class_id == ball_class) gt.push_back(l.ToBox(image.size()));
    }
    const double t0 = MonotonicSeconds();
    TL_ASSIGN_OR_RETURN(auto dets, frame_detector->Detect(image));
    frame_ms += 1000.0 * (MonotonicSeconds() - t0);
    auto matches = [&](const Detection& d, const Box& g) {
      const double radius =
          o.match_radius_px > 0 ? o.match_radius_px : std::max(g.w_px, g.h_px) + 4.0;
      return Distance(d.box.Center(), g.Center()) <= radius;
    };
    auto fb = best_ball(dets);
    if (fb) {
      ++frame_out;
      frame_tp += std::any_of(gt.begin(), gt.end(), [&](const Box& g) { return matches(*fb, g); });
    }
    if (gt.empty()) continue;
    ++r.images_with_ball;
    // The window around a prediction near the (first) true ball.
    const Box& g = gt.front();
    const Point2 c{g.Center().x + u(rng), g.Center().y + u(rng)};
    const int w = std::min(ww, image.cols), h = std::min(wh, image.rows);
    const int x0 = std::clamp(static_cast<int>(std::lround(c.x - w / 2.0)), 0, image.cols - w);
    const int y0 = std::clamp(static_cast<int>(std::lround(c.y - h / 2.0)), 0, image.rows - h);
    const double t1 = MonotonicSeconds();
    TL_ASSIGN_OR_RETURN(auto wdets, window_detector->Detect(image(cv::Rect(x0, y0, w, h))));
    window_ms += 1000.0 * (MonotonicSeconds() - t1);
    ++window_passes;
    for (auto& d : wdets) {
      d.box.x_px += x0;
      d.box.y_px += y0;
    }
    if (auto wb = best_ball(wdets)) {
      ++window_out;
      window_tp += matches(*wb, g);
    }
  }
  if (r.images == 0)
    return InvalidArgument(fmt::format("{}: split '{}' has no images", o.dataset_dir, o.split));
  // Frame recall counts images with a ball whose best detection is the ball.
  r.frame_recall =
      r.images_with_ball > 0 ? static_cast<double>(frame_tp) / r.images_with_ball : 0.0;
  r.frame_precision = frame_out > 0 ? static_cast<double>(frame_tp) / frame_out : 1.0;
  r.window_recall =
      r.images_with_ball > 0 ? static_cast<double>(window_tp) / r.images_with_ball : 0.0;
  r.window_precision = window_out > 0 ? static_cast<double>(window_tp) / window_out : 1.0;
  r.frame_ms = frame_ms / r.images;
  r.window_ms = window_passes > 0 ? window_ms / window_passes : 0.0;
  return r;
}

OrderedJson BallEvalReportToJson(const BallEvalReport& report) {
  OrderedJson j;
  j["source"] = report.source;
  j["detection_recall"] = report.detection_recall;
  j["detection_precision"] = report.detection_precision;
  j["trackers"] = OrderedJson::array();
  for (const auto& s : report.trackers) j["trackers"].push_back(ScoreToJson(s));
  return j;
}

OrderedJson WindowBallEvalReportToJson(const WindowBallEvalReport& r) {
  OrderedJson j;
  j["images"] = r.images;
  j["images_with_ball"] = r.images_with_ball;
  j["frame"] = {{"recall", r.frame_recall}, {"precision", r.frame_precision}, {"ms", r.frame_ms}};
  j["window"] = {
      {"recall", r.window_recall}, {"precision", r.window_precision}, {"ms", r.window_ms}};
  return j;
}

}  // namespace touchline
