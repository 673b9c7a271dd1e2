#include "lavapipe_vector_width.hpp"

#include <cstdlib>
#include <string>

namespace vkisect::bench {

std::string use_lavapipe_vector_width(unsigned bits)
{
    const std::string width = std::to_string(bits);
    setenv("LP_NATIVE_VECTOR_WIDTH", width.c_str(), 1);
    if (std::getenv("MESA_SHADER_CACHE_DIR") != nullptr) {
        return "";
    }
    // Mesa's own default base, $XDG_CACHE_HOME or ~/.cache; Mesa adds
    // mesa_shader_cache/ below the directory given.
    std::string base;
    if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0') {
        base = xdg;
    } else if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
        base = std::string(home) + "/.cache";
    } else {
        base = "/tmp";
    }
    const std::string dir = base + "/vkisect-lavapipe-" + width + "-bits";
    setenv("MESA_SHADER_CACHE_DIR", dir.c_str(), 1);
    return dir;
}

} // namespace vkisect::bench
