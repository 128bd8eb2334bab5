#include "touchline/pipeline/render_stage.h"

#include <fmt/format.h>

#include <opencv2/imgproc.hpp>

namespace touchline {

Status RenderStageOptions::Validate() const {
  if (video_codec.size() != 4)
    return InvalidArgument("analyze: video_codec must be a 4-character FourCC");
  if (!(trail_ms >= 0)) return InvalidArgument("analyze: trail_ms must be >= 0");
  return OkStatus();
}

// A shirt colour for drawing: torso means of small players are washed out
// by the grass around them, so near-neutral light colours are drawn white,
// near-neutral dark ones near black, and others with their chroma doubled.
namespace {

cv::Scalar DisplayColor(const LabColor& lab) {
  const double da = lab.a - 128, db = lab.b - 128;
  if (std::hypot(da, db) < 20) {
    const float l = lab.l > 128 ? 245.0f : 40.0f;
    return LabToBgr({l, 128, 128});
  }
  return LabToBgr({lab.l, static_cast<float>(128 + 2 * da), static_cast<float>(128 + 2 * db)});
}

}  // namespace

RenderStyle StyleFor(const std::optional<TeamModel>& model) {
  RenderStyle style;
  // Officials in magenta: a colour almost no kit uses.
  style.referee_bgr = cv::Scalar(255, 0, 255);
  if (model) {
    const cv::Scalar a = DisplayColor(model->team_lab[0]);
    const cv::Scalar b = DisplayColor(model->team_lab[1]);
    // Two kits that look alike on screen (grey-green shirts on grass) would
    // make the teams indistinguishable: draw a fixed contrasting pair then
    // (red / blue, as the web overlay does; summary.json keeps the kit colours).
    constexpr double kMinDistance = 120;
    if (cv::norm(a - b) < kMinDistance) {
      style.team_bgr = {cv::Scalar(70, 57, 230), cv::Scalar(255, 134, 58)};
    } else {
      style.team_bgr = {a, b};
    }
  }
  return style;
}

std::optional<int> TeamIndexFromLetter(const std::string& team) {
  if (team == "A") return 0;
  if (team == "B") return 1;
  return std::nullopt;
}

Status VideoRenderer::Open(const std::filesystem::path& dir, cv::Size frame_size, double fps) {
  VideoWriterOptions vo;
  vo.codec = o_.video_codec;
  vo.fps = fps > 0 ? fps : 25.0;
  TL_ASSIGN_OR_RETURN(auto annotated, VideoWriter::Open(dir / "annotated.mp4", frame_size, vo));
  TL_ASSIGN_OR_RETURN(auto radar,
                      VideoWriter::Open(dir / "radar.mp4", RadarSize(pitch_, radar_options_), vo));
  annotated_.emplace(std::move(annotated));
  radar_.emplace(std::move(radar));
  return OkStatus();
}

Status VideoRenderer::Write(const cv::Mat& image, const FrameRecord& record,
                            const std::vector<TrackingRow>& rows,
                            const std::vector<const PoseKeypoints*>& poses) {
  std::vector<RenderObject> objects;
  for (const auto& r : rows) {
    auto& trail = trails_[r.track_id];
    trail.emplace_back(r.time_ms, r.foot_px);
    while (!trail.empty() && trail.front().first < r.time_ms - o_.trail_ms) trail.pop_front();
    RenderObject obj;
    obj.track_id = r.track_id;
    obj.role = r.role;
    obj.team = TeamIndexFromLetter(r.team);
    obj.box = r.box;
    obj.visible = r.visible;
    if (r.x_m && r.y_m) obj.pitch_m = Point2{*r.x_m, *r.y_m};
    for (const auto& [ms, p] : trail) obj.trail_px.push_back(p);
    objects.push_back(std::move(obj));
  }
  // Forget trails of tracks not seen for a while (bounded memory).
  for (auto it = trails_.begin(); it != trails_.end();) {
    if (it->second.empty() || it->second.back().first < record.time_ms - o_.trail_ms) {
      it = trails_.erase(it);
    } else {
      ++it;
    }
  }
  cv::Mat annotated = image.clone();
  std::vector<cv::Point2d> view;
  if (record.image_from_pitch) {
    if (auto h = Homography::FromImageFromPitch(*record.image_from_pitch)) {
      DrawPitchOverlay(annotated, pitch_, *h, cv::Scalar(0, 255, 255), 1);
      if (auto region =
              ComputeValidityRegion(*h, image.size(), pitch_.length_m(), pitch_.width_m())) {
        view = region->polygon_m;
      }
    }
  }
  DrawAnnotations(annotated, objects, style_);
  for (const PoseKeypoints* pose : poses) {
    std::optional<int> team;
    Role role = Role::kPlayer;
    for (const auto& r : rows) {
      if (r.track_id == pose->track_id) {
        team = TeamIndexFromLetter(r.team);
        role = r.role;
      }
    }
    DrawSkeleton(annotated, *pose, style_.ColorOf(role, team));
  }
  cv::putText(annotated,
              fmt::format("frame {}  {:.0f} ms{}", record.frame, record.time_ms,
                          record.calibrated ? "" : "  (no calibration)"),
              {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  TL_RETURN_IF_ERROR(annotated_->Write(annotated));
  TL_RETURN_IF_ERROR(radar_->Write(RenderRadar(pitch_, objects, view, style_, radar_options_)));
  return OkStatus();
}

Status VideoRenderer::Close() {
  if (annotated_) TL_RETURN_IF_ERROR(annotated_->Close());
  if (radar_) TL_RETURN_IF_ERROR(radar_->Close());
  return OkStatus();
}

Status RenderStage::Process(FrameWork& work) {
  if (!open_) {
    TL_RETURN_IF_ERROR(renderer_.Open(dir_, work.frame.image.size(), fps_));
    open_ = true;
  }
  if (work.cut) renderer_.Reset();
  FrameRecord record;
  record.frame = work.frame.index;
  record.time_ms = work.frame.time_ms;
  record.cut = work.cut;
  record.calibrated = work.homography.has_value();
  if (work.homography) record.image_from_pitch = work.homography->image_from_pitch;
  return renderer_.Write(work.frame.image, record, work.rows);
}

Status RenderStage::Close() { return open_ ? renderer_.Close() : OkStatus(); }

}  // namespace touchline
