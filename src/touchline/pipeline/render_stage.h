// Render stage: annotated.mp4 (boxes, ids, team colours, foot-point trails,
// the projected pitch lines, poses when estimated) and radar.mp4 (the
// players on a top-down pitch with the camera's view). Real time draws each
// frame as it is tracked (RenderStage); post-match draws the refined rows in
// a pass of its own (VideoRenderer over frames.csv and tracks.csv).
#pragma once

#include <deque>
#include <filesystem>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "touchline/geometry/pitch_model.h"
#include "touchline/io/tracking_outputs.h"
#include "touchline/pipeline/stage.h"
#include "touchline/pose/keypoints.h"
#include "touchline/render/render.h"
#include "touchline/team/team_classifier.h"
#include "touchline/video/video_writer.h"

namespace touchline {

struct RenderStageOptions {
  std::string video_codec = "mp4v";  // VideoWriter FourCC (always available in FFmpeg).
  double trail_ms = 1000.0;          // Foot-point trail length.
  Status Validate() const;
};

// Team colours for drawing (kit colours, or a contrasting pair when the two
// kits look alike on screen; officials in magenta).
RenderStyle StyleFor(const std::optional<TeamModel>& model);
// "A" -> 0, "B" -> 1, else nullopt.
std::optional<int> TeamIndexFromLetter(const std::string& team);

// Draws one annotated frame and one radar frame from the rows of a frame.
class VideoRenderer {
 public:
  VideoRenderer(const RenderStageOptions& o, const PitchModel& pitch) : o_(o), pitch_(pitch) {}
  Status Open(const std::filesystem::path& dir, cv::Size frame_size, double fps);
  void SetStyle(const RenderStyle& style) { style_ = style; }
  void Reset() { trails_.clear(); }
  // `poses`: the frame's poses (post-match --pose), drawn over the boxes.
  Status Write(const cv::Mat& image, const FrameRecord& record,
               const std::vector<TrackingRow>& rows,
               const std::vector<const PoseKeypoints*>& poses = {});
  Status Close();

 private:
  RenderStageOptions o_;
  PitchModel pitch_;
  RadarOptions radar_options_;
  RenderStyle style_;
  std::optional<VideoWriter> annotated_, radar_;
  std::unordered_map<track_id_t, std::deque<std::pair<time_ms_t, Point2>>> trails_;
};

// The real-time drawing of each frame (opens the files on the first frame).
class RenderStage : public Stage {
 public:
  RenderStage(const RenderStageOptions& options, const PitchModel& pitch, std::filesystem::path dir,
              double fps)
      : renderer_(options, pitch), dir_(std::move(dir)), fps_(fps) {}
  std::string_view Name() const override { return "render"; }
  Status Process(FrameWork& work) override;
  // Trails are dropped at a cut (in Process, which sees work.cut).
  void SetStyle(const RenderStyle& style) { renderer_.SetStyle(style); }
  Status Close();

 private:
  VideoRenderer renderer_;
  std::filesystem::path dir_;
  double fps_ = 25;
  bool open_ = false;
};

}  // namespace touchline
