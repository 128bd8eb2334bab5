#include "touchline/events/metrica_events.h"

#include <fmt/format.h>

#include <cmath>

#include "touchline/util/csv.h"
#include "touchline/util/file.h"
#include "touchline/util/json.h"
#include "touchline/util/strings.h"

namespace touchline::events {

Result<std::vector<MetricaEvent>> ParseMetricaEventsJson(std::string_view text,
                                                         std::string_view source) {
  const std::string src(source);
  TL_ASSIGN_OR_RETURN(Json j, ParseJson(text, source));
  if (!j.is_object()) return ParseError(src + ": expected an object with a 'data' array");
  TL_ASSIGN_OR_RETURN(const Json* data, JsonField(j, "data", src));
  if (!data->is_array()) return ParseError(src + ": field 'data': expected an array of events");
  auto name_of = [](const Json& obj, const char* key) -> std::string {
    auto it = obj.find(key);
    if (it == obj.end() || !it->is_object()) return "";
    auto n = it->find("name");
    return n != it->end() && n->is_string() ? n->get<std::string>() : "";
  };
  std::vector<MetricaEvent> out;
  out.reserve(data->size());
  for (size_t i = 0; i < data->size(); ++i) {
    const Json& ev = (*data)[i];
    const std::string where = fmt::format("{}: data[{}]", src, i);
    if (!ev.is_object()) return ParseError(where + ": expected an object");
    MetricaEvent e;
    e.where = where;
    e.index = static_cast<int>(i + 1);
    if (auto idx = ev.find("index"); idx != ev.end() && idx->is_number_integer())
      e.index = idx->get<int>();
    e.type = name_of(ev, "type");
    if (e.type.empty()) return ParseError(where + ": field 'type.name': missing");
    e.team = name_of(ev, "team");
    e.from = name_of(ev, "from");
    e.to = name_of(ev, "to");
    if (auto sub = ev.find("subtypes"); sub != ev.end() && !sub->is_null()) {
      std::vector<std::string> parts;
      const Json list = sub->is_array() ? *sub : Json::array({*sub});
      for (const auto& s : list) {
        if (!s.is_object() || !s.contains("name") || !s["name"].is_string())
          return ParseError(where + ": field 'subtypes': expected {\"name\": ...} objects");
        parts.push_back(s["name"].get<std::string>());
      }
      e.subtype = Join(parts, "-");
    }
    if (auto p = ev.find("period"); p != ev.end() && p->is_number_integer())
      e.period = p->get<int>();
    for (const char* key : {"start", "end"}) {
      auto it = ev.find(key);
      if (it == ev.end() || !it->is_object())
        return ParseError(fmt::format("{}: field '{}': missing object", where, key));
      const std::string w = fmt::format("{}.{}", where, key);
      TL_ASSIGN_OR_RETURN(double time, JsonNumber(*it, "time", w));
      long long frame = 0;
      if (auto f = it->find("frame"); f != it->end()) {
        if (!f->is_number_integer()) return ParseError(w + ": field 'frame': expected an integer");
        frame = f->get<long long>();
      }
      auto coord = [&](const char* c) -> std::optional<double> {
        auto v = it->find(c);
        if (v == it->end() || !v->is_number()) return std::nullopt;
        return v->get<double>();
      };
      if (std::string_view(key) == "start") {
        e.start_s = time;
        e.start_frame = frame;
        e.start_x = coord("x");
        e.start_y = coord("y");
      } else {
        e.end_s = time;
        e.end_frame = frame;
        e.end_x = coord("x");
        e.end_y = coord("y");
      }
    }
    out.push_back(std::move(e));
  }
  return out;
}

Result<std::vector<MetricaEvent>> ReadMetricaEventsJsonFile(const std::filesystem::path& path) {
  TL_ASSIGN_OR_RETURN(std::string text, ReadFileToString(path));
  return ParseMetricaEventsJson(text, path.string());
}

namespace {

// A coordinate cell: a number, or absent when empty or NaN.
Result<std::optional<double>> Coordinate(std::string_view cell, std::string_view where,
                                         std::string_view column) {
  const std::string_view f = Trim(cell);
  if (f.empty() || ToLower(f) == "nan") return std::optional<double>{};
  const auto v = ParseDouble(f);
  if (!v || !std::isfinite(*v)) {
    return ParseError(fmt::format("{}: column '{}': not a number: '{}'", where, column, f));
  }
  return v;
}

}  // namespace

Result<std::vector<MetricaEvent>> ParseMetricaEventsCsv(std::string_view text,
                                                        std::string_view source) {
  TL_ASSIGN_OR_RETURN(CsvTable table, ParseCsv(text, {}, std::string(source)));
  std::vector<size_t> c;
  for (const char* name : {"Team", "Type", "Subtype", "Period", "Start Time [s]", "End Time [s]",
                           "From", "To", "Start X", "Start Y", "End X", "End Y"}) {
    TL_ASSIGN_OR_RETURN(size_t col, table.RequireColumn(name));
    c.push_back(col);
  }
  const auto start_frame = table.Column("Start Frame");
  const auto end_frame = table.Column("End Frame");
  std::vector<MetricaEvent> events;
  events.reserve(table.rows.size());
  int n = 0;
  for (const auto& row : table.rows) {
    MetricaEvent e;
    e.where = table.Where(row);
    e.index = ++n;
    e.team = std::string(Trim(row.fields[c[0]]));
    e.type = std::string(Trim(row.fields[c[1]]));
    if (e.type.empty()) return ParseError(e.where + ": column 'Type': empty");
    e.subtype = std::string(Trim(row.fields[c[2]]));
    TL_ASSIGN_OR_RETURN(long long period, table.GetInt(row, c[3]));
    e.period = static_cast<int>(period);
    TL_ASSIGN_OR_RETURN(e.start_s, table.GetDouble(row, c[4]));
    TL_ASSIGN_OR_RETURN(e.end_s, table.GetDouble(row, c[5]));
    if (!std::isfinite(e.start_s)) {
      return ParseError(e.where + ": column 'Start Time [s]': not a finite time");
    }
    if (start_frame) {
      TL_ASSIGN_OR_RETURN(e.start_frame, table.GetInt(row, *start_frame));
    }
    if (end_frame) {
      TL_ASSIGN_OR_RETURN(e.end_frame, table.GetInt(row, *end_frame));
    }
    e.from = std::string(Trim(row.fields[c[6]]));
    e.to = std::string(Trim(row.fields[c[7]]));
    std::optional<double>* coords[] = {&e.start_x, &e.start_y, &e.end_x, &e.end_y};
    for (int k = 0; k < 4; ++k) {
      TL_ASSIGN_OR_RETURN(*coords[k],
                          Coordinate(row.fields[c[8 + k]], e.where, table.header[c[8 + k]]));
    }
    events.push_back(std::move(e));
  }
  return events;
}

const std::vector<std::string>& MetricaScoredTypes() {
  static const std::vector<std::string> kTypes = {"PASS",      "CARRY",     "RECOVERY", "BALL LOST",
                                                  "CHALLENGE", "SET PIECE", "BALL OUT", "SHOT"};
  return kTypes;
}

std::optional<std::string> MetricaTypeOf(const Event& event) {
  switch (event.type) {
    case EventType::kPass:
      return event.outcome == Outcome::kFailure ? "BALL LOST" : "PASS";
    case EventType::kCarry:
      return "CARRY";
    case EventType::kRecovery:
    case EventType::kInterception:
      return "RECOVERY";
    case EventType::kBallLost:
      return "BALL LOST";
    case EventType::kChallenge:
      return "CHALLENGE";
    case EventType::kShot:
      return "SHOT";
    case EventType::kGoal:
      return std::nullopt;
    case EventType::kBallOut:
      return "BALL OUT";
    case EventType::kThrowIn:
    case EventType::kCorner:
    case EventType::kGoalKick:
    case EventType::kKickOff:
    case EventType::kFreeKick:
      return "SET PIECE";
  }
  return std::nullopt;
}

}  // namespace touchline::events
