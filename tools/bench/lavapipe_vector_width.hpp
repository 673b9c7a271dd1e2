// vkisect-bench --lavapipe-bits: the SIMD width lavapipe (Mesa's llvmpipe)
// compiles shaders for.
#pragma once

#include <string>

namespace vkisect::bench {

// Widths llvmpipe compiles for (LP_NATIVE_VECTOR_WIDTH).
inline constexpr unsigned lavapipe_vector_widths[] = {128, 256, 512};

// Makes lavapipe compile for `bits`-wide vectors: sets LP_NATIVE_VECTOR_WIDTH
// and, unless the caller set MESA_SHADER_CACHE_DIR, points Mesa's disk shader
// cache at a directory for this width alone (below $XDG_CACHE_HOME or
// ~/.cache; with no such directory, the cache is turned off). Mesa 22.3's
// cache does not tell the widths apart: a cache filled at 256 bits hands its
// 256-bit code to a 512-bit device (measured: the same machine code, and the
// same figures). Must run before the process creates its first Vulkan
// instance, since llvmpipe reads the variable once. Returns the cache
// directory used ("" if the caller's MESA_SHADER_CACHE_DIR was kept, a
// phrase if the cache was turned off).
std::string use_lavapipe_vector_width(unsigned bits);

} // namespace vkisect::bench
