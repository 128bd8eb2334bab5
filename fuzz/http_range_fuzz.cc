// The Range header of media requests. The first 8 bytes of an input are the
// resource size (little endian), the rest the header value. Checks the
// answer against the header's contract: a range lies inside the resource.
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "fuzz_target.h"
#include "touchline/server/byte_range.h"

namespace {
void Run(std::string_view data) {
  std::uint64_t size = 0;
  if (data.size() >= 8) {
    std::memcpy(&size, data.data(), 8);
    data.remove_prefix(8);
    size %= std::uint64_t{1} << 50;  // Files up to 1 PiB.
  }
  auto range = touchline::server::ParseByteRange(data, size);
  if (!range) return;
  if (range->first > range->last || range->last >= size) {
    std::fprintf(stderr, "range %llu-%llu outside a resource of %llu bytes\n",
                 static_cast<unsigned long long>(range->first),
                 static_cast<unsigned long long>(range->last),
                 static_cast<unsigned long long>(size));
    std::abort();
  }
  (void)touchline::server::ContentRangeHeader(*range, size);
}
}  // namespace
TOUCHLINE_FUZZ_TARGET(http_range, Run);
