// Reading vkisect's CSV inputs: rows of numbers separated by commas.
//
// Rules: blank lines and lines whose first non-blank character is '#' are
// skipped; the first remaining line is a header (skipped) if none of its
// fields is a number; every other line must have exactly `columns` fields,
// each a finite number that fits a float. "\r\n" line ends are accepted.
#pragma once

#include <vkisect/seg2d.hpp>
#include <vkisect/segtri.hpp>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace vkisect::tools {

// A bad input file; what() names the file and line: "a.csv:7: ...".
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Data rows of `columns` floats each, flattened row-major. `column_names`
// describes a row in messages ("x0,y0,x1,y1"). Throws InputError.
std::vector<float> read_number_rows(const std::string& path, size_t columns, std::string_view column_names);
std::vector<float> parse_number_rows(std::string_view text, const std::string& path, size_t columns,
                                     std::string_view column_names);

// Rows x0,y0,x1,y1.
std::vector<Segment2D> read_segments2d(const std::string& path);

// Rows x0,y0,z0,x1,y1,z1.
std::vector<Segment3D> read_segments3d(const std::string& path);

} // namespace vkisect::tools
