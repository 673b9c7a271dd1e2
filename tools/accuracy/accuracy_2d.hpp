// vkisect-accuracy --2d (accuracy_2d.cpp).
#pragma once

#include <vkisect/vkisect.hpp>

#include <cstdint>

namespace vkisect::tools::accuracy {

// Prints the table of the 2D kinds of both precisions against CGAL's exact
// kernel, on `context`'s GPU backend (if not null) and the CPU backend (if
// `cpu`); returns 1 if exact precision got any pair wrong, else 0.
int run_2d(Context* context, bool cpu, uint64_t seed);

} // namespace vkisect::tools::accuracy
