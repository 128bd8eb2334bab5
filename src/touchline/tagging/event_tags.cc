#include "touchline/tagging/event_tags.h"

#include <fmt/format.h>

namespace touchline::tagging {

std::vector<ImportedTag> TagsFromEvents(const std::vector<events::Event>& list) {
  using events::EventType;
  std::vector<ImportedTag> out;
  out.reserve(list.size());
  const events::Event* last_restart = nullptr;
  for (size_t i = 0; i < list.size(); ++i) {
    const events::Event& e = list[i];
    ImportedTag it;
    it.analyst = std::string(kAutoAnalyst);
    Tag& t = it.tag;
    t.start_ms = e.start_s * 1000.0;
    t.end_ms = std::max(t.start_ms, e.end_s * 1000.0);
    if (e.team) t.team = *e.team == events::TeamSide::kHome ? "A" : "B";
    if (!e.player.empty()) t.players.push_back(e.player);
    if (!e.receiver.empty()) t.players.push_back(e.receiver);
    if (e.start_x_m && e.start_y_m) {
      t.x_m = e.start_x_m;
      t.y_m = e.start_y_m;
    }
    if (e.outcome != events::Outcome::kNone)
      t.qualifiers["outcome"] = std::string(events::ToString(e.outcome));
    t.external_id = std::to_string(i + 1);
    t.notes = fmt::format("{} {}, confidence {:.2f}", events::ToString(e.source),
                          events::ToString(e.type), e.confidence);
    switch (e.type) {
      case EventType::kPass:
        t.code = e.pass_type ? fmt::format("attacking.pass.{}", events::ToString(*e.pass_type))
                             : "attacking.pass";
        break;
      case EventType::kCarry:
        t.code = "attacking.dribble.carry";
        break;
      case EventType::kShot: {
        // A shot within 5 s of the same team's free kick or corner is a
        // set-piece shot, as the built-in schema defines it.
        const bool set_piece = last_restart && last_restart->team == e.team &&
                               (last_restart->type == EventType::kFreeKick ||
                                last_restart->type == EventType::kCorner) &&
                               e.start_s - last_restart->start_s <= 5.0;
        t.code = set_piece ? "attacking.shot.set_piece" : "attacking.shot.open_play";
        break;
      }
      default:
        t.code = fmt::format("events.{}", events::ToString(e.type));
        break;
    }
    if (events::IsRestart(e.type)) last_restart = &e;
    out.push_back(std::move(it));
  }
  return out;
}

Result<std::vector<ImportedTag>> ParseTouchlineEventsAsTags(std::string_view text,
                                                            std::string_view source) {
  TL_ASSIGN_OR_RETURN(auto list, events::ParseEventsJson(text, source));
  auto tags = TagsFromEvents(list);
  for (size_t i = 0; i < tags.size(); ++i) {
    auto status = ValidateTag(tags[i].tag);
    if (!status)
      return ParseError(fmt::format("{}: events[{}]: {}", source, i, status.error().message));
  }
  return tags;
}

}  // namespace touchline::tagging
