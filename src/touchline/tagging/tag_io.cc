#include "touchline/tagging/tag_io.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <pugixml.hpp>
#include <set>
#include <sstream>

#include "touchline/events/metrica_events.h"
#include "touchline/tagging/event_tags.h"
#include "touchline/util/csv.h"
#include "touchline/util/file.h"
#include "touchline/util/json.h"
#include "touchline/util/strings.h"

namespace touchline::tagging {

std::string_view ToString(TagFileFormat format) {
  switch (format) {
    case TagFileFormat::kCsv:
      return "csv";
    case TagFileFormat::kSportscodeXml:
      return "xml";
    case TagFileFormat::kMetricaCsv:
      return "metrica-csv";
    case TagFileFormat::kMetricaJson:
      return "metrica-json";
    case TagFileFormat::kTouchlineEvents:
      return "touchline-events";
  }
  return "csv";
}

std::optional<TagFileFormat> TagFileFormatFromString(std::string_view name) {
  if (name == "csv") return TagFileFormat::kCsv;
  if (name == "xml" || name == "sportscode") return TagFileFormat::kSportscodeXml;
  if (name == "metrica-csv") return TagFileFormat::kMetricaCsv;
  if (name == "metrica-json") return TagFileFormat::kMetricaJson;
  if (name == "touchline-events") return TagFileFormat::kTouchlineEvents;
  return std::nullopt;
}

Status MetricaImportOptions::Validate() const {
  if (!(pitch_length_m > 0))
    return InvalidArgument("MetricaImportOptions.pitch_length_m: must be > 0");
  if (!(pitch_width_m > 0))
    return InvalidArgument("MetricaImportOptions.pitch_width_m: must be > 0");
  return OkStatus();
}

namespace {

// Seconds (as files store them) to ms, rounded to 1 us so that 3.6 s is
// exactly 3600 ms and survives a round trip.
double MsFromSeconds(double s) { return std::round(s * 1e6) / 1e3; }

std::string FormatNumber(double v) { return fmt::format("{}", v); }

constexpr std::string_view kQualifierPrefix = "q.";

// ---------------------------------------------------------------- CSV

const std::vector<std::string> kCsvFixedColumns = {
    "id", "analyst", "start_ms", "end_ms", "code", "team", "players", "x_m", "y_m", "notes"};

}  // namespace

Result<std::vector<ImportedTag>> ParseTagCsv(std::string_view text, std::string_view source) {
  TL_ASSIGN_OR_RETURN(CsvTable table, ParseCsv(text, {}, std::string(source)));
  TL_ASSIGN_OR_RETURN(size_t c_start, table.RequireColumn("start_ms"));
  TL_ASSIGN_OR_RETURN(size_t c_code, table.RequireColumn("code"));
  auto c_id = table.Column("id");
  auto c_analyst = table.Column("analyst");
  auto c_end = table.Column("end_ms");
  auto c_team = table.Column("team");
  auto c_players = table.Column("players");
  auto c_x = table.Column("x_m");
  auto c_y = table.Column("y_m");
  auto c_notes = table.Column("notes");
  std::vector<std::pair<std::string, size_t>> qualifier_columns;
  for (size_t c = 0; c < table.header.size(); ++c) {
    const std::string& h = table.header[c];
    if (StartsWith(h, kQualifierPrefix)) {
      if (h.size() == kQualifierPrefix.size()) {
        return ParseError(
            fmt::format("{}:1: column {}: qualifier column 'q.' needs a name", source, c + 1));
      }
      qualifier_columns.push_back({h.substr(kQualifierPrefix.size()), c});
    } else if (std::find(kCsvFixedColumns.begin(), kCsvFixedColumns.end(), h) ==
               kCsvFixedColumns.end()) {
      return ParseError(fmt::format("{}:1: unknown column '{}' (expected {} or q.<qualifier>)",
                                    source, h, Join(kCsvFixedColumns, ", ")));
    }
  }
  auto field = [](const CsvRow& row, std::optional<size_t> c) -> std::string {
    return c ? std::string(Trim(row.fields[*c])) : std::string();
  };
  std::vector<ImportedTag> out;
  out.reserve(table.rows.size());
  for (const auto& row : table.rows) {
    ImportedTag it;
    Tag& t = it.tag;
    TL_ASSIGN_OR_RETURN(t.start_ms, table.GetDouble(row, c_start));
    t.end_ms = t.start_ms;
    if (c_end && !field(row, c_end).empty()) {
      TL_ASSIGN_OR_RETURN(t.end_ms, table.GetDouble(row, *c_end));
    }
    t.code = field(row, c_code);
    t.external_id = field(row, c_id);
    it.analyst = field(row, c_analyst);
    t.team = field(row, c_team);
    t.notes = c_notes ? row.fields[*c_notes] : "";
    for (const auto& p : Split(field(row, c_players), ';')) {
      if (!Trim(p).empty()) t.players.emplace_back(Trim(p));
    }
    if (c_x && !field(row, c_x).empty()) {
      TL_ASSIGN_OR_RETURN(double x, table.GetDouble(row, *c_x));
      t.x_m = x;
    }
    if (c_y && !field(row, c_y).empty()) {
      TL_ASSIGN_OR_RETURN(double y, table.GetDouble(row, *c_y));
      t.y_m = y;
    }
    for (const auto& [name, c] : qualifier_columns) {
      std::string v(Trim(row.fields[c]));
      if (!v.empty()) t.qualifiers[name] = v;
    }
    auto status = ValidateTag(t);
    if (!status) return ParseError(table.Where(row) + ": " + status.error().message);
    out.push_back(std::move(it));
  }
  return out;
}

std::string FormatTagCsv(const std::vector<Tag>& tags, const std::vector<Analyst>& analysts) {
  std::map<analyst_id_t, std::string> names;
  for (const auto& a : analysts) names[a.id] = a.name;
  std::set<std::string> qualifier_names;
  for (const auto& t : tags) {
    for (const auto& [k, v] : t.qualifiers) qualifier_names.insert(k);
  }
  std::vector<std::string> header = kCsvFixedColumns;
  for (const auto& q : qualifier_names) header.push_back(std::string(kQualifierPrefix) + q);
  std::string out = CsvLine(header);
  for (const auto& t : tags) {
    std::vector<std::string> f = {t.external_id.empty() ? std::to_string(t.id) : t.external_id,
                                  names.contains(t.analyst_id) ? names[t.analyst_id] : "",
                                  FormatNumber(t.start_ms),
                                  FormatNumber(t.end_ms),
                                  t.code,
                                  t.team,
                                  Join(t.players, ";"),
                                  t.x_m ? FormatNumber(*t.x_m) : "",
                                  t.y_m ? FormatNumber(*t.y_m) : "",
                                  t.notes};
    for (const auto& q : qualifier_names) {
      auto it = t.qualifiers.find(q);
      f.push_back(it == t.qualifiers.end() ? "" : it->second);
    }
    out += CsvLine(f);
  }
  return out;
}

// ---------------------------------------------------------------- Sportscode XML

namespace {

int LineOfOffset(std::string_view text, ptrdiff_t offset) {
  if (offset < 0) return 0;
  size_t end = std::min(static_cast<size_t>(offset), text.size());
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + end, '\n'));
}

