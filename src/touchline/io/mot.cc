#include "touchline/io/mot.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "touchline/util/file.h"
#include "touchline/util/strings.h"

namespace touchline {
namespace {

constexpr int kMinColumns = 7;
constexpr int kMaxColumns = 10;
constexpr const char* kColumnNames[kMaxColumns] = {
    "frame", "id", "bb_left", "bb_top", "bb_width", "bb_height", "conf", "class/x", "visibility/y", "z"};

std::string Num(double v) {
  // Integral values print without a fraction ("1", "-1"), as the MOT files do.
  if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 1e15) {
    return fmt::format("{}", static_cast<long long>(v));
  }
  return fmt::format("{}", v);
}

}  // namespace

std::string_view ToString(MotFileKind kind) {
  switch (kind) {
    case MotFileKind::kDetections: return "det";
    case MotFileKind::kGroundTruth: return "gt";
    case MotFileKind::kResults: return "results";
  }
  return "det";
}

std::optional<MotFileKind> MotFileKindFromString(std::string_view name) {
  for (MotFileKind k : {MotFileKind::kDetections, MotFileKind::kGroundTruth, MotFileKind::kResults}) {
    if (ToString(k) == name) return k;
  }
  return std::nullopt;
}

Result<std::vector<MotRow>> ParseMot(std::string_view text, std::string_view source) {
  std::vector<MotRow> rows;
  int line_no = 0;
  size_t start = 0;
  while (start <= text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    start = end + 1;
    ++line_no;
    line = Trim(line);
    if (line.empty()) {
      if (end == text.size()) break;
      continue;
    }
    std::vector<std::string> fields = Split(line, ',');
    if (fields.size() > 1 && Trim(fields.back()).empty()) fields.pop_back();
    const std::string where = fmt::format("{}:{}", source, line_no);
    if (fields.size() < kMinColumns || fields.size() > kMaxColumns) {
      return ParseError(fmt::format("{}: expected {} to {} comma-separated fields "
                                    "(frame,id,bb_left,bb_top,bb_width,bb_height,conf[,class/x,visibility/y,z]), got {}",
                                    where, kMinColumns, kMaxColumns, fields.size()));
    }
    double values[kMaxColumns] = {0, 0, 0, 0, 0, 0, -1, -1, -1, -1};
    for (size_t i = 0; i < fields.size(); ++i) {
      auto v = ParseDouble(fields[i]);
      if (!v || !std::isfinite(*v)) {
        return ParseError(fmt::format("{}: field {} ({}): '{}' is not a finite number", where, i + 1,
                                      kColumnNames[i], std::string(Trim(fields[i]))));
      }
      values[i] = *v;
    }
    if (values[0] != std::floor(values[0]) || values[0] < 1) {
      return ParseError(fmt::format("{}: field 1 (frame): '{}' must be an integer >= 1 (MOTChallenge frames are 1-based)",
                                    where, std::string(Trim(fields[0]))));
    }
    // Frame numbers and ids must fit the integer types they are stored in
    // (a frame of 5.6e98 is no frame; converting it would be undefined).
    constexpr double kMaxInteger = 9.0e15;  // Below 2^53: exact in a double.
    if (values[0] > kMaxInteger) {
      return ParseError(fmt::format("{}: field 1 (frame): '{}' is too large", where,
                                    std::string(Trim(fields[0]))));
    }
    if (std::abs(values[1]) > kMaxInteger) {
      return ParseError(fmt::format("{}: field 2 (id): '{}' is too large", where,
                                    std::string(Trim(fields[1]))));
    }
    if (values[1] != std::floor(values[1])) {
      return ParseError(fmt::format("{}: field 2 (id): '{}' must be an integer", where,
                                    std::string(Trim(fields[1]))));
    }
    if (values[4] < 0 || values[5] < 0) {
      return ParseError(fmt::format("{}: field {} ({}): negative box size {}", where, values[4] < 0 ? 5 : 6,
                                    values[4] < 0 ? "bb_width" : "bb_height",
                                    values[4] < 0 ? values[4] : values[5]));
    }
    MotRow row;
    row.frame = static_cast<frame_index_t>(values[0]);
    row.id = static_cast<std::int64_t>(values[1]);
    row.box = {values[2], values[3], values[4], values[5]};
    row.conf = values[6];
    row.class_or_x = values[7];
    row.visibility_or_y = values[8];
    row.z = values[9];
    rows.push_back(row);
  }
  return rows;
}

Result<std::vector<MotRow>> ReadMotFile(const std::filesystem::path& path) {
  TL_ASSIGN_OR_RETURN(std::string text, ReadFileToString(path));
  return ParseMot(text, path.string());
}

