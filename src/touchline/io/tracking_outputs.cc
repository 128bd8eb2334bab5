#include "touchline/io/tracking_outputs.h"

#include <fmt/format.h>

#include <cmath>

#include "touchline/io/mot.h"
#include "touchline/util/csv.h"
#include "touchline/util/strings.h"

namespace touchline {

std::string FormatFrameRecordHeader() {
  return "frame,time_ms,cut,calibrated,alignment,image_from_pitch\n";
}

std::string FormatFrameRecord(const FrameRecord& r) {
  std::string h;
  if (r.image_from_pitch) {
    for (int i = 0; i < 9; ++i) {
      h += fmt::format("{}{:.10g}", i ? ";" : "", (*r.image_from_pitch)(i / 3, i % 3));
    }
  }
  return fmt::format("{},{:.3f},{},{},{:.4f},{}\n", r.frame, r.time_ms, r.cut ? 1 : 0,
                     r.calibrated ? 1 : 0, r.alignment, h);
}

Result<TrackingStreamReader> TrackingStreamReader::Open(const std::filesystem::path& frames_csv,
                                                        const std::filesystem::path& tracks_csv) {
  TrackingStreamReader r;
  r.frames_path_ = frames_csv;
  r.tracks_path_ = tracks_csv;
  r.frames_.open(frames_csv);
  if (!r.frames_) return NotFound(fmt::format("cannot open '{}'", frames_csv.string()));
  r.tracks_.open(tracks_csv);
  if (!r.tracks_) return NotFound(fmt::format("cannot open '{}'", tracks_csv.string()));
  std::string header;
  if (!std::getline(r.frames_, header) || header + "\n" != FormatFrameRecordHeader()) {
    return ParseError(fmt::format("{}:1: expected header '{}'", frames_csv.string(),
                                  std::string(Trim(FormatFrameRecordHeader()))));
  }
  if (!std::getline(r.tracks_, r.tracks_header_)) {
    return ParseError(fmt::format("{}:1: missing header", tracks_csv.string()));
  }
  return r;
}

Result<std::optional<TrackingRow>> TrackingStreamReader::PeekRow() {
  if (pending_) return pending_;
  std::string line;
  while (std::getline(tracks_, line)) {
    ++tracks_line_;
    if (Trim(line).empty()) continue;
    auto rows = ParseTrackingCsv(tracks_header_ + "\n" + line,
                                 fmt::format("{}:{}", tracks_path_.string(), tracks_line_));
    if (!rows) return std::unexpected(rows.error());
    if (rows->size() != 1) {
      return ParseError(
          fmt::format("{}:{}: expected one row", tracks_path_.string(), tracks_line_));
    }
    pending_ = (*rows)[0];
    return pending_;
  }
  return std::optional<TrackingRow>();
}

Result<std::optional<std::pair<FrameRecord, std::vector<TrackingRow>>>>
TrackingStreamReader::Next() {
  using Out = std::optional<std::pair<FrameRecord, std::vector<TrackingRow>>>;
  std::string line;
  while (std::getline(frames_, line)) {
    ++frames_line_;
    if (Trim(line).empty()) continue;
    const auto f = Split(std::string(Trim(line)), ',');
    const auto where = fmt::format("{}:{}", frames_path_.string(), frames_line_);
    if (f.size() != 6) return ParseError(where + ": expected 6 columns");
    const auto frame = ParseInt(f[0]);
    const auto time = ParseDouble(f[1]);
    const auto alignment = ParseDouble(f[4]);
    if (!frame || !time || !alignment) return ParseError(where + ": not a number");
    FrameRecord record{*frame, *time, f[2] == "1", f[3] == "1", *alignment, std::nullopt};
    if (!Trim(f[5]).empty()) {
      const auto h = Split(f[5], ';');
      if (h.size() != 9)
        return ParseError(where + ": column 'image_from_pitch': expected 9 numbers");
      cv::Matx33d m;
      for (int i = 0; i < 9; ++i) {
        const auto v = ParseDouble(h[i]);
        if (!v) return ParseError(where + ": column 'image_from_pitch': not a number");
        m(i / 3, i % 3) = *v;
      }
      record.image_from_pitch = m;
    }
    std::vector<TrackingRow> rows;
    while (true) {
      TL_ASSIGN_OR_RETURN(auto row, PeekRow());
      if (!row || row->frame > record.frame) break;
      if (row->frame < record.frame) {
        return ParseError(fmt::format("{}: row of frame {} out of order (at frame {})",
                                      tracks_path_.string(), row->frame, record.frame));
      }
      rows.push_back(*row);
      pending_.reset();
    }
    return Out(std::make_pair(record, std::move(rows)));
  }
  return Out();
}

Result<OutputWriter> OutputWriter::Open(const std::filesystem::path& dir,
                                        const std::string& video_name, double pitch_length_m,
                                        double pitch_width_m) {
  OutputWriter w;
  w.dir_ = dir;
  w.video_name_ = video_name;
  w.length_m_ = pitch_length_m;
  w.width_m_ = pitch_width_m;
  auto open = [&](std::ofstream& s, const std::string& name) -> Status {
    s.open(dir / name, std::ios::out | std::ios::trunc);
    if (!s) return IoError(fmt::format("cannot write '{}'", (dir / name).string()));
    return OkStatus();
  };
  TL_RETURN_IF_ERROR(open(w.tracks_, "tracks.csv"));
  TL_RETURN_IF_ERROR(open(w.mot_, "mot_results.txt"));
  TL_RETURN_IF_ERROR(open(w.images_, "soccernet_gsr.images.part"));
  TL_RETURN_IF_ERROR(open(w.annotations_, "soccernet_gsr.annotations.part"));
  w.tracks_ << FormatTrackingCsvHeader();
  return w;
}

namespace {

// SoccerNet GSR category ids (sn-gamestate: 1 player, 2 goalkeeper, 3 referee, 4 ball).
int SoccerNetCategory(Role role) {
  switch (role) {
    case Role::kGoalkeeper:
      return 2;
    case Role::kReferee:
      return 3;
    case Role::kBall:
      return 4;
    default:
      return 1;
  }
}

}  // namespace

Status OutputWriter::WriteFrame(const FrameRecord& frame, const std::vector<TrackingRow>& rows) {
  const std::string image_id = fmt::format("{}", frame.frame + 1);
  OrderedJson image = {
      {"image_id", image_id}, {"file_name", fmt::format("{:06d}.jpg", frame.frame + 1)},
      {"frame", frame.frame}, {"time_ms", frame.time_ms},
      {"is_labeled", true},   {"calibrated", frame.calibrated}};
  images_ << (first_image_ ? "\n    " : ",\n    ") << image.dump();
  first_image_ = false;
  for (const auto& r : rows) {
    tracks_ << FormatTrackingCsvRow(r);
    MotRow m;
    m.frame = r.frame + 1;
    m.id = r.track_id;
    m.box = r.box;
    m.conf = r.confidence;
    mot_ << FormatMotRow(m, MotFileKind::kResults) << "\n";
    OrderedJson a = {{"id", fmt::format("{}", ++annotation_id_)},
                     {"image_id", image_id},
                     {"track_id", r.track_id},
                     {"supercategory", "object"},
                     {"category_id", SoccerNetCategory(r.role)},
                     {"bbox_image",
                      {{"x", r.box.x_px},
                       {"y", r.box.y_px},
                       {"w", r.box.w_px},
                       {"h", r.box.h_px},
                       {"x_center", r.box.x_px + r.box.w_px / 2},
                       {"y_center", r.box.y_px + r.box.h_px / 2}}}};
    if (r.x_m && r.y_m) {
      // SoccerNet GSR pitch coordinates: metres from the centre spot, y up
      // (doc/concepts.md conversion table).
      a["bbox_pitch"] = {{"x_bottom_middle", *r.x_m - length_m_ / 2},
                         {"y_bottom_middle", width_m_ / 2 - *r.y_m}};
    } else {
      a["bbox_pitch"] = nullptr;
    }
    OrderedJson attributes = {{"role", std::string(ToString(r.role))},
                              {"jersey", nullptr},
                              {"team", r.team.empty() ? Json() : Json(r.team)}};
    a["attributes"] = attributes;
    a["visible"] = r.visible;
    a["interpolated"] = r.interpolated;
    a["confidence"] = r.confidence;
    annotations_ << (first_annotation_ ? "\n    " : ",\n    ") << a.dump();
    first_annotation_ = false;
    ++rows_written_;
  }
  if (!tracks_ || !mot_ || !images_ || !annotations_) {
    return IoError(fmt::format("writing outputs in '{}' failed (disk full?)", dir_.string()));
  }
  return OkStatus();
}

Status OutputWriter::Close() {
  tracks_.close();
  mot_.close();
  images_.close();
  annotations_.close();
  const auto json_path = dir_ / "soccernet_gsr.json";
  std::ofstream out(json_path, std::ios::out | std::ios::trunc);
  if (!out) return IoError(fmt::format("cannot write '{}'", json_path.string()));
  OrderedJson info = {{"version", "touchline-gsr-subset-1"},
                      {"name", video_name_},
                      {"pitch_length_m", length_m_},
                      {"pitch_width_m", width_m_}};
  out << "{\n  \"info\": " << info.dump() << ",\n  \"categories\": "
      << OrderedJson::array({{{"id", 1}, {"name", "player"}},
                             {{"id", 2}, {"name", "goalkeeper"}},
                             {{"id", 3}, {"name", "referee"}},
                             {{"id", 4}, {"name", "ball"}}})
             .dump()
      << ",\n  \"images\": [";
  for (const char* part : {"soccernet_gsr.images.part", "soccernet_gsr.annotations.part"}) {
    std::ifstream in(dir_ / part);
    // Streaming an empty file would set the output's failbit.
    if (std::filesystem::file_size(dir_ / part) > 0) out << in.rdbuf();
    in.close();
    std::filesystem::remove(dir_ / part);
    if (std::string(part) == "soccernet_gsr.images.part") out << "\n  ],\n  \"annotations\": [";
  }
  out << "\n  ]\n}\n";
  if (!out) return IoError(fmt::format("writing '{}' failed", json_path.string()));
  return OkStatus();
}

}  // namespace touchline
