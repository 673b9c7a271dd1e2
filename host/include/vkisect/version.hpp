// vkisect's version.
#pragma once

#include <string_view>

namespace vkisect {

// The version this library was built as, "MAJOR.MINOR.PATCH" ("0.1.0"): the
// VERSION of CMake's project(vkisect ...), the one version of vkisect, which
// the installed package's version file also checks.
std::string_view version() noexcept;

} // namespace vkisect
