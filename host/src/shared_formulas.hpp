// The intersection formulas of shaders/common/*.glsl compiled as C++ with GLM
// (with -ffp-contract=off, the counterpart of `precise`), for the CPU
// reference backends. Internal linkage: each including translation unit gets
// its own inlinable copy.
#pragma once

#include "shared_types.hpp"

#include <glm/glm.hpp>

#include <cmath>

namespace vkisect::shared {
using glm::abs;
using glm::clamp;
using glm::dvec2;
using glm::dvec3;
using glm::floatBitsToInt;
using glm::max;
using glm::min;
using glm::uintBitsToFloat;
using glm::vec2;
using glm::vec3;
using std::floor;
using std::ldexp;
using std::trunc;
namespace {
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#define precise
#include "common/segtri.glsl" // includes seg2d.glsl
#undef precise
#pragma GCC diagnostic pop
} // namespace
} // namespace vkisect::shared
