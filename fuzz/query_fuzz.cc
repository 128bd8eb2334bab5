// The tag query language (`tags query --where`, the review API). A parsed
// query's canonical form must parse again to the same canonical form, and
// evaluating it on a tag must not fail.
#include <cstdio>
#include <cstdlib>

#include "fuzz_target.h"
#include "touchline/tagging/query.h"

namespace {
void Run(std::string_view data) {
  using touchline::tagging::TagQuery;
  auto query = TagQuery::Parse(data);
  if (!query) return;
  const std::string canonical = query->ToString();
  auto again = TagQuery::Parse(canonical);
  if (!again || again->ToString() != canonical) {
    std::fprintf(stderr, "canonical form '%s' does not parse back to itself: %s\n",
                 canonical.c_str(),
                 again ? again->ToString().c_str() : again.error().message.c_str());
    std::abort();
  }
  touchline::tagging::Tag tag;
  tag.code = "attacking.pass.through_ball";
  tag.start_ms = 61'000;
  tag.end_ms = 62'500;
  tag.qualifiers = {{"outcome", "complete"}};
  tag.players = {"A10", "A9"};
  tag.team = "A";
  tag.x_m = 70;
  tag.y_m = 30;
  touchline::tagging::RosterEntry player;
  player.player = "A10";
  touchline::tagging::QueryRow row;
  row.tag = &tag;
  row.analyst = "ana";
  row.players = {&player, nullptr};
  (void)query->Matches(row);
}
}  // namespace
TOUCHLINE_FUZZ_TARGET(query, Run);
