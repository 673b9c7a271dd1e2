// Writing an image as PNG (stb_image_write).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace vkisect::view {

// `rgba`: width x height pixels, 4 bytes each, rows top to bottom. Throws
// std::runtime_error "PATH: cannot write PNG" when the file cannot be written.
void write_png(const std::string& path, uint32_t width, uint32_t height, const std::vector<uint8_t>& rgba);

} // namespace vkisect::view
