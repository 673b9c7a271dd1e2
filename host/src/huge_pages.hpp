// Large host allocations backed by huge pages where the system offers them.
#pragma once

#include <cstddef>

namespace vkisect::detail {

// Asks the kernel to back [data, data + bytes) with huge pages where it
// can (Linux transparent huge pages in "madvise" mode; a no-op elsewhere and
// for ranges smaller than a huge page). A hits query copies up to gigabytes
// of records into fresh memory, and faulting that in 4 KiB pages cost more
// than the copy (BENCHMARKS.md). Used on memory vkisect allocates, and on a
// CPU device's (lavapipe's) buffer memory, which is ordinary host memory.
void advise_huge_pages(void* data, size_t bytes);

} // namespace vkisect::detail
