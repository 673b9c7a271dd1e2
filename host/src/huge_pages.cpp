#include "huge_pages.hpp"

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include <cstdint>

namespace vkisect::detail {

void advise_huge_pages(void* data, size_t bytes)
{
#if defined(MADV_HUGEPAGE)
    constexpr uintptr_t huge_page = uintptr_t(2) << 20;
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

} // namespace vkisect::detail
