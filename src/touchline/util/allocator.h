// The process's heap policy for video work.
//
// A frame's buffers (decoded images, grey and working-size copies, LK
// pyramids, distance maps, DNN blobs: 0.1-10 MB each) are allocated and freed
// every frame. glibc's defaults serve requests above 128 KB (a threshold that
// grows to at most 32 MB) with fresh mmap()s, and give free memory at the
// top of the heap back to the kernel above 128 KB: so every frame maps,
// faults in (the kernel zeroes each page) and unmaps the same memory again.
// perf on the DFL clip: 14.5 % of the run in the kernel, most of it page
// faults (bench/RESULTS.md). Keeping the memory for reuse removes that.
#pragma once

namespace touchline {

// glibc only (elsewhere a no-op): requests below 32 MB (glibc's largest
// threshold) come from the heap and up to 256 MB of free heap is kept for
// reuse instead of returned to the kernel. Both must be set: setting one
// turns off glibc's adjustment of the other, and either alone is slower than
// the defaults (measured). Call once at the start of main, before any
// thread. Returns false when the C library refused a setting (also under
// AddressSanitizer, whose allocator ignores mallopt).
bool KeepFrameMemoryForReuse();

}  // namespace touchline