// Reserved label groups that map to Tag fields instead of qualifiers.
constexpr std::string_view kGroupPlayer = "player";
constexpr std::string_view kGroupTeam = "team";
constexpr std::string_view kGroupNotes = "notes";
constexpr std::string_view kGroupX = "x_m";
constexpr std::string_view kGroupY = "y_m";

}  // namespace

Result<std::vector<ImportedTag>> ParseSportscodeXml(std::string_view text,
                                                    std::string_view source) {
  pugi::xml_document doc;
  pugi::xml_parse_result parsed = doc.load_buffer(text.data(), text.size());
  if (!parsed) {
    return ParseError(fmt::format("{}:{}: malformed XML ({})", source,
                                  LineOfOffset(text, parsed.offset), parsed.description()));
  }
  pugi::xml_node file = doc.child("file");
  if (!file)
    return ParseError(
        fmt::format("{}: not a Sportscode XML file (no <file> root element)", source));
  pugi::xml_node all = file.child("ALL_INSTANCES");
  if (!all) return ParseError(fmt::format("{}: <file> has no <ALL_INSTANCES> element", source));
  std::vector<ImportedTag> out;
  for (pugi::xml_node inst : all.children("instance")) {
    std::string where =
        fmt::format("{}:{}: <instance>", source, LineOfOffset(text, inst.offset_debug()));
    auto text_of = [&](const char* name) -> std::optional<std::string> {
      pugi::xml_node n = inst.child(name);
      if (!n) return std::nullopt;
      return std::string(Trim(n.text().as_string()));
    };
    auto number = [&](const char* name) -> Result<double> {
      auto v = text_of(name);
      if (!v) return ParseError(where + ": missing <" + name + ">");
      auto d = ParseDouble(*v);
      if (!d || !std::isfinite(*d))
        return ParseError(where + ": <" + name + ">: not a number: '" + *v + "'");
      return *d;
    };
    ImportedTag it;
    Tag& t = it.tag;
    t.external_id = text_of("ID").value_or("");
    auto code = text_of("code");
    if (!code || code->empty()) return ParseError(where + ": missing or empty <code>");
    t.code = *code;
    TL_ASSIGN_OR_RETURN(double start_s, number("start"));
    TL_ASSIGN_OR_RETURN(double end_s, number("end"));
    t.start_ms = MsFromSeconds(start_s);
    t.end_ms = MsFromSeconds(end_s);
    for (pugi::xml_node label : inst.children("label")) {
      std::string group = std::string(Trim(label.child("group").text().as_string()));
      std::string value = label.child("text").text().as_string();
      if (!label.child("text")) {
        return ParseError(fmt::format("{}:{}: <label> without <text>", source,
                                      LineOfOffset(text, label.offset_debug())));
      }
      if (group.empty()) group = "label";
      if (group == kGroupPlayer) {
        t.players.push_back(value);
      } else if (group == kGroupTeam) {
        t.team = value;
      } else if (group == kGroupNotes) {
        t.notes = value;
      } else if (group == kGroupX || group == kGroupY) {
        auto d = ParseDouble(value);
        if (!d) return ParseError(where + ": label '" + group + "': not a number: '" + value + "'");
        (group == kGroupX ? t.x_m : t.y_m) = *d;
      } else {
        if (t.qualifiers.contains(group)) {
          // Sportscode allows a group twice; keep both values, in order.
          t.qualifiers[group] += ";" + value;
        } else {
          t.qualifiers[group] = value;
        }
      }
    }
    auto status = ValidateTag(t);
    if (!status) return ParseError(where + ": " + status.error().message);
    out.push_back(std::move(it));
  }
  return out;
}

