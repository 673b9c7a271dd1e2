#include "mesh_input.hpp"

#include "input_internal.hpp"

#include <cctype>
#include <charconv>
#include <cstdint>

namespace vkisect::tools {
namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::vector<std::string_view> split_blanks(std::string_view s)
{
    std::vector<std::string_view> tokens;
    size_t i = 0;
    while (i < s.size()) {
        while (i < s.size() && is_blank(s[i])) {
            ++i;
        }
        size_t start = i;
        while (i < s.size() && !is_blank(s[i])) {
            ++i;
        }
        if (i > start) {
            tokens.push_back(s.substr(start, i - start));
        }
    }
    return tokens;
}

bool continues(std::string_view line) { return !line.empty() && line.back() == '\\'; }

std::string plural(size_t n, const char* one, const char* many)
{
    return std::to_string(n) + " " + (n == 1 ? one : many);
}

// The whole of `s` as an integer.
bool parse_index(std::string_view s, int64_t& value)
{
    if (s.empty()) {
        return false;
    }
    auto result = std::from_chars(s.data(), s.data() + s.size(), value);
    return result.ec == std::errc() && result.ptr == s.data() + s.size();
}

// `v`, `v/vt`, `v//vn` or `v/vt/vn`: the position index v.
bool parse_reference(std::string_view token, int64_t& v)
{
    size_t slash = token.find('/');
    if (slash == std::string_view::npos) {
        return parse_index(token, v);
    }
    std::string_view rest = token.substr(slash + 1);
    size_t second = rest.find('/');
    int64_t unused = 0;
    if (second == std::string_view::npos) { // v/vt
        return parse_index(token.substr(0, slash), v) && parse_index(rest, unused);
    }
    std::string_view vt = rest.substr(0, second);
    return parse_index(token.substr(0, slash), v) && (vt.empty() || parse_index(vt, unused)) &&
           parse_index(rest.substr(second + 1), unused);
}

struct Vertex {
    float x, y, z;
};

// One face vertex; `index` is 0-based, and not yet checked if `written` > 0.
struct FaceRef {
    int64_t index;
    int64_t written;
    size_t line;
    size_t position; // in its face, from 1
};

} // namespace

