#include "touchline/events/event.h"

#include <fmt/format.h>

#include <array>
#include <cmath>

#include "touchline/util/csv.h"
#include "touchline/util/file.h"
#include "touchline/util/json.h"

namespace touchline::events {
namespace {

constexpr std::array<std::string_view, kNumEventTypes> kEventTypeNames = {
    "pass", "carry",    "recovery", "ball_lost", "interception", "challenge", "shot",
    "goal", "ball_out", "throw_in", "corner",    "goal_kick",    "kick_off",  "free_kick"};

constexpr std::array<std::string_view, 5> kPassTypeNames = {"short", "medium", "long", "cross",
                                                            "through_ball"};

Json OptionalNumber(const std::optional<double>& v) { return v ? Json(*v) : Json(); }

}  // namespace

std::string_view ToString(EventType type) { return kEventTypeNames[static_cast<size_t>(type)]; }

Result<EventType> EventTypeFromString(std::string_view name) {
  for (size_t i = 0; i < kEventTypeNames.size(); ++i) {
    if (kEventTypeNames[i] == name) return static_cast<EventType>(i);
  }
  return InvalidArgument(fmt::format("unknown event type '{}'", name));
}

bool IsRestart(EventType type) {
  return type == EventType::kThrowIn || type == EventType::kCorner ||
         type == EventType::kGoalKick || type == EventType::kKickOff ||
         type == EventType::kFreeKick;
}

std::string_view ToString(PassType type) { return kPassTypeNames[static_cast<size_t>(type)]; }

Result<PassType> PassTypeFromString(std::string_view name) {
  for (size_t i = 0; i < kPassTypeNames.size(); ++i) {
    if (kPassTypeNames[i] == name) return static_cast<PassType>(i);
  }
  return InvalidArgument(fmt::format("unknown pass type '{}'", name));
}

std::string_view ToString(Outcome outcome) {
  switch (outcome) {
    case Outcome::kNone:
      return "";
    case Outcome::kSuccess:
      return "success";
    case Outcome::kFailure:
      return "failure";
  }
  return "";
}

Result<Outcome> OutcomeFromString(std::string_view name) {
  if (name.empty()) return Outcome::kNone;
  if (name == "success") return Outcome::kSuccess;
  if (name == "failure") return Outcome::kFailure;
  return InvalidArgument(fmt::format("unknown outcome '{}' (expected success or failure)", name));
}

std::string_view ToString(EventSource source) {
  switch (source) {
    case EventSource::kRules:
      return "rules";
    case EventSource::kLearned:
      return "learned";
    case EventSource::kHybrid:
      return "hybrid";
    case EventSource::kGroundTruth:
      return "ground_truth";
  }
  return "";
}

Result<EventSource> EventSourceFromString(std::string_view name) {
  for (auto s : {EventSource::kRules, EventSource::kLearned, EventSource::kHybrid,
                 EventSource::kGroundTruth}) {
    if (ToString(s) == name) return s;
  }
  return InvalidArgument(fmt::format("unknown event source '{}'", name));
}

std::string_view ToString(SpanKind kind) {
  return kind == SpanKind::kBallInPlay ? "ball_in_play" : "possession";
}

Result<SpanKind> SpanKindFromString(std::string_view name) {
  if (name == "ball_in_play") return SpanKind::kBallInPlay;
  if (name == "possession") return SpanKind::kPossession;
  return InvalidArgument(fmt::format("unknown span kind '{}'", name));
}

PassType PassTypeForLength(double length_m) {
  if (length_m < 15) return PassType::kShort;
  if (length_m < 30) return PassType::kMedium;
  return PassType::kLong;
}

std::string FormatEventsJson(const std::vector<Event>& events, const std::vector<PlaySpan>& spans,
                             const TrackingData* tracking) {
  OrderedJson j;
  j["format"] = "touchline-events";
  j["version"] = 1;
  if (tracking) {
    j["source"] = tracking->source;
    j["pitch"] = {{"length_m", tracking->pitch_length_m}, {"width_m", tracking->pitch_width_m}};
    OrderedJson periods = OrderedJson::array();
    for (const auto& p : tracking->periods) {
      periods.push_back({{"period", p.period},
                         {"home_direction", ToString(p.home_direction)},
                         {"from_metadata", p.from_metadata}});
    }
    j["periods"] = periods;
  }
  OrderedJson list = OrderedJson::array();
  for (const auto& e : events) {
    OrderedJson o;
    o["type"] = ToString(e.type);
    o["start_s"] = e.start_s;
    o["end_s"] = e.end_s;
    o["start_frame"] = e.start_frame;
    o["end_frame"] = e.end_frame;
    o["period"] = e.period;
    o["team"] = e.team ? OrderedJson(ToString(*e.team)) : OrderedJson();
    o["player"] = e.player;
    o["receiver"] = e.receiver;
    o["start_x_m"] = OptionalNumber(e.start_x_m);
    o["start_y_m"] = OptionalNumber(e.start_y_m);
    o["end_x_m"] = OptionalNumber(e.end_x_m);
    o["end_y_m"] = OptionalNumber(e.end_y_m);
    o["pass_type"] = e.pass_type ? OrderedJson(ToString(*e.pass_type)) : OrderedJson();
    o["outcome"] = ToString(e.outcome);
    o["confidence"] = e.confidence;
    o["source"] = ToString(e.source);
    list.push_back(std::move(o));
  }
  j["events"] = std::move(list);
  OrderedJson span_list = OrderedJson::array();
  for (const auto& s : spans) {
    span_list.push_back({{"kind", ToString(s.kind)},
                         {"team", s.team ? OrderedJson(ToString(*s.team)) : OrderedJson()},
                         {"start_s", s.start_s},
                         {"end_s", s.end_s}});
  }
  j["spans"] = std::move(span_list);
  return j.dump(1) + "\n";
}

std::string FormatEventsCsv(const std::vector<Event>& events) {
  std::string out =
      "type,start_s,end_s,start_frame,end_frame,period,team,player,receiver,start_x_m,start_y_m,"
      "end_x_m,end_y_m,pass_type,outcome,confidence,source\n";
  auto num = [](const std::optional<double>& v) {
    return v ? fmt::format("{:.2f}", *v) : std::string();
  };
  for (const auto& e : events) {
    out += CsvLine(
        {std::string(ToString(e.type)), fmt::format("{:.3f}", e.start_s),
         fmt::format("{:.3f}", e.end_s), std::to_string(e.start_frame), std::to_string(e.end_frame),
         std::to_string(e.period), e.team ? std::string(ToString(*e.team)) : "", e.player,
         e.receiver, num(e.start_x_m), num(e.start_y_m), num(e.end_x_m), num(e.end_y_m),
         e.pass_type ? std::string(ToString(*e.pass_type)) : "", std::string(ToString(e.outcome)),
         fmt::format("{:.3f}", e.confidence), std::string(ToString(e.source))});
    out += "\n";
  }
  return out;
}

Result<std::vector<Event>> ParseEventsJson(std::string_view text, std::string_view source) {
  const std::string src(source);
  TL_ASSIGN_OR_RETURN(Json j, ParseJson(text, source));
  if (!j.is_object() || j.value("format", "") != "touchline-events") {
    return ParseError(src + ": field 'format': expected \"touchline-events\"");
  }
  TL_ASSIGN_OR_RETURN(const Json* list, JsonField(j, "events", src));
  if (!list->is_array()) return ParseError(src + ": field 'events': expected an array");
  std::vector<Event> events;
  events.reserve(list->size());
  for (size_t i = 0; i < list->size(); ++i) {
    const Json& o = (*list)[i];
    const std::string where = fmt::format("{}: events[{}]", src, i);
    if (!o.is_object()) return ParseError(where + ": expected an object");
    Event e;
    TL_ASSIGN_OR_RETURN(std::string type, JsonString(o, "type", where));
    auto t = EventTypeFromString(type);
    if (!t) return ParseError(where + ": field 'type': " + t.error().message);
    e.type = *t;
    TL_ASSIGN_OR_RETURN(e.start_s, JsonNumber(o, "start_s", where));
    e.end_s = e.start_s;
    if (o.contains("end_s")) {
      TL_ASSIGN_OR_RETURN(e.end_s, JsonNumber(o, "end_s", where));
    }
    if (!std::isfinite(e.start_s) || !std::isfinite(e.end_s) || e.end_s < e.start_s) {
      return ParseError(where + ": fields 'start_s'/'end_s': need finite times, end >= start");
    }
    auto opt_int = [&](const char* key, long long fallback) -> Result<long long> {
      auto it = o.find(key);
      if (it == o.end() || it->is_null()) return fallback;
      if (!it->is_number_integer())
        return ParseError(fmt::format("{}: field '{}': expected an integer", where, key));
      return it->get<long long>();
    };
    TL_ASSIGN_OR_RETURN(e.start_frame, opt_int("start_frame", 0));
    TL_ASSIGN_OR_RETURN(e.end_frame, opt_int("end_frame", e.start_frame));
    TL_ASSIGN_OR_RETURN(long long period, opt_int("period", 1));
    e.period = static_cast<int>(period);
    auto opt_string = [&](const char* key) -> Result<std::string> {
      auto it = o.find(key);
      if (it == o.end() || it->is_null()) return std::string();
      if (!it->is_string())
        return ParseError(fmt::format("{}: field '{}': expected a string", where, key));
      return it->get<std::string>();
    };
    auto opt_number = [&](const char* key) -> Result<std::optional<double>> {
      auto it = o.find(key);
      if (it == o.end() || it->is_null()) return std::optional<double>();
      if (!it->is_number())
        return ParseError(fmt::format("{}: field '{}': expected a number or null", where, key));
      return std::optional<double>(it->get<double>());
    };
    TL_ASSIGN_OR_RETURN(std::string team, opt_string("team"));
    if (!team.empty()) {
      auto side = TeamSideFromString(team);
      if (!side) return ParseError(where + ": field 'team': " + side.error().message);
      e.team = *side;
    }
    TL_ASSIGN_OR_RETURN(e.player, opt_string("player"));
    TL_ASSIGN_OR_RETURN(e.receiver, opt_string("receiver"));
    TL_ASSIGN_OR_RETURN(e.start_x_m, opt_number("start_x_m"));
    TL_ASSIGN_OR_RETURN(e.start_y_m, opt_number("start_y_m"));
    TL_ASSIGN_OR_RETURN(e.end_x_m, opt_number("end_x_m"));
    TL_ASSIGN_OR_RETURN(e.end_y_m, opt_number("end_y_m"));
    TL_ASSIGN_OR_RETURN(std::string pass_type, opt_string("pass_type"));
    if (!pass_type.empty()) {
      auto pt = PassTypeFromString(pass_type);
      if (!pt) return ParseError(where + ": field 'pass_type': " + pt.error().message);
      e.pass_type = *pt;
    }
    TL_ASSIGN_OR_RETURN(std::string outcome, opt_string("outcome"));
    auto oc = OutcomeFromString(outcome);
    if (!oc) return ParseError(where + ": field 'outcome': " + oc.error().message);
    e.outcome = *oc;
    TL_ASSIGN_OR_RETURN(std::optional<double> confidence, opt_number("confidence"));
    e.confidence = confidence.value_or(1.0);
    if (!(e.confidence >= 0 && e.confidence <= 1))
      return ParseError(where + ": field 'confidence': expected a number in 0..1");
    TL_ASSIGN_OR_RETURN(std::string src_name, opt_string("source"));
    if (!src_name.empty()) {
      auto s = EventSourceFromString(src_name);
      if (!s) return ParseError(where + ": field 'source': " + s.error().message);
      e.source = *s;
    }
    events.push_back(std::move(e));
  }
  return events;
}

Result<std::vector<Event>> ReadEventsJson(const std::filesystem::path& path) {
  TL_ASSIGN_OR_RETURN(std::string text, ReadFileToString(path));
  return ParseEventsJson(text, path.string());
}

}  // namespace touchline::events
