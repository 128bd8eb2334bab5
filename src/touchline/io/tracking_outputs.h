// The row files of `touchline analyze`, written frame by frame so memory
// does not grow with match length: tracks.csv, MOTChallenge results
// (mot_results.txt) and SoccerNet game-state-style JSON (soccernet_gsr.json),
// plus frames.csv (every decoded frame's time, cut and calibration). Also a
// streaming reader of frames.csv + tracks.csv for the post-match passes,
// which read back the rows of pass one instead of keeping them. Formats:
// doc/formats.md.
#pragma once

#include <array>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "touchline/track/tracking_table.h"
#include "touchline/util/json.h"
#include "touchline/util/status.h"

namespace touchline {

// Per-frame facts written beside the rows (frames.csv): every decoded frame
// appears, also those without rows, so later passes know every frame's time.
struct FrameRecord {
  frame_index_t frame = 0;
  time_ms_t time_ms = 0;
  bool cut = false;         // A camera cut starts a new shot at this frame.
  bool calibrated = false;  // A valid pitch calibration for this frame.
  double alignment = -1;    // Calibration quality (pitch_tracker.h), -1 when none.
  // The frame's image_from_pitch when calibrated (for the radar's camera
  // view and the pitch-line overlay).
  std::optional<cv::Matx33d> image_from_pitch;
};

std::string FormatFrameRecordHeader();
std::string FormatFrameRecord(const FrameRecord& record);

// Reads frames.csv and tracks.csv in step, one frame at a time.
class TrackingStreamReader {
 public:
  static Result<TrackingStreamReader> Open(const std::filesystem::path& frames_csv,
                                           const std::filesystem::path& tracks_csv);
  // The next frame and its rows; nullopt at the end. Errors name file and line.
  Result<std::optional<std::pair<FrameRecord, std::vector<TrackingRow>>>> Next();

 private:
  Result<std::optional<TrackingRow>> PeekRow();
  std::filesystem::path frames_path_, tracks_path_;
  std::ifstream frames_, tracks_;
  std::string tracks_header_;
  int frames_line_ = 1, tracks_line_ = 1;
  std::optional<TrackingRow> pending_;
};

// Writes tracks.csv, mot_results.txt and soccernet_gsr.json in DIR.
class OutputWriter {
 public:
  static Result<OutputWriter> Open(const std::filesystem::path& dir, const std::string& video_name,
                                   double pitch_length_m, double pitch_width_m);
  Status WriteFrame(const FrameRecord& frame, const std::vector<TrackingRow>& rows);
  // Completes the files (the JSON is assembled from its two streamed parts).
  Status Close();
  long long rows_written() const { return rows_written_; }

 private:
  std::filesystem::path dir_;
  std::string video_name_;
  double length_m_ = 105, width_m_ = 68;
  std::ofstream tracks_, mot_, images_, annotations_;
  long long rows_written_ = 0;
  long long annotation_id_ = 0;
  bool first_image_ = true, first_annotation_ = true;
};

}  // namespace touchline
