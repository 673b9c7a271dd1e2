// Reading triangle meshes: Wavefront OBJ files, or CSV rows of 9 numbers.
//
// OBJ rules:
// - `v x y z [w]`: a vertex, exactly 3 or 4 numbers, each a finite float (w is
//   read and ignored).
// - `f r1 r2 r3 ...`: a face of at least 3 vertex references, each `v`, `v/vt`,
//   `v//vn` or `v/vt/vn` with integer parts; only the position index v is used.
//   Indices start at 1; 0 is invalid. A negative index is relative to the
//   vertices defined before its line (-1: the last of them). A positive index
//   may refer to a vertex defined later in the file: it is checked against the
//   file's total vertex count once the whole file is read.
// - A polygon is fan-triangulated in file order: (r1, r2, r3), (r1, r3, r4), ...
// - Every other statement (vt, vn, vp, o, g, s, usemtl, mtllib, l, p, ...) is
//   ignored, as are blank lines and everything from a '#' to the line's end.
// - Spaces and tabs separate fields; "\r\n" line ends are accepted.
// - A line whose last character (before any comment and trailing blanks) is
//   '\' continues on the next line. A '\' inside a comment continues nothing.
// - A file with no statements at all (empty, or only blank lines and comments)
//   gives an empty mesh. A file with statements but no face is an error,
//   "PATH: no triangles (...)".
// Errors throw InputError whose what() starts "PATH:LINE: " (the line where
// the statement starts).
#pragma once

#include "csv_input.hpp" // InputError

#include <vkisect/segtri.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace vkisect::tools {

// A path ending in ".obj" (any case) is read as OBJ, any other as CSV rows
// x0,y0,z0,x1,y1,z1,x2,y2,z2 (read_number_rows' rules). Throws InputError.
std::vector<Triangle3D> read_triangles(const std::string& path);

// An OBJ file's faces, triangulated. Throws InputError.
std::vector<Triangle3D> read_obj(const std::string& path);
// The same for OBJ text; `path` is used only in messages.
std::vector<Triangle3D> parse_obj(std::string_view text, const std::string& path);

} // namespace vkisect::tools
