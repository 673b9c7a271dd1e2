// --latency: what the first query of a fresh Context costs, with Mesa's disk
// shader cache off and on.
//
// Mesa 22.3 reads MESA_SHADER_CACHE_DISABLE (MESA_GLSL_CACHE_DISABLE is its
// deprecated alias, and says so) when a driver creates its disk cache;
// llvmpipe, which lavapipe runs on, does that when its screen is first
// initialized for a context, i.e. in vkCreateDevice, not at physical-device
// enumeration (on Mesa 22.3.6, setting it between vkEnumeratePhysicalDevices
// and vkCreateDevice still turns the cache off). A new Context creates its own
// instance and device, so setting the variable just before creating it takes
// effect. Other drivers ignore the variable.
#pragma once

#include <vkisect/context.hpp>

#include <string>
#include <vector>

namespace vkisect::bench {

// The latencies of one kernel on a tiny scene (64 x 64), in seconds.
struct FirstQueryLatency {
    std::string kernel;
    double first_cache_off = 0; // first query of a Context created with MESA_SHADER_CACHE_DISABLE=true
    double first_cache_on = 0;  // first query of a Context created after another one filled the disk cache
    double later = 0;           // the second query of the cache-off Context
};

// Measures seg2d_count, segtri_count and segtri_closest, in this process:
// sets MESA_SHADER_CACHE_DISABLE=true, creates a Context and times a first
// and a second query of each kernel; then unsets it, creates a Context that
// runs them all (filling the cache), and another whose first and second
// queries are timed. The variable's previous value is restored. Throws vkisect::Error
// when a query fails.
std::vector<FirstQueryLatency> measure_first_query_latency(const ContextOptions& options);

} // namespace vkisect::bench
