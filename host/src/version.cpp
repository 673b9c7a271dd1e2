#include <vkisect/version.hpp>

// VKISECT_VERSION: CMake's PROJECT_VERSION as a string literal (host/CMakeLists.txt).
#ifndef VKISECT_VERSION
#error "VKISECT_VERSION must be defined by the build"
#endif

namespace vkisect {

std::string_view version() noexcept { return VKISECT_VERSION; }

} // namespace vkisect
