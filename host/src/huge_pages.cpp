#include "huge_pages.hpp"

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include <cstdint>
#include <new>

namespace vkisect::detail {

void advise_huge_pages(void* data, size_t bytes)
{
#if defined(MADV_HUGEPAGE)
    constexpr uintptr_t huge_page = huge_page_bytes;
    const uintptr_t begin = (reinterpret_cast<uintptr_t>(data) + huge_page - 1) & ~(huge_page - 1);
    const uintptr_t end = (reinterpret_cast<uintptr_t>(data) + bytes) & ~(huge_page - 1);
    if (end > begin) {
        // Advice only: a kernel without transparent huge pages refuses it, and
        // the memory works as before.
        (void)madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
    }
#else
    (void)data;
    (void)bytes;
#endif
}

#if defined(__linux__) // huge_placement_available
void* allocate_huge(size_t bytes)
{
    if (bytes < huge_placement_min_bytes) {
        return ::operator new(bytes);
    }
    // One huge page more than needed, then the ends short of the huge-page
    // boundaries unmapped.
    const size_t size = whole_huge_pages(bytes);
    void* mapped = mmap(nullptr, size + huge_page_bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (mapped == MAP_FAILED) {
        throw std::bad_alloc();
    }
    const uintptr_t at = reinterpret_cast<uintptr_t>(mapped);
    const uintptr_t begin = whole_huge_pages(at);
    if (begin > at) {
        (void)munmap(mapped, begin - at);
    }
    (void)munmap(reinterpret_cast<void*>(begin + size), at + huge_page_bytes - begin); // never empty
    advise_huge_pages(reinterpret_cast<void*>(begin), size);
    return reinterpret_cast<void*>(begin);
}

void free_huge(void* data, size_t bytes) noexcept
{
    if (bytes < huge_placement_min_bytes) {
        ::operator delete(data);
    } else {
        (void)munmap(data, whole_huge_pages(bytes));
    }
}
#else
void* allocate_huge(size_t bytes) { return ::operator new(bytes); }
void free_huge(void* data, size_t) noexcept { ::operator delete(data); }
#endif

} // namespace vkisect::detail
