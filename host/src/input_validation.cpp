// Input checks shared by every backend: finite coordinates, 32-bit indices.
#include "shared_types.hpp"

#include <vkisect/error.hpp>

#include <cmath>
#include <string>

namespace vkisect::detail {
namespace {

// A set of `elements` records of fields.size() floats each, tightly packed.
void validate_set(const float* values, size_t elements, std::span<const char* const> fields, const char* set_name,
                  const char* element_name)
{
    if (elements > UINT32_MAX) {
        throw Error(ErrorCode::invalid_input, std::string(set_name) + " has " + std::to_string(elements) + " " +
                                                  element_name + "; at most 4294967295 are supported");
    }
    const size_t n = fields.size();
    for (size_t i = 0; i < elements; ++i) {
        for (size_t f = 0; f < n; ++f) {
            float v = values[i * n + f];
            if (!std::isfinite(v)) {
                throw Error(ErrorCode::invalid_input, std::string(set_name) + "[" + std::to_string(i) + "]." +
                                                          fields[f] + " is " + (std::isnan(v) ? "NaN" : "infinite"));
            }
        }
    }
}

constexpr const char* segment2d_fields[] = {"x0", "y0", "x1", "y1"};
constexpr const char* segment3d_fields[] = {"x0", "y0", "z0", "x1", "y1", "z1"};
constexpr const char* triangle_fields[] = {"x0", "y0", "z0", "x1", "y1", "z1", "x2", "y2", "z2"};
static_assert(sizeof(Segment2D) == sizeof(segment2d_fields) / sizeof(char*) * sizeof(float));
static_assert(sizeof(Segment3D) == sizeof(segment3d_fields) / sizeof(char*) * sizeof(float));
static_assert(sizeof(Triangle3D) == sizeof(triangle_fields) / sizeof(char*) * sizeof(float));

} // namespace

// The coordinates of a set as floats. Not &data()->x0: data() is null for an
// empty span, and member access through null is undefined (UBSan reports it);
// the structs are standard-layout, so a pointer to one is a pointer to its
// first float.
template <class T>
const float* floats_of(std::span<const T> set)
{
    return reinterpret_cast<const float*>(set.data());
}

void validate(const Seg2DQuery& query)
{
    validate_set(floats_of(query.a), query.a.size(), segment2d_fields, "A", "segments");
    if (query.self && !query.b.empty()) {
        throw Error(ErrorCode::invalid_input, "a within() query takes no B set");
    }
    validate_set(floats_of(query.b), query.b.size(), segment2d_fields, "B", "segments");
}

void validate(const SegTriQuery& query)
{
    validate_set(floats_of(query.segments), query.segments.size(), segment3d_fields, "segments", "segments");
    validate_set(floats_of(query.triangles), query.triangles.size(), triangle_fields, "triangles", "triangles");
}

} // namespace vkisect::detail
