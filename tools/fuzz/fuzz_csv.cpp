// libFuzzer target: vkisect's CSV reader (tools/common/csv_input.cpp), the
// text entry point that read_number_rows uses after reading the file. An
// input is parsed as rows of 4, 6 or 9 columns (2D segments, 3D segments,
// triangles), chosen by its length (one parse an input is three times
// faster than three, and the mutations change the length). Beyond the sanitizers, it checks what the reader promises: a
// result of whole rows of finite floats, or an InputError naming the file.
#include "csv_input.hpp"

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
        std::fprintf(stderr, "fuzz_csv: %s\n", what);
        std::abort();
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size)
{
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const std::string path = "fuzz.csv";
    const size_t columns = size % 3 == 0 ? 4 : size % 3 == 1 ? 6 : 9;
    try {
        std::vector<float> values = vkisect::tools::parse_number_rows(text, path, columns, "columns");
        check(values.size() % columns == 0, "a partial row");
        for (float v : values) {
            check(std::isfinite(v), "a value that is not finite");
        }
    } catch (const vkisect::tools::InputError& e) {
        check(std::strncmp(e.what(), "fuzz.csv:", 9) == 0, "an error that does not start with the path");
    }
    return 0;
}
