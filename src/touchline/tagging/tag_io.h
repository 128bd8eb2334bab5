// Tag import and export: Touchline's tag CSV, Sportscode-style XML
// (instances with ID, start/end in seconds, code and group/text labels),
// and Metrica Sports event data (CSV of Sample Games 1-2, JSON of Sample
// Game 3). Layouts and mappings are in doc/formats.md. Parsers are pure
// (text in, tags out) and report malformed input with file, line and field;
// ImportTags stores a parsed file in ONE transaction.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "touchline/tagging/tag_store.h"
#include "touchline/util/status.h"

namespace touchline::tagging {

// kTouchlineEvents: events.json of `touchline events` (tagging/event_tags.h).
enum class TagFileFormat { kCsv, kSportscodeXml, kMetricaCsv, kMetricaJson, kTouchlineEvents };
std::string_view ToString(TagFileFormat format);
std::optional<TagFileFormat> TagFileFormatFromString(std::string_view name);

// A tag read from a file, before it has a match and analyst in a store.
struct ImportedTag {
  Tag tag;              // match_id/analyst_id unset.
  std::string analyst;  // Analyst named by the file; empty: the importer's default.
};

struct MetricaImportOptions {
  double pitch_length_m = 105;  // Metrica's sample games are 105 x 68 m (their README).
  double pitch_width_m = 68;
  // true: map to the built-in schema's codes where one fits (PASS ->
  // attacking.pass.<length>, CARRY -> attacking.dribble.carry, SHOT ->
  // attacking.shot.*); other events and false: metrica.<type>[.<subtype>].
  bool map_to_builtin = true;

  Status Validate() const;
};

// Parsers. `source` names the file in messages.
Result<std::vector<ImportedTag>> ParseTagCsv(std::string_view text, std::string_view source);
Result<std::vector<ImportedTag>> ParseSportscodeXml(std::string_view text, std::string_view source);
Result<std::vector<ImportedTag>> ParseMetricaEventsCsv(std::string_view text,
                                                       std::string_view source,
                                                       const MetricaImportOptions& options);
Result<std::vector<ImportedTag>> ParseMetricaEventsJson(std::string_view text,
                                                        std::string_view source,
                                                        const MetricaImportOptions& options);
// Reads and parses a file in the given format.
Result<std::vector<ImportedTag>> ReadTagFile(const std::filesystem::path& path,
                                             TagFileFormat format,
                                             const MetricaImportOptions& metrica = {});

// Writers. analyst_names maps analyst ids to names for the CSV's analyst column.
std::string FormatTagCsv(const std::vector<Tag>& tags, const std::vector<Analyst>& analysts);
std::string FormatSportscodeXml(const std::vector<Tag>& tags);

struct ImportSummary {
  std::vector<tag_id_t> ids;  // New tag ids in file order.
  int analysts_created = 0;
};

// Stores parsed tags for one match. Analysts named in the file are created
// when missing (each in its own small transaction, before the import);
// all tags go in ONE transaction: a crash leaves none or all of them.
Result<ImportSummary> ImportTags(TagStore& store, match_id_t match_id,
                                 std::string_view default_analyst,
                                 const std::vector<ImportedTag>& tags);

}  // namespace touchline::tagging
