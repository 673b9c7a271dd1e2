#include "lavapipe_vector_width.hpp"

#include <pwd.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

namespace vkisect::bench {
namespace {

// Mesa's own default base for its cache: $XDG_CACHE_HOME, else the home
// directory's .cache ($HOME, else the password database). Empty if none.
std::string cache_base()
{
    if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0') {
        return xdg;
    }
    if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
        return std::string(home) + "/.cache";
    }
    if (const passwd* entry = getpwuid(getuid()); entry != nullptr && entry->pw_dir != nullptr && *entry->pw_dir != '\0') {
        return std::string(entry->pw_dir) + "/.cache";
    }
    return "";
}

} // namespace

std::string use_lavapipe_vector_width(unsigned bits)
{
    const std::string width = std::to_string(bits);
    setenv("LP_NATIVE_VECTOR_WIDTH", width.c_str(), 1);
    if (std::getenv("MESA_SHADER_CACHE_DIR") != nullptr) {
        return "";
    }
    const std::string base = cache_base();
    if (base.empty()) {
        // No directory of the user's to keep a cache in: no cache at all,
        // rather than one shared with other widths (or other users).
        setenv("MESA_SHADER_CACHE_DISABLE", "true", 1);
        return "off (no cache directory)";
    }
    // Mesa adds mesa_shader_cache/ below the directory given, creating only
    // that last level: create the rest.
    const std::string dir = base + "/vkisect-lavapipe-" + width + "-bits";
    std::error_code ignored;
    std::filesystem::create_directories(dir, ignored);
    setenv("MESA_SHADER_CACHE_DIR", dir.c_str(), 1);
    return dir;
}

} // namespace vkisect::bench
