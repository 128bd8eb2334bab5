#include "touchline/pose/pose_table.h"

#include <fmt/format.h>

#include <cmath>

#include "touchline/util/csv.h"
#include "touchline/util/file.h"

namespace touchline {
namespace {

constexpr int kFixedColumns = 9;

std::string Num(double v, int decimals) {
  if (!std::isfinite(v)) return "";
  return fmt::format("{:.{}f}", v, decimals);
}

}  // namespace

const std::vector<std::string>& PoseCsvColumns() {
  static const std::vector<std::string> kColumns = [] {
    std::vector<std::string> c = {"frame",    "time_ms",  "track_id", "box_x_px", "box_y_px",
                                  "box_w_px", "box_h_px", "score",    "reliable"};
    for (int k = 0; k < kNumCocoKeypoints; ++k) {
      const std::string name(ToString(static_cast<CocoKeypoint>(k)));
      c.push_back(name + "_x_px");
      c.push_back(name + "_y_px");
      c.push_back(name + "_score");
    }
    return c;
  }();
  return kColumns;
}

std::string FormatPoseCsvHeader() { return CsvLine(PoseCsvColumns()); }

std::string FormatPoseCsvRow(const PoseKeypoints& p) {
  std::string line =
      fmt::format("{},{},{},{},{},{},{},{},{}", p.frame, Num(p.time_ms, 3), p.track_id,
                  Num(p.box.x_px, 2), Num(p.box.y_px, 2), Num(p.box.w_px, 2), Num(p.box.h_px, 2),
                  Num(p.score, 4), p.reliable ? 1 : 0);
  for (const Keypoint& k : p.keypoints) {
    line += fmt::format(",{},{},{}", Num(k.x_px, 2), Num(k.y_px, 2), Num(k.score, 4));
  }
  line += "\n";
  return line;
}

Result<std::vector<PoseKeypoints>> ParsePoseCsv(std::string_view text, std::string source) {
  TL_ASSIGN_OR_RETURN(CsvTable table, ParseCsv(text, {}, source));
  std::vector<size_t> col;
  for (const auto& name : PoseCsvColumns()) {
    TL_ASSIGN_OR_RETURN(size_t c, table.RequireColumn(name));
    col.push_back(c);
  }
  std::vector<PoseKeypoints> poses;
  poses.reserve(table.rows.size());
  for (const auto& row : table.rows) {
    PoseKeypoints p;
    TL_ASSIGN_OR_RETURN(long long frame, table.GetInt(row, col[0]));
    TL_ASSIGN_OR_RETURN(p.time_ms, table.GetDouble(row, col[1]));
    TL_ASSIGN_OR_RETURN(long long track, table.GetInt(row, col[2]));
    TL_ASSIGN_OR_RETURN(p.box.x_px, table.GetDouble(row, col[3]));
    TL_ASSIGN_OR_RETURN(p.box.y_px, table.GetDouble(row, col[4]));
    TL_ASSIGN_OR_RETURN(p.box.w_px, table.GetDouble(row, col[5]));
    TL_ASSIGN_OR_RETURN(p.box.h_px, table.GetDouble(row, col[6]));
    TL_ASSIGN_OR_RETURN(p.score, table.GetDouble(row, col[7]));
    TL_ASSIGN_OR_RETURN(long long reliable, table.GetInt(row, col[8]));
    if (frame < 0)
      return ParseError(fmt::format("{}: column 'frame': {} is negative", table.Where(row), frame));
    if (reliable != 0 && reliable != 1) {
      return ParseError(fmt::format("{}: column 'reliable': expected 0 or 1, got {}",
                                    table.Where(row), reliable));
    }
    p.frame = frame;
    p.track_id = track;
    p.reliable = reliable == 1;
    for (int k = 0; k < kNumCocoKeypoints; ++k) {
      Keypoint& kp = p.keypoints[static_cast<size_t>(k)];
      const size_t base = kFixedColumns + 3 * static_cast<size_t>(k);
      TL_ASSIGN_OR_RETURN(kp.x_px, table.GetDouble(row, col[base]));
      TL_ASSIGN_OR_RETURN(kp.y_px, table.GetDouble(row, col[base + 1]));
      TL_ASSIGN_OR_RETURN(kp.score, table.GetDouble(row, col[base + 2]));
      if (!std::isfinite(kp.x_px) || !std::isfinite(kp.y_px)) {
        return ParseError(fmt::format("{}: keypoint '{}' has a non-finite position",
                                      table.Where(row), ToString(static_cast<CocoKeypoint>(k))));
      }
      if (!(kp.score >= 0 && kp.score <= 1)) {
        return ParseError(fmt::format("{}: column '{}': score {} is outside [0, 1]",
                                      table.Where(row), PoseCsvColumns()[base + 2], kp.score));
      }
    }
    poses.push_back(p);
  }
  return poses;
}

Result<std::vector<PoseKeypoints>> ReadPoseCsv(const std::filesystem::path& path) {
  TL_ASSIGN_OR_RETURN(std::string text, ReadFileToString(path));
  return ParsePoseCsv(text, path.string());
}

}  // namespace touchline
