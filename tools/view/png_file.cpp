#include "png_file.hpp"

#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image_write.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace vkisect::view {

void write_png(const std::string& path, uint32_t width, uint32_t height, const std::vector<uint8_t>& rgba)
{
    if (rgba.size() != size_t(width) * height * 4) {
        throw std::runtime_error(path + ": " + std::to_string(rgba.size()) + " bytes are not a " +
                                 std::to_string(width) + " x " + std::to_string(height) + " RGBA image");
    }
    errno = 0;
    if (stbi_write_png(path.c_str(), int(width), int(height), 4, rgba.data(), int(width * 4)) == 0) {
        throw std::runtime_error(path + ": cannot write PNG" + (errno != 0 ? std::string(": ") + std::strerror(errno) : ""));
    }
}

} // namespace vkisect::view
