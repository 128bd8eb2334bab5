// Tagging schema JSON (`serve --schema`, `tags schema`, the schema API).
#include "fuzz_target.h"
#include "touchline/tagging/schema.h"
#include "touchline/util/json.h"

namespace {
void Run(std::string_view data) {
  auto json = touchline::ParseJson(data, "schema.json");
  if (!json) return;
  auto schema = touchline::tagging::ParseTagSchema(*json, "schema.json");
  if (schema) (void)touchline::tagging::ValidateSchema(*schema);
}
}  // namespace
TOUCHLINE_FUZZ_TARGET(schema, Run);