std::vector<Triangle3D> parse_obj(std::string_view text, const std::string& path)
{
    auto where = [&](size_t line) { return path + ":" + std::to_string(line) + ": "; };

    std::vector<Vertex> vertices;
    std::vector<FaceRef> refs;
    std::vector<size_t> face_starts; // face i is refs[face_starts[i]] up to the next face's start
    bool any_statement = false;

    size_t line_number = 0;
    size_t pos = 0;
    // The next physical line, without its comment and trailing blanks.
    auto next_line = [&] {
        size_t newline = text.find('\n', pos);
        std::string_view line =
            text.substr(pos, newline == std::string_view::npos ? std::string_view::npos : newline - pos);
        pos = newline == std::string_view::npos ? text.size() : newline + 1;
        ++line_number;
        line = line.substr(0, line.find('#'));
        while (!line.empty() && is_blank(line.back())) {
            line.remove_suffix(1);
        }
        return line;
    };

    std::string joined; // a statement continued over several lines
    while (pos < text.size()) {
        const size_t line = line_number + 1;
        std::string_view statement = next_line();
        if (continues(statement)) {
            joined.assign(statement.substr(0, statement.size() - 1));
            std::string_view more = statement;
            while (continues(more) && pos < text.size()) {
                more = next_line();
                joined.push_back(' ');
                joined.append(continues(more) ? more.substr(0, more.size() - 1) : more);
            }
            statement = joined;
        }
        std::vector<std::string_view> tokens = split_blanks(statement);
        if (tokens.empty()) {
            continue;
        }
        any_statement = true;
        const size_t fields = tokens.size() - 1;
        if (tokens[0] == "v") {
            if (fields != 3 && fields != 4) {
                throw InputError(where(line) + "vertex has " + plural(fields, "coordinate", "coordinates") +
                                 ", expected 3 or 4 (x y z [w])");
            }
            float c[4] = {};
            for (size_t k = 0; k < fields; ++k) {
                detail::Parsed p = detail::parse_float(tokens[k + 1], c[k]);
                if (p == detail::Parsed::not_a_number) {
                    throw InputError(where(line) + "vertex coordinate " + std::to_string(k + 1) + ": '" +
                                     std::string(tokens[k + 1]) + "' is not a number");
                }
                if (p == detail::Parsed::not_finite) {
                    throw InputError(where(line) + "vertex coordinate " + std::to_string(k + 1) + ": '" +
                                     std::string(tokens[k + 1]) + "' is not a finite float (NaN, Inf or out of range)");
                }
            }
            vertices.push_back({c[0], c[1], c[2]});
        } else if (tokens[0] == "f") {
            if (fields < 3) {
                throw InputError(where(line) + "face has " + plural(fields, "vertex", "vertices") +
                                 ", at least 3 are needed");
            }
            face_starts.push_back(refs.size());
            for (size_t k = 1; k <= fields; ++k) {
                int64_t written = 0;
                if (!parse_reference(tokens[k], written)) {
                    throw InputError(where(line) + "face vertex " + std::to_string(k) + ": '" + std::string(tokens[k]) +
                                     "' is not a vertex reference (v, v/vt, v//vn or v/vt/vn, integers)");
                }
                if (written == 0) {
                    throw InputError(where(line) + "face vertex " + std::to_string(k) +
                                     ": vertex index 0 is invalid (OBJ indices start at 1)");
                }
                int64_t index = written - 1;
                if (written < 0) {
                    index = int64_t(vertices.size()) + written;
                    if (index < 0) {
                        throw InputError(where(line) + "face vertex " + std::to_string(k) + " refers to vertex " +
                                         std::to_string(written) + ", but only " +
                                         plural(vertices.size(), "vertex is", "vertices are") +
                                         " defined before this line");
                    }
                }
                refs.push_back({index, written, line, k});
            }
        }
        // Everything else (vt, vn, vp, o, g, s, usemtl, mtllib, l, p, ...) is ignored.
    }

    for (const FaceRef& r : refs) {
        if (r.written > 0 && uint64_t(r.index) >= vertices.size()) {
            throw InputError(where(r.line) + "face vertex " + std::to_string(r.position) + " refers to vertex " +
                             std::to_string(r.written) + ", but the file defines " +
                             plural(vertices.size(), "vertex", "vertices"));
        }
    }
    if (face_starts.empty()) {
        if (!any_statement) {
            return {}; // an empty file: an empty mesh
        }
        throw InputError(path + ": no triangles (the file has " + plural(vertices.size(), "vertex", "vertices") +
                         " and no faces)");
    }

    std::vector<Triangle3D> triangles;
    triangles.reserve(refs.size() - 2 * face_starts.size());
    for (size_t f = 0; f < face_starts.size(); ++f) {
        size_t begin = face_starts[f];
        size_t end = f + 1 < face_starts.size() ? face_starts[f + 1] : refs.size();
        const Vertex& a = vertices[size_t(refs[begin].index)];
        for (size_t i = begin + 1; i + 1 < end; ++i) {
            const Vertex& b = vertices[size_t(refs[i].index)];
            const Vertex& c = vertices[size_t(refs[i + 1].index)];
            triangles.push_back({a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z});
        }
    }
    return triangles;
}

std::vector<Triangle3D> read_obj(const std::string& path)
{
    return parse_obj(detail::read_text_file(path, "an OBJ file"), path);
}

std::vector<Triangle3D> read_triangles(const std::string& path)
{
    bool obj = path.size() >= 4 && path[path.size() - 4] == '.';
    for (size_t i = 1; obj && i < 4; ++i) {
        obj = std::tolower(static_cast<unsigned char>(path[path.size() - 4 + i])) == "obj"[i - 1];
    }
    if (obj) {
        return read_obj(path);
    }
    std::vector<float> v = read_number_rows(path, 9, "x0,y0,z0,x1,y1,z1,x2,y2,z2");
    std::vector<Triangle3D> triangles(v.size() / 9);
    for (size_t i = 0; i < triangles.size(); ++i) {
        const float* r = &v[9 * i];
        triangles[i] = {r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8]};
    }
    return triangles;
}

} // namespace vkisect::tools
