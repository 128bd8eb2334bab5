#include "touchline/io/metrica_events.h"

#include <fmt/format.h>

#include "touchline/util/file.h"
#include "touchline/util/json.h"
#include "touchline/util/strings.h"

namespace touchline::io {

Result<std::vector<MetricaEvent>> ParseMetricaEventsJsonFile(std::string_view text,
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
  return ParseMetricaEventsJsonFile(text, path.string());
}

const std::vector<std::string>& MetricaScoredTypes() {
  static const std::vector<std::string> kTypes = {"PASS",      "CARRY",     "RECOVERY", "BALL LOST",
                                                  "CHALLENGE", "SET PIECE", "BALL OUT", "SHOT"};
  return kTypes;
}

std::optional<std::string> MetricaTypeOf(const events::Event& event) {
  using events::EventType;
  switch (event.type) {
    case EventType::kPass:
      return event.outcome == events::Outcome::kFailure ? "BALL LOST" : "PASS";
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

}  // namespace touchline::io
