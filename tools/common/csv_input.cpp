#include "csv_input.hpp"

#include "input_internal.hpp"

#include <fast_float/fast_float.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace vkisect::tools {

using detail::parse_float;
using detail::Parsed;

namespace {

std::string_view trim(std::string_view s)
{
    size_t b = 0;
    size_t e = s.size();
    while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) {
        ++b;
    }
    while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) {
        --e;
    }
    return s.substr(b, e - b);
}

std::vector<std::string_view> split_fields(std::string_view line)
{
    std::vector<std::string_view> fields;
    size_t start = 0;
    for (;;) {
        size_t comma = line.find(',', start);
        fields.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
        if (comma == std::string_view::npos) {
            break;
        }
        start = comma + 1;
    }
    return fields;
}

} // namespace

namespace detail {

Parsed parse_float(std::string_view field, float& value)
{
    if (field.empty()) {
        return Parsed::not_a_number;
    }
    const char* begin = field.data();
    const char* end = field.data() + field.size();
    if (*begin == '+') { // accepted by strtod; fast_float refuses it
        ++begin;
    }
    auto result = fast_float::from_chars(begin, end, value);
    if (result.ptr != end || begin == end) {
        return Parsed::not_a_number;
    }
    if (result.ec == std::errc::result_out_of_range || !std::isfinite(value)) {
        return Parsed::not_finite;
    }
    if (result.ec != std::errc()) {
        return Parsed::not_a_number;
    }
    return Parsed::number;
}

std::string read_text_file(const std::string& path, std::string_view expected)
{
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) {
        throw InputError(path + ": is a directory, not " + std::string(expected));
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        throw InputError(path + ": cannot open: " + std::strerror(errno));
    }
    std::ostringstream buffer;
    buffer << in.rdbuf();
    if (in.bad()) {
        throw InputError(path + ": read failed: " + std::strerror(errno));
    }
    return std::move(buffer).str();
}

} // namespace detail

std::vector<float> parse_number_rows(std::string_view text, const std::string& path, size_t columns,
                                     std::string_view column_names)
{
    std::vector<float> values;
    bool first_data_line = true;
    size_t line_number = 0;
    size_t pos = 0;
    while (pos < text.size()) {
        size_t newline = text.find('\n', pos);
        std::string_view line = text.substr(pos, newline == std::string_view::npos ? std::string_view::npos : newline - pos);
        pos = newline == std::string_view::npos ? text.size() : newline + 1;
        ++line_number;
        line = trim(line);
        if (line.empty() || line.front() == '#') {
            continue;
        }
        std::vector<std::string_view> fields = split_fields(line);
        std::string where = path + ":" + std::to_string(line_number) + ": ";
        if (first_data_line) {
            first_data_line = false;
            bool any_number = false;
            for (std::string_view f : fields) {
                float unused = 0.0f;
                any_number = any_number || parse_float(f, unused) != Parsed::not_a_number;
            }
            if (!any_number) {
                continue; // header
            }
        }
        if (fields.size() != columns) {
            throw InputError(where + "expected " + std::to_string(columns) + " columns (" + std::string(column_names) +
                             "), found " + std::to_string(fields.size()));
        }
        for (size_t c = 0; c < columns; ++c) {
            float v = 0.0f;
            Parsed p = parse_float(fields[c], v);
            if (p == Parsed::not_a_number) {
                throw InputError(where + "column " + std::to_string(c + 1) + ": '" + std::string(fields[c]) +
                                 "' is not a number");
            }
            if (p == Parsed::not_finite) {
                throw InputError(where + "column " + std::to_string(c + 1) + ": '" + std::string(fields[c]) +
                                 "' is not a finite float (NaN, Inf or out of range)");
            }
            values.push_back(v);
        }
    }
    return values;
}

std::vector<float> read_number_rows(const std::string& path, size_t columns, std::string_view column_names)
{
    return parse_number_rows(detail::read_text_file(path, "a CSV file"), path, columns, column_names);
}

std::vector<Segment2D> read_segments2d(const std::string& path)
{
    std::vector<float> v = read_number_rows(path, 4, "x0,y0,x1,y1");
    std::vector<Segment2D> segments(v.size() / 4);
    for (size_t i = 0; i < segments.size(); ++i) {
        segments[i] = {v[4 * i], v[4 * i + 1], v[4 * i + 2], v[4 * i + 3]};
    }
    return segments;
}

std::vector<Segment3D> read_segments3d(const std::string& path)
{
    std::vector<float> v = read_number_rows(path, 6, "x0,y0,z0,x1,y1,z1");
    std::vector<Segment3D> segments(v.size() / 6);
    for (size_t i = 0; i < segments.size(); ++i) {
        const float* r = &v[6 * i];
        segments[i] = {r[0], r[1], r[2], r[3], r[4], r[5]};
    }
    return segments;
}

} // namespace vkisect::tools
