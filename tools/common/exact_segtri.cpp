#include "exact_segtri.hpp"
#include "exact_segtri_classifier.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace vkisect::tools {
namespace {

__extension__ typedef __int128 i128; // GCC and Clang; -Wpedantic otherwise objects

using Classifier = detail::ExactSegTriClassifier<i128, struct IntegerReach>;
using V3 = Classifier::V3;

// A ray meets a bounded set within the coordinate box only for r <= 2 * limit
// (its largest direction component is at least 1), so it can be replaced by
// a segment of that reach where only meeting matters.
struct IntegerReach {
    static i128 ray_reach(V3, V3, V3, V3, V3) { return 2 * 16384 + 1; }
};

i128 integer(float v)
{
    if (!(std::fabs(v) <= exact_coordinate_limit) || v != std::trunc(v)) {
        throw std::invalid_argument("exact_segtri: coordinate " + std::to_string(v) +
                                    " is not an integer of magnitude <= 16384");
    }
    return static_cast<i128>(static_cast<int64_t>(v));
}

V3 point(float x, float y, float z) { return {integer(x), integer(y), integer(z)}; }

} // namespace

ExactSegTri exact_segtri(const Segment3D& segment, const Triangle3D& triangle, bool ray)
{
    V3 p0 = point(segment.x0, segment.y0, segment.z0);
    V3 p1 = point(segment.x1, segment.y1, segment.z1);
    V3 v0 = point(triangle.x0, triangle.y0, triangle.z0);
    V3 v1 = point(triangle.x1, triangle.y1, triangle.z1);
    V3 v2 = point(triangle.x2, triangle.y2, triangle.z2);
    return Classifier::classify(p0, p1, v0, v1, v2, ray);
}

} // namespace vkisect::tools
