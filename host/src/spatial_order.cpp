#include "spatial_order.hpp"
#include "huge_pages.hpp"
#include "parallel_rows.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace vkisect::detail {
namespace {

// Spreads the 10 low bits of v to every third bit (bit k to bit 3 k).
uint32_t spread_by_3(uint32_t v)
{
    v = (v * 0x00010001u) & 0xFF0000FFu;
    v = (v * 0x00000101u) & 0x0F00F00Fu;
    v = (v * 0x00000011u) & 0xC30C30C3u;
    v = (v * 0x00000005u) & 0x49249249u;
    return v;
}

// Spreads the 15 low bits of v to every other bit (bit k to bit 2 k).
uint32_t spread_by_2(uint32_t v)
{
    v &= 0x7fffu;
    v = (v | (v << 8)) & 0x00ff00ffu;
    v = (v | (v << 4)) & 0x0f0f0f0fu;
    v = (v | (v << 2)) & 0x33333333u;
    v = (v | (v << 1)) & 0x55555555u;
    return v;
}

// x in [0, top] (NaN and below 0: 0).
uint32_t quantized(double x, double top)
{
    return x > 0.0 ? static_cast<uint32_t>(std::min(x, top)) : 0u;
}

// The Morton code's bits: 8 per axis in 3D (cells of 1/256 of the points'
// extent, finer than the spacing of 1M segments), sorted in two passes of
// 12 bits. (30 bits in three passes of 10 sorted the sphere workload's 1M
// segments in 14 to 17 ms, with no faster queries.)
constexpr int morton_code_bits = 24;

// morton_order of point_of(i) for i in [0, n).
template <class PointOf> HugeArray<uint32_t> morton_order_of(size_t n, PointOf&& point_of, unsigned threads)
{
    const unsigned parts = parallel_parts(n, threads);
    // In double: finite floats may span more than FLT_MAX. (The minimum and
    // maximum are the same whatever the parts.)
    std::vector<glm::dvec3> part_lo(parts, glm::dvec3(std::numeric_limits<double>::max()));
    std::vector<glm::dvec3> part_hi(parts, glm::dvec3(-std::numeric_limits<double>::max()));
    for_each_part(n, parts, [&](unsigned part, size_t begin, size_t end) {
        glm::dvec3 lo = part_lo[part];
        glm::dvec3 hi = part_hi[part];
        for (size_t i = begin; i < end; ++i) {
            const glm::dvec3 p(point_of(i));
            lo = glm::min(lo, p); // glm's min keeps lo where p is NaN
            hi = glm::max(hi, p);
        }
        part_lo[part] = lo;
        part_hi[part] = hi;
    });
    glm::dvec3 lo(std::numeric_limits<double>::max());
    glm::dvec3 hi(-std::numeric_limits<double>::max());
    for (unsigned part = 0; part < parts; ++part) {
        lo = glm::min(lo, part_lo[part]);
        hi = glm::max(hi, part_hi[part]);
    }
    // The axes along which the points differ share morton_code_bits:
    // 8 each in 3D, 12 each in a plane (a 2D set's z = 0), 24 on a line.
    int axes[3];
    int active = 0;
    for (int axis = 0; axis < 3; ++axis) {
        const double extent = hi[axis] - lo[axis];
        if (extent > 0.0 && extent < std::numeric_limits<double>::infinity()) {
            axes[active++] = axis;
        }
    }
    const int bits = active == 0 ? 0 : morton_code_bits / active;
    const double cells = std::ldexp(1.0, bits);
    glm::dvec3 scale(0.0);
    for (int k = 0; k < active; ++k) {
        scale[axes[k]] = cells / (hi[axes[k]] - lo[axes[k]]);
    }
    auto code_of = [&](const glm::vec3& p) -> uint32_t {
        const glm::dvec3 q = (glm::dvec3(p) - lo) * scale;
        uint32_t c[3] = {0, 0, 0};
        for (int k = 0; k < active; ++k) {
            c[k] = quantized(q[axes[k]], cells - 1.0);
        }
        switch (active) {
        case 3: return spread_by_3(c[0]) << 2 | spread_by_3(c[1]) << 1 | spread_by_3(c[2]);
        case 2: return spread_by_2(c[0]) << 1 | spread_by_2(c[1]);
        default: return c[0];
        }
    };
    // (code << 32 | index), sorted by the code's two 12-bit digits, least
    // significant first: each pass is stable (each part's keys go after the
    // earlier parts' in their bucket), so equal codes keep index order.
    HugeArray<uint64_t> keys = huge_vector<uint64_t>(n), sorted = huge_vector<uint64_t>(n);
    for_each_part(n, parts, [&](unsigned, size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            keys[i] = uint64_t(code_of(point_of(i))) << 32 | i;
        }
    });
    constexpr int digit_bits = morton_code_bits / 2;
    constexpr size_t buckets = size_t(1) << digit_bits;
    std::vector<std::array<size_t, buckets>> first(parts);
    for (int shift = 32; shift < 32 + morton_code_bits; shift += digit_bits) {
        for_each_part(n, parts, [&](unsigned part, size_t begin, size_t end) {
            first[part].fill(0);
            for (size_t i = begin; i < end; ++i) {
                ++first[part][(keys[i] >> shift) & (buckets - 1)];
            }
        });
        size_t sum = 0;
        for (size_t b = 0; b < buckets; ++b) {
            for (unsigned part = 0; part < parts; ++part) {
                const size_t count = first[part][b];
                first[part][b] = sum;
                sum += count;
            }
        }
        for_each_part(n, parts, [&](unsigned part, size_t begin, size_t end) {
            for (size_t i = begin; i < end; ++i) {
                sorted[first[part][(keys[i] >> shift) & (buckets - 1)]++] = keys[i];
            }
        });
        keys.swap(sorted);
    }
    HugeArray<uint32_t> order = huge_vector<uint32_t>(n);
    for_each_part(n, parts, [&](unsigned, size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            order[i] = static_cast<uint32_t>(keys[i]);
        }
    });
    return order;
}

} // namespace

HugeArray<uint32_t> morton_order(std::span<const glm::vec3> points, unsigned threads)
{
    return morton_order_of(
        points.size(), [&](size_t i) { return points[i]; }, threads);
}

HugeArray<uint32_t> spatial_order(std::span<const Segment3D> elements, bool rays, unsigned threads)
{
    return morton_order_of(
        elements.size(),
        [&](size_t i) {
            const Segment3D& s = elements[i];
            const glm::vec3 p0(s.x0, s.y0, s.z0);
            // Halves first: p0 + p1 may overflow where the midpoint does not.
            return rays ? p0 : 0.5f * p0 + 0.5f * glm::vec3(s.x1, s.y1, s.z1);
        },
        threads);
}

HugeArray<uint32_t> spatial_order(std::span<const Segment2D> elements, bool rays, unsigned threads)
{
    return morton_order_of(
        elements.size(),
        [&](size_t i) {
            const Segment2D& s = elements[i];
            const glm::vec2 p0(s.x0, s.y0);
            return glm::vec3(rays ? p0 : 0.5f * p0 + 0.5f * glm::vec2(s.x1, s.y1), 0.0f);
        },
        threads);
}

} // namespace vkisect::detail
