// Backend-independent parts of the 2D queries.
#include "shared_types.hpp"

#include <vkisect/error.hpp>

#include <cmath>
#include <string>

namespace vkisect {

std::string_view to_string(Kind2D kind)
{
    switch (kind) {
    case Kind2D::disjoint: return "disjoint";
    case Kind2D::parallel: return "parallel";
    case Kind2D::collinear: return "collinear";
    case Kind2D::cross: return "cross";
    case Kind2D::touch: return "touch";
    case Kind2D::overlap: return "overlap";
    }
    return "unknown";
}

Seg2DQuery Seg2DQuery::between(std::span<const Segment2D> a, std::span<const Segment2D> b, bool a_rays)
{
    return Seg2DQuery{a, b, false, a_rays};
}

Seg2DQuery Seg2DQuery::within(std::span<const Segment2D> a, bool a_rays)
{
    return Seg2DQuery{a, {}, true, a_rays};
}

uint64_t Seg2DQuery::pair_count() const
{
    uint64_t n = a.size();
    return self ? (n == 0 ? 0 : n * (n - 1) / 2) : n * static_cast<uint64_t>(b.size());
}

namespace detail {
namespace {

void validate_set(std::span<const Segment2D> set, const char* set_name)
{
    if (set.size() > UINT32_MAX) {
        throw Error(ErrorCode::invalid_input, std::string(set_name) + " has " + std::to_string(set.size()) +
                                                  " segments; at most 4294967295 are supported");
    }
    static constexpr const char* fields[] = {"x0", "y0", "x1", "y1"};
    for (size_t i = 0; i < set.size(); ++i) {
        const float values[] = {set[i].x0, set[i].y0, set[i].x1, set[i].y1};
        for (int f = 0; f < 4; ++f) {
            if (!std::isfinite(values[f])) {
                throw Error(ErrorCode::invalid_input, std::string(set_name) + "[" + std::to_string(i) + "]." +
                                                          fields[f] + " is " + (std::isnan(values[f]) ? "NaN" : "infinite"));
            }
        }
    }
}

} // namespace

void validate(const Seg2DQuery& query)
{
    validate_set(query.a, "A");
    if (query.self && !query.b.empty()) {
        throw Error(ErrorCode::invalid_input, "a within() query takes no B set");
    }
    validate_set(query.b, "B");
}

} // namespace detail
} // namespace vkisect