std::string FormatSportscodeXml(const std::vector<Tag>& tags) {
  pugi::xml_document doc;
  auto decl = doc.append_child(pugi::node_declaration);
  decl.append_attribute("version") = "1.0";
  decl.append_attribute("encoding") = "utf-8";
  pugi::xml_node all = doc.append_child("file").append_child("ALL_INSTANCES");
  for (const auto& t : tags) {
    pugi::xml_node inst = all.append_child("instance");
    inst.append_child("ID").text().set(
        (t.external_id.empty() ? std::to_string(t.id) : t.external_id).c_str());
    inst.append_child("start").text().set(FormatNumber(t.start_ms / 1000.0).c_str());
    inst.append_child("end").text().set(FormatNumber(t.end_ms / 1000.0).c_str());
    inst.append_child("code").text().set(t.code.c_str());
    auto label = [&](std::string_view group, const std::string& text) {
      pugi::xml_node l = inst.append_child("label");
      l.append_child("group").text().set(std::string(group).c_str());
      l.append_child("text").text().set(text.c_str());
    };
    if (!t.team.empty()) label(kGroupTeam, t.team);
    for (const auto& p : t.players) label(kGroupPlayer, p);
    for (const auto& [k, v] : t.qualifiers) {
      for (const auto& part : Split(v, ';')) label(k, part);
    }
    if (t.x_m) label(kGroupX, FormatNumber(*t.x_m));
    if (t.y_m) label(kGroupY, FormatNumber(*t.y_m));
    if (!t.notes.empty()) label(kGroupNotes, t.notes);
  }
  std::ostringstream os;
  doc.save(os, "    ", pugi::format_default, pugi::encoding_utf8);
  return os.str();
}

