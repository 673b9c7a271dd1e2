// libFuzzer target: vkisect's OBJ reader (tools/common/mesh_input.cpp), the
// text entry point that read_obj uses after reading the file. Beyond the
// sanitizers, it checks what the reader promises: triangles of finite
// coordinates, or an InputError naming the file.
#include "mesh_input.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

namespace {

void check(bool ok, const char* what)
{
    if (!ok) {
        std::fprintf(stderr, "fuzz_obj: %s\n", what);
        std::abort();
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        std::vector<vkisect::Triangle3D> triangles = vkisect::tools::parse_obj(text, "fuzz.obj");
        for (const vkisect::Triangle3D& t : triangles) {
            const float c[9] = {t.x0, t.y0, t.z0, t.x1, t.y1, t.z1, t.x2, t.y2, t.z2};
            for (float v : c) {
                check(std::isfinite(v), "a coordinate that is not finite");
            }
        }
    } catch (const vkisect::tools::InputError& e) {
        check(std::strncmp(e.what(), "fuzz.obj:", 9) == 0, "an error that does not start with the path");
    }
    return 0;
}