std::string FormatMotRow(const MotRow& row, MotFileKind kind) {
  const std::string head = fmt::format("{},{},{},{},{},{},{}", row.frame,
                                       kind == MotFileKind::kDetections ? -1 : row.id, Num(row.box.x_px),
                                       Num(row.box.y_px), Num(row.box.w_px), Num(row.box.h_px), Num(row.conf));
  if (kind == MotFileKind::kGroundTruth) {
    return fmt::format("{},{},{}", head, Num(row.class_or_x), Num(row.visibility_or_y));
  }
  return fmt::format("{},{},{},{}", head, Num(row.class_or_x), Num(row.visibility_or_y), Num(row.z));
}

Status WriteMotFile(const std::filesystem::path& path, std::vector<MotRow> rows, MotFileKind kind) {
  std::stable_sort(rows.begin(), rows.end(), [](const MotRow& a, const MotRow& b) {
    return a.frame != b.frame ? a.frame < b.frame : a.id < b.id;
  });
  std::string text;
  for (const MotRow& r : rows) {
    text += FormatMotRow(r, kind);
    text += '\n';
  }
  return WriteFileAtomic(path, text);
}

Result<SeqInfo> ParseSeqInfo(std::string_view text, std::string_view source) {
  SeqInfo info;
  bool in_sequence = false;
  bool saw_sequence = false;
  bool saw_length = false;
  int line_no = 0;
  for (const std::string& raw : Split(text, '\n')) {
    ++line_no;
    std::string_view line = Trim(raw);
    if (line.empty() || line.front() == ';' || line.front() == '#') continue;
    const std::string where = fmt::format("{}:{}", source, line_no);
    if (line.front() == '[') {
      if (line.back() != ']') return ParseError(fmt::format("{}: unterminated section header '{}'", where, line));
      std::string_view section = Trim(line.substr(1, line.size() - 2));
      in_sequence = section == "Sequence";
      saw_sequence = saw_sequence || in_sequence;
      continue;
    }
    size_t eq = line.find('=');
    if (eq == std::string_view::npos) {
      return ParseError(fmt::format("{}: expected key=value, got '{}'", where, line));
    }
    if (!in_sequence) continue;
    const std::string key(Trim(line.substr(0, eq)));
    const std::string value(Trim(line.substr(eq + 1)));
    auto int_value = [&](std::string_view name) -> Result<int> {
      auto v = ParseInt(value);
      if (!v || *v <= 0 || *v > 1'000'000'000) {
        return ParseError(fmt::format("{}: {}: '{}' must be a positive integer", where, name, value));
      }
      return static_cast<int>(*v);
    };
    if (key == "name") {
      info.name = value;
    } else if (key == "imDir") {
      info.image_dir = value;
    } else if (key == "imExt") {
      info.image_ext = value;
    } else if (key == "frameRate") {
      auto v = ParseDouble(value);
      if (!v || !std::isfinite(*v) || *v <= 0) {
        return ParseError(fmt::format("{}: frameRate: '{}' must be a positive number", where, value));
      }
      info.frame_rate = *v;
    } else if (key == "seqLength") {
      TL_ASSIGN_OR_RETURN(info.seq_length, int_value("seqLength"));
      saw_length = true;
    } else if (key == "imWidth") {
      TL_ASSIGN_OR_RETURN(info.image_width_px, int_value("imWidth"));
    } else if (key == "imHeight") {
      TL_ASSIGN_OR_RETURN(info.image_height_px, int_value("imHeight"));
    }
  }
  if (!saw_sequence) return ParseError(fmt::format("{}: no [Sequence] section", source));
  if (!saw_length) return ParseError(fmt::format("{}: [Sequence] has no seqLength", source));
  return info;
}

Result<SeqInfo> ReadSeqInfo(const std::filesystem::path& path) {
  TL_ASSIGN_OR_RETURN(std::string text, ReadFileToString(path));
  return ParseSeqInfo(text, path.string());
}

Result<std::vector<std::vector<MotRow>>> GroupMotRowsByFrame(const std::vector<MotRow>& rows,
                                                             int num_frames,
                                                             std::string_view source) {
  std::vector<std::vector<MotRow>> frames(static_cast<size_t>(std::max(0, num_frames)));
  for (const MotRow& r : rows) {
    if (r.frame < 1 || r.frame > num_frames) {
      return InvalidArgument(fmt::format("{}: frame {} is outside the sequence (frames 1..{})", source,
                                         r.frame, num_frames));
    }
    frames[static_cast<size_t>(r.frame - 1)].push_back(r);
  }
  return frames;
}

int MaxMotFrame(const std::vector<MotRow>& rows) {
  frame_index_t m = 0;
  for (const MotRow& r : rows) m = std::max(m, r.frame);
  return static_cast<int>(m);
}

}  // namespace touchline
