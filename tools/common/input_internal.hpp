// Internal to vkisect_tools_common: the one float parser and the one file
// reader that the CSV and OBJ readers share. Not part of the readers' API.
#pragma once

#include <string>
#include <string_view>

namespace vkisect::tools::detail {

enum class Parsed { number, not_a_number, not_finite };

// The whole of `field` as a float, rounded to nearest (fast_float). A leading
// '+' is accepted. not_finite: NaN, Inf, or a value outside float's range.
Parsed parse_float(std::string_view field, float& value);

// The file's bytes. Throws InputError "PATH: cannot open: REASON", "PATH: read
// failed: REASON", or "PATH: is a directory, not " + `expected` (e.g. "a CSV file").
std::string read_text_file(const std::string& path, std::string_view expected);

} // namespace vkisect::tools::detail
