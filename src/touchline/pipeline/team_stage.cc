#include "touchline/pipeline/team_stage.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "touchline/util/log.h"

namespace touchline {

Status TeamStageOptions::Validate() const {
  TL_RETURN_IF_ERROR(torso.Validate());
  TL_RETURN_IF_ERROR(team.Validate());
  TL_RETURN_IF_ERROR(voter.Validate());
  if (fit_samples < 5) return InvalidArgument("analyze: team_fit_samples must be >= 5");
  if (fit_min_frames < 1) return InvalidArgument("analyze: team_fit_min_frames must be >= 1");
  if (!(pitch_length_m > 0) || !(pitch_width_m > 0))
    return InvalidArgument("analyze: team pitch size must be > 0");
  return OkStatus();
}

void TeamStage::WarmUp() const {
  cv::Mat frame(96, 128, CV_8UC3, cv::Scalar(60, 140, 70));  // Grass green (BGR).
  cv::rectangle(frame, cv::Rect(56, 24, 16, 48), cv::Scalar(200, 40, 40), cv::FILLED);
  if (const auto grass = EstimateGrassColor(frame)) {
    (void)ExtractTorsoColor(frame, Box{56, 24, 16, 48}, *grass, options_.torso);
  }
}

Status TeamStage::Process(FrameWork& work) {
  fitted_now_ = false;
  for (track_id_t id : work.removed_tracks) voter_.Forget(id);
  const cv::Mat& image = work.frame.image;
  // Colours: of every person while gathering samples, of the matched ones
  // after; only on detected frames (a carried box is a guess of where the
  // player is, not a fresh look at his shirt).
  std::vector<std::optional<LabColor>> colors(work.people.size());
  if (work.detected) {
    std::vector<char> wanted(work.people.size(), model_ ? 0 : 1);
    for (int p : work.row_person) {
      if (p >= 0) wanted[static_cast<size_t>(p)] = 1;
    }
    if (std::find(wanted.begin(), wanted.end(), 1) != wanted.end()) {
      if (const auto grass = EstimateGrassColor(image)) {
        for (size_t i = 0; i < work.people.size(); ++i) {
          if (!wanted[i]) continue;
          if (auto c = ExtractTorsoColor(image, work.people[i].box, *grass, options_.torso))
            colors[i] = c->lab;
        }
      }
    }
    if (!model_) {
      for (size_t i = 0; i < colors.size(); ++i) {
        if (!colors[i]) continue;
        // With a calibration, only people on the field of play itself feed
        // the team colours: officials and staff along the touchline can be
        // as many as a team in a wide shot and would form a "team".
        if (work.homography) {
          const Point2 foot = work.people[i].box.FootPoint();
          const auto p = ProjectToPitch(*work.homography, {foot.x, foot.y});
          if (!p || p->x < 0 || p->y < 0 || p->x > options_.pitch_length_m ||
              p->y > options_.pitch_width_m)
            continue;
        }
        samples_.push_back(*colors[i]);
      }
      ++sample_frames_;
      if (static_cast<int>(samples_.size()) >= options_.fit_samples &&
          sample_frames_ >= options_.fit_min_frames) {
        if (auto fitted = FitTeamModel(samples_, options_.team)) {
          model_ = *fitted;
          samples_.clear();
          samples_.shrink_to_fit();
          fitted_now_ = true;
          LogInfo("team colours fitted at frame {}: A {} samples, B {}, others {}",
                  work.frame.index, model_->team_count[0], model_->team_count[1],
                  model_->outlier_count);
        }
      }
    }
  }
  std::array<double, 2> x_sum{0, 0};
  std::array<int, 2> x_n{0, 0};
  for (size_t r = 0; r < work.rows.size() && r < work.row_person.size(); ++r) {
    TrackingRow& row = work.rows[r];
    const int p = work.row_person[r];
    if (model_ && p >= 0 && colors[static_cast<size_t>(p)]) {
      TeamContext context;
      if (row.x_m && row.y_m) context.pitch_m = Point2{*row.x_m, *row.y_m};
      context.pitch_length_m = options_.pitch_length_m;
      context.pitch_width_m = options_.pitch_width_m;
      context.team_mean_x_m = team_mean_x_;
      const TeamDecision d =
          ClassifyTeam(*model_, *colors[static_cast<size_t>(p)], context, options_.team);
      voter_.Add(row.track_id, d.team_class, std::max(0.05, d.confidence));
    }
    TeamClass cls = TeamClass::kUnknown;
    if (auto vote = voter_.Get(row.track_id)) cls = vote->team_class;
    row.role = RoleOf(cls);
    row.team = std::string(TeamLetter(cls));
    if (const auto ti = TeamIndexOf(cls); ti && row.role == Role::kPlayer && row.x_m) {
      x_sum[*ti] += *row.x_m;
      ++x_n[*ti];
    }
  }
  for (int t = 0; t < 2; ++t) {
    if (x_n[t] > 0) team_mean_x_[t] = x_sum[t] / x_n[t];
  }
  return OkStatus();
}

void TeamStage::SaveState(StateWriter& out) const {
  out.Section("team");
  voter_.SaveState(out);
  out.Pod(model_);
  out.PodVector(samples_);
  out.Pod(sample_frames_);
  out.Pod(fitted_now_);
  out.Pod(team_mean_x_);
}

Status TeamStage::LoadState(StateReader& in) {
  in.Section("team");
  TL_RETURN_IF_ERROR(voter_.LoadState(in));
  in.Pod(&model_);
  in.PodVector(&samples_);
  in.Pod(&sample_frames_);
  in.Pod(&fitted_now_);
  in.Pod(&team_mean_x_);
  return in.status();
}

}  // namespace touchline
