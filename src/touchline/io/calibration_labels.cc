#include "touchline/io/calibration_labels.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <optional>
#include <pugixml.hpp>

#include "touchline/geometry/pitch_model.h"
#include "touchline/util/csv.h"
#include "touchline/util/file.h"
#include "touchline/util/strings.h"

namespace touchline {
namespace fs = std::filesystem;
namespace {

constexpr double kYardM = 0.9144;

}  // namespace

Result<KeypointLabel> ParseKeypointLabel(std::string_view text, std::string_view source,
                                         cv::Size original_size_px) {
  KeypointLabel out;
  out.image_name = fs::path(std::string(source)).stem().string();
  const auto lines = Split(text, '\n');
  int line_no = 0;
  int objects = 0;
  const PitchModel& model = DefaultPitchModel();
  for (const auto& raw : lines) {
    ++line_no;
    const std::string_view line = Trim(raw);
    if (line.empty()) continue;
    if (++objects > 1) {
      return ParseError(
          fmt::format("{}:{}: more than one pitch object in the label", source, line_no));
    }
    std::vector<double> v;
    for (const auto& tok : Split(line, ' ')) {
      if (Trim(tok).empty()) continue;
      auto d = ParseDouble(tok);
      if (!d) return ParseError(fmt::format("{}:{}: '{}' is not a number", source, line_no, tok));
      v.push_back(*d);
    }
    if (v.size() != 5 + 32 * 3) {
      return ParseError(fmt::format("{}:{}: expected 101 values (class, box, 32 x (x y v)), got {}",
                                    source, line_no, v.size()));
    }
    for (int k = 0; k < 32; ++k) {
      const double x = v[5 + 3 * k];
      const double y = v[6 + 3 * k];
      const double vis = v[7 + 3 * k];
      if (!(vis > 0)) continue;
      if (x < 0 || x > 1 || y < 0 || y > 1) {
        return ParseError(fmt::format("{}:{}: keypoint {} at ({}, {}) is outside 0..1", source,
                                      line_no, k, x, y));
      }
      auto kp = FindDataset32Keypoint(model, k);
      out.points.push_back(
          {{x * original_size_px.width, y * original_size_px.height}, kp->position_m, kp->name});
    }
  }
  if (objects == 0) return ParseError(fmt::format("{}: empty label file", source));
  return out;
}

cv::Matx33d PitchFromWorldCupTemplate() {
  // SCCvSD (iou_util.py) maps the template to its world model by flipping y
  // about 74 yd and scaling yards to metres (world y up, 68 m wide); our y
  // runs down from the far touchline: y = 68 - world_y.
  return {kYardM, 0, 0, 0, kYardM, 68.0 - 74.0 * kYardM, 0, 0, 1};
}

Result<std::vector<GroundTruthHomography>> ReadWorldCupHomographies(const fs::path& csv_path) {
  TL_ASSIGN_OR_RETURN(CsvTable t, ReadCsvFile(csv_path));
  TL_ASSIGN_OR_RETURN(size_t name_col, t.RequireColumn("image_name"));
  std::vector<size_t> cols;
  for (int i = 1; i <= 3; ++i) {
    for (int j = 1; j <= 3; ++j) {
      TL_ASSIGN_OR_RETURN(size_t c, t.RequireColumn(fmt::format("h{}{}", i, j)));
      cols.push_back(c);
    }
  }
  std::vector<GroundTruthHomography> out;
  for (const auto& row : t.rows) {
    GroundTruthHomography g;
    g.image_name = row.fields[name_col];
    for (int k = 0; k < 9; ++k) {
      TL_ASSIGN_OR_RETURN(g.image_from_template.val[k], t.GetDouble(row, cols[k]));
    }
    out.push_back(std::move(g));
  }
  if (out.empty()) return ParseError(fmt::format("{}: no homographies", csv_path.string()));
  return out;
}

Result<CvatPoints> ReadCvatPoints(const fs::path& xml_path) {
  TL_ASSIGN_OR_RETURN(std::string text, ReadFileToString(xml_path));
  pugi::xml_document doc;
  const pugi::xml_parse_result ok = doc.load_buffer(text.data(), text.size());
  if (!ok) {
    return ParseError(fmt::format("{}: malformed XML at byte {} ({})", xml_path.string(), ok.offset,
                                  ok.description()));
  }
  const pugi::xml_node image = doc.child("annotations").child("image");
  if (!image)
    return ParseError(fmt::format("{}: no <annotations><image> element", xml_path.string()));
  CvatPoints out;
  std::string stem = xml_path.stem().string();
  out.name = EndsWith(stem, "_keypoints") ? stem.substr(0, stem.size() - 10) : stem;
  out.image_size_px = {image.attribute("width").as_int(0), image.attribute("height").as_int(0)};
  if (out.image_size_px.width <= 0 || out.image_size_px.height <= 0) {
    return ParseError(
        fmt::format("{}: <image> needs positive width and height", xml_path.string()));
  }
  std::map<std::string, int> count;
  std::vector<Correspondence> all;
  int index = 0;
  for (const pugi::xml_node p : image.children("points")) {
    const std::string where = fmt::format("{}: <points> #{}", xml_path.string(), index++);
    const std::string label = p.attribute("label").as_string();
    std::string body(Trim(label));
    if (body.size() < 5 || body.front() != '(' || body.back() != ')') {
      return ParseError(
          fmt::format("{}: label '{}' is not a pitch position '(x,y)'", where, label));
    }
    const auto xy = Split(body.substr(1, body.size() - 2), ',');
    const auto pts = Split(p.attribute("points").as_string(), ',');
    std::optional<double> x, y, u, v;
    if (xy.size() == 2) {
      x = ParseDouble(xy[0]);
      y = ParseDouble(xy[1]);
    }
    if (pts.size() == 2) {
      u = ParseDouble(pts[0]);
      v = ParseDouble(pts[1]);
    }
    if (!x || !y)
      return ParseError(
          fmt::format("{}: label '{}' is not a pitch position '(x,y)'", where, label));
    if (!u || !v) {
      return ParseError(fmt::format("{}: points='{}' is not one pixel 'u,v'", where,
                                    p.attribute("points").as_string()));
    }
    all.push_back({{*u, *v}, {*x, *y}, body});
    ++count[body];
  }
  for (const auto& c : all) {
    if (count[c.name] == 1) {
      out.points.push_back(c);
    } else if (std::find(out.duplicates.begin(), out.duplicates.end(), c.name) ==
               out.duplicates.end()) {
      out.duplicates.push_back(c.name);
    }
  }
  if (out.points.empty())
    return ParseError(fmt::format("{}: no <points> annotations", xml_path.string()));
  return out;
}

}  // namespace touchline
