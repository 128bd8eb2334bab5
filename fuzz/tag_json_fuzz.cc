// A tag as JSON: the body of POST/PUT /api/.../tags, the edit history and the
// tag context. A tag that parses must survive ToJson -> TagFromJson unchanged.
#include <cstdio>
#include <cstdlib>

#include "fuzz_target.h"
#include "touchline/tagging/tag_store.h"
#include "touchline/util/json.h"

namespace {
void Run(std::string_view data) {
  using touchline::tagging::TagFromJson;
  auto json = touchline::ParseJson(data, "request body");
  if (!json) return;
  (void)touchline::tagging::TagContextFromJson(*json, "request body");
  auto tag = TagFromJson(*json, "request body");
  if (!tag) return;
  const touchline::Json written = touchline::tagging::ToJson(*tag);
  auto again = TagFromJson(written, "written tag");
  if (!again || touchline::tagging::ToJson(*again) != written) {
    std::fprintf(
        stderr, "tag %s does not read back: %s\n", written.dump().c_str(),
        again ? touchline::tagging::ToJson(*again).dump().c_str() : again.error().message.c_str());
    std::abort();
  }
}
}  // namespace
TOUCHLINE_FUZZ_TARGET(tag_json, Run);
