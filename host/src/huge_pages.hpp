// Large host allocations backed by huge pages where the system offers them.
#pragma once

#include <cstddef>
#include <vector>

namespace vkisect::detail {

// The huge page size of x86-64 and arm64 Linux (with 4 KiB base pages).
constexpr size_t huge_page_bytes = size_t(2) << 20;
// Allocations from this size on are worth a whole huge page: faulting in
// 2 MiB as one huge page costs less than 64 faults of 4 KiB pages.
constexpr size_t huge_placement_min_bytes = size_t(256) << 10;

// `bytes` rounded up to whole huge pages.
constexpr size_t whole_huge_pages(size_t bytes)
{
    return (bytes + huge_page_bytes - 1) / huge_page_bytes * huge_page_bytes;
}

// Asks the kernel to back [data, data + bytes) with huge pages where it
// can (Linux transparent huge pages in "madvise" mode; a no-op elsewhere and
// for ranges smaller than a huge page). A hits query copies up to gigabytes
// of records into fresh memory, and faulting that in 4 KiB pages cost more
// than the copy (BENCHMARKS.md). Used on memory vkisect allocates, and on a
// CPU device's (lavapipe's) buffer memory, which is ordinary host memory.
void advise_huge_pages(void* data, size_t bytes);

// Reserves room for n elements in `v`, backed by huge pages as above,
// where v cannot be a HugeArray (a result handed to the caller). Its start
// short of a huge-page boundary stays in 4 KiB pages; so would its end,
// but from a huge page's worth of elements on it reserves a huge page
// more, so that the n elements end inside the advised range (a record
// mapping measured with it: 9.1 to 9.4 -> 7.1 to 7.7 ms for a closest
// query's 283,208 records; BENCHMARKS.md, "Less work around the walk").
// The advice stays on the address range after the vector frees it, so
// later allocations there may get huge pages too.
template <class T>
void reserve_huge(std::vector<T>& v, size_t n)
{
    v.reserve(n + (n * sizeof(T) >= huge_page_bytes ? (huge_page_bytes + sizeof(T) - 1) / sizeof(T) : 0));
    advise_huge_pages(v.data(), v.capacity() * sizeof(T));
}

// A result of n value-initialized elements for the caller (a std::vector),
// reserved as reserve_huge does.
template <class T> std::vector<T> huge_result(size_t n)
{
    std::vector<T> v;
    reserve_huge(v, n);
    v.resize(n);
    return v;
}

// Whether allocate_huge places large arrays on huge-page boundaries here
// (Linux; the advice to back them by huge pages is taken where the kernel
// has transparent huge pages); elsewhere it is operator new.
#if defined(__linux__)
constexpr bool huge_placement_available = true;
#else
constexpr bool huge_placement_available = false;
#endif

// Memory of `bytes` for a HugeArray: from huge_placement_min_bytes on, whole
// huge pages of their own (mapped on a huge-page boundary and advised), else
// operator new's. Throws std::bad_alloc when there is none.
void* allocate_huge(size_t bytes);
// Frees what allocate_huge(bytes) returned.
void free_huge(void* data, size_t bytes) noexcept;

// std::allocator's contract on allocate_huge: every byte of a large array
// can be backed by huge pages. On the benchmark machine (a virtual machine)
// a 4 KiB page's first touch costs about 11 us, a huge page's (2 MiB,
// zeroed) about 160 us, and a large allocation's ends short of huge-page
// boundaries alone took up to 1,024 of the former (BENCHMARKS.md, "Huge
// pages from end to end").
template <class T>
struct HugePageAllocator {
    static_assert(alignof(T) <= __STDCPP_DEFAULT_NEW_ALIGNMENT__, "operator new's alignment, for small arrays");
    using value_type = T;
    HugePageAllocator() = default;
    template <class U>
    HugePageAllocator(const HugePageAllocator<U>&) noexcept
    {
    }
    T* allocate(size_t n) { return static_cast<T*>(allocate_huge(n * sizeof(T))); }
    void deallocate(T* data, size_t n) noexcept { free_huge(data, n * sizeof(T)); }
    friend bool operator==(const HugePageAllocator&, const HugePageAllocator&) { return true; }
};

// A large array of the library's own (scratch, a BVH's, a plan's).
template <class T>
using HugeArray = std::vector<T, HugePageAllocator<T>>;

// A HugeArray of n value-initialized elements.
template <class T>
HugeArray<T> huge_vector(size_t n)
{
    return HugeArray<T>(n);
}

} // namespace vkisect::detail
