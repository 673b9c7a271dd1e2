// Large host allocations backed by huge pages where the system offers them.
#pragma once

#include <cstddef>
#include <vector>

namespace vkisect::detail {

// Asks the kernel to back [data, data + bytes) with huge pages where it
// can (Linux transparent huge pages in "madvise" mode; a no-op elsewhere and
// for ranges smaller than a huge page). A hits query copies up to gigabytes
// of records into fresh memory, and faulting that in 4 KiB pages cost more
// than the copy (BENCHMARKS.md). Used on memory vkisect allocates, and on a
// CPU device's (lavapipe's) buffer memory, which is ordinary host memory.
void advise_huge_pages(void* data, size_t bytes);

// Reserves room for n elements in `v`, backed by huge pages as above: for
// large arrays that are filled at once (the BVH build's, a query's
// scratch), whose 4 KiB page faults cost a fifth of a build (BENCHMARKS.md).
// The advice stays on the address range after the vector frees it, so
// later allocations there may get huge pages too.
template <class T>
void reserve_huge(std::vector<T>& v, size_t n)
{
    v.reserve(n);
    advise_huge_pages(v.data(), v.capacity() * sizeof(T));
}

// A vector of n value-initialized elements, backed by huge pages.
template <class T>
std::vector<T> huge_vector(size_t n)
{
    std::vector<T> v;
    reserve_huge(v, n);
    v.resize(n);
    return v;
}

} // namespace vkisect::detail