// ---------------------------------------------------------------- Metrica

namespace {

std::string Slug(std::string_view s) {
  std::string out;
  for (char ch : ToLower(Trim(s))) {
    if (std::isalnum(static_cast<unsigned char>(ch))) {
      out += ch;
    } else if (!out.empty() && out.back() != '_') {
      out += '_';
    }
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  return out;
}

bool Contains(std::string_view haystack, std::string_view needle) {
  return haystack.find(needle) != std::string_view::npos;
}

using events::MetricaEvent;

Result<ImportedTag> MapMetricaEvent(const MetricaEvent& e, const MetricaEvent* previous,
                                    const MetricaImportOptions& o) {
  ImportedTag it;
  Tag& t = it.tag;
  t.external_id = std::to_string(e.index);
  t.start_ms = MsFromSeconds(e.start_s);
  // Metrica writes end 0 for instant events (set pieces, cards).
  t.end_ms = std::max(t.start_ms, MsFromSeconds(e.end_s));
  t.team = e.team;
  if (!e.from.empty()) t.players.push_back(e.from);
  if (!e.to.empty()) t.players.push_back(e.to);
  if (e.start_x && e.start_y) {
    t.x_m = *e.start_x * o.pitch_length_m;
    t.y_m = *e.start_y * o.pitch_width_m;
  }
  t.notes = fmt::format("metrica {}{}{}, period {}", e.type, e.subtype.empty() ? "" : " / ",
                        e.subtype, e.period);
  const std::string& st = e.subtype;
  std::string raw = "metrica." + Slug(e.type) + (st.empty() ? "" : "." + Slug(st));
  t.code = raw;
  if (o.map_to_builtin) {
    if (e.type == "PASS") {
      t.qualifiers["outcome"] = "success";  // Metrica records failed passes as BALL LOST.
      if (Contains(st, "HEAD")) t.qualifiers["body_part"] = "head";
      if (Contains(st, "CROSS")) {
        t.code = "attacking.pass.cross";
      } else if (Contains(st, "THROUGH BALL")) {
        t.code = "attacking.pass.through_ball";
      } else if (st.empty() || st == "HEAD" || st == "DEEP BALL") {
        if (e.start_x && e.start_y && e.end_x && e.end_y) {
          double dx = (*e.end_x - *e.start_x) * o.pitch_length_m;
          double dy = (*e.end_y - *e.start_y) * o.pitch_width_m;
          double length_m = std::hypot(dx, dy);
          // The built-in schema's length dimension: [0,15) [15,30) [30,inf).
          t.code = length_m < 15
                       ? "attacking.pass.short"
                       : (length_m < 30 ? "attacking.pass.medium" : "attacking.pass.long");
        } else {
          t.code = "attacking.pass";
        }
      }
    } else if (e.type == "CARRY") {
      t.code = "attacking.dribble.carry";
    } else if (e.type == "CHALLENGE" && Contains(st, "DRIBBLE")) {
      t.code = "attacking.dribble.take_on";
      if (Contains(st, "WON")) t.qualifiers["outcome"] = "success";
      if (Contains(st, "LOST")) t.qualifiers["outcome"] = "failure";
    } else if (e.type == "SHOT") {
      // A shot straight after the same team's free kick or corner is a
      // set-piece shot; after a penalty set piece, a penalty.
      std::string situation = "open_play";
      if (previous && previous->type == "SET PIECE" && previous->team == e.team) {
        if (Contains(previous->subtype, "PENALTY")) {
          situation = "penalty";
        } else if (Contains(previous->subtype, "FREE KICK") ||
                   Contains(previous->subtype, "CORNER")) {
          situation = "set_piece";
        }
      }
      t.code = "attacking.shot." + situation;
      t.qualifiers["outcome"] =
          Contains(st, "GOAL") || Contains(st, "ON TARGET") ? "success" : "failure";
      if (Contains(st, "HEAD")) t.qualifiers["body_part"] = "head";
    }
  }
  auto status = ValidateTag(t);
  if (!status) return ParseError(e.where + ": " + status.error().message);
  return it;
}

Result<std::vector<ImportedTag>> MapAll(const std::vector<MetricaEvent>& events,
                                        const MetricaImportOptions& o) {
  std::vector<ImportedTag> out;
  out.reserve(events.size());
  for (size_t i = 0; i < events.size(); ++i) {
    TL_ASSIGN_OR_RETURN(ImportedTag t, MapMetricaEvent(events[i], i ? &events[i - 1] : nullptr, o));
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace

Result<std::vector<ImportedTag>> ParseMetricaEventsCsv(std::string_view text,
                                                       std::string_view source,
                                                       const MetricaImportOptions& options) {
  TL_RETURN_IF_ERROR(options.Validate());
  TL_ASSIGN_OR_RETURN(auto events, events::ParseMetricaEventsCsv(text, source));
  return MapAll(events, options);
}

Result<std::vector<ImportedTag>> ParseMetricaEventsJson(std::string_view text,
                                                        std::string_view source,
                                                        const MetricaImportOptions& options) {
  TL_RETURN_IF_ERROR(options.Validate());
  TL_ASSIGN_OR_RETURN(auto events, events::ParseMetricaEventsJson(text, source));
  return MapAll(events, options);
}

Result<std::vector<ImportedTag>> ReadTagFile(const std::filesystem::path& path,
                                             TagFileFormat format,
                                             const MetricaImportOptions& metrica) {
  TL_ASSIGN_OR_RETURN(std::string text, ReadFileToString(path));
  std::string source = path.string();
  switch (format) {
    case TagFileFormat::kCsv:
      return ParseTagCsv(text, source);
    case TagFileFormat::kSportscodeXml:
      return ParseSportscodeXml(text, source);
    case TagFileFormat::kMetricaCsv:
      return ParseMetricaEventsCsv(text, source, metrica);
    case TagFileFormat::kMetricaJson:
      return ParseMetricaEventsJson(text, source, metrica);
    case TagFileFormat::kTouchlineEvents:
      return ParseTouchlineEventsAsTags(text, source);
  }
  return Unsupported("unknown tag file format");
}

Result<ImportSummary> ImportTags(TagStore& store, match_id_t match_id,
                                 std::string_view default_analyst,
                                 const std::vector<ImportedTag>& tags) {
  TL_RETURN_IF_ERROR(store.GetMatch(match_id));
  ImportSummary summary;
  std::map<std::string, analyst_id_t> ids;
  TL_ASSIGN_OR_RETURN(auto existing, store.ListAnalysts());
  for (const auto& a : existing) ids[a.name] = a.id;
  std::vector<Tag> batch;
  batch.reserve(tags.size());
  for (const auto& it : tags) {
    std::string name = it.analyst.empty() ? std::string(default_analyst) : it.analyst;
    if (name.empty()) {
      return InvalidArgument(
          "import: a tag has no analyst and no default analyst was given (--analyst)");
    }
    if (!ids.contains(name)) {
      TL_ASSIGN_OR_RETURN(Analyst a, store.GetOrAddAnalyst(name));
      ids[name] = a.id;
      ++summary.analysts_created;
    }
    Tag t = it.tag;
    t.match_id = match_id;
    t.analyst_id = ids[name];
    batch.push_back(std::move(t));
  }
  TL_ASSIGN_OR_RETURN(summary.ids, store.AddTags(batch));
  return summary;
}

}  // namespace touchline::tagging
