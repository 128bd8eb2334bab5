#include "touchline/util/allocator.h"

#include <cstdlib>  // Defines __GLIBC__ (through <features.h>) on glibc.

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace touchline {

bool KeepFrameMemoryForReuse() {
#if defined(__GLIBC__)
  constexpr int kMmapThresholdBytes = 32 << 20;  // glibc's most: HEAP_MAX_SIZE / 2.
  constexpr int kTrimThresholdBytes = 256 << 20;
  // mallopt returns 1 on success. Setting either turns off glibc's dynamic
  // adjustment of both.
  const bool mmap_ok = mallopt(M_MMAP_THRESHOLD, kMmapThresholdBytes) == 1;
  const bool trim_ok = mallopt(M_TRIM_THRESHOLD, kTrimThresholdBytes) == 1;
  return mmap_ok && trim_ok;
#else
  return true;
#endif
}

}  // namespace touchline
