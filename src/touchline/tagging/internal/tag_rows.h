// Pieces of the tag store shared by the SQLite and PostgreSQL backends: the
// store's timestamps and the JSON text columns of a tag row.
#pragma once

#include <string>

#include "touchline/tagging/tag_store.h"

namespace touchline::tagging::internal {

// Now as ISO 8601 UTC with milliseconds ("2024-08-17T15:30:00.123Z").
std::string NowIso8601();
// The qualifiers column: a JSON object of strings.
std::string QualifiersJson(const Tag& tag);
// The players column: a JSON array of strings.
std::string PlayersJson(const Tag& tag);
// Fills tag->qualifiers and tag->players from their column texts; errors
// name `where` (database and tag).
Status ParseTagJsonColumns(const std::string& qualifiers, const std::string& players,
                           const std::string& where, Tag* tag);

}  // namespace touchline::tagging::internal
