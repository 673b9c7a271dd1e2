// vkisect: options every query takes (2D and 3D, GPU and CPU backends).
#pragma once

#include <cstdint>
#include <functional>

namespace vkisect {

// Called from the calling thread while a query runs: pairs tested so far, of total.
using ProgressFn = std::function<void(uint64_t done, uint64_t total)>;

struct QueryOptions {
    ProgressFn progress;
    // GPU tiling limits; 0 = derived from the device. Tests lower them to
    // exercise multi-tile paths on small inputs. The CPU backends ignore them.
    uint64_t max_pairs_per_dispatch = 0;
    uint64_t max_binding_bytes = 0;
};

} // namespace vkisect
