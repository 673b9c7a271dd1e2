// The plain-loop peers: vkisect's common-case arithmetic (the d != 0 path of
// seg2d_intersect, the den != 0 path of segtri_intersect) over structure-of-
// arrays data, rows split over every core with OpenMP, inner loops written so
// that the compiler vectorizes them: every pair test is branch-free (selects
// and `&` of comparisons), and the loops that produce more than a count first
// test a block of pairs into a small per-thread buffer (vectorized), then walk
// that buffer in scalar code. Compiled with -O3 -march=native
// -ffp-contract=off (tools/bench/CMakeLists.txt); the operation order follows
// shaders/common/seg2d.glsl and segtri.glsl term for term, so that, without
// contraction, every value is rounded as vkisect rounds it.
#include "peers.hpp"
#include "peers_parallel.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>

namespace vkisect::bench {
namespace {

using detail::for_each_row;

// Pairs tested per block before the scalar pass over the block's results.
constexpr size_t pairs_per_block = 256;

// n / d with exact 0 and 1 at the ends (seg2d_ratio); d != 0.
inline float ratio(float n, float d)
{
    const float q = n / d;
    return n == 0.0f ? 0.0f : (n == d ? 1.0f : q);
}

// --- 2D ------------------------------------------------------------------------

// A's row, loaded once per row and held in registers across the inner loop.
struct Seg2DRow {
    float x0, y0, rx, ry;
};

// B as restrict-qualified arrays, so that stores into a block buffer cannot alias them.
struct Seg2DColumns {
    const float* __restrict x0;
    const float* __restrict y0;
    const float* __restrict sx;
    const float* __restrict sy;
    size_t size;
};

// seg2d_meets' numerators with d's sign normalised (d >= 0): t = tn / d, u = un / d.
struct Seg2DNumerators {
    float d, tn, un;
};

inline Seg2DNumerators seg2d_numerators(const Seg2DRow& a, const Seg2DColumns& b, size_t j)
{
    const float qpx = b.x0[j] - a.x0;
    const float qpy = b.y0[j] - a.y0;
    const float d = a.rx * b.sy[j] - a.ry * b.sx[j];   // cross(r, s)
    const float tn = qpx * b.sy[j] - qpy * b.sx[j];    // cross(q0 - p0, s)
    const float un = qpx * a.ry - qpy * a.rx;          // cross(q0 - p0, r)
    const float sign = d < 0.0f ? -1.0f : 1.0f;        // exact: a sign flip
    return {d * sign, tn * sign, un * sign};
}

// seg2d_meet_inside for a segment A, with the d == 0 cases counted as no hit.
inline bool seg2d_hits(const Seg2DNumerators& n)
{
    return (n.d != 0.0f) & (n.tn >= 0.0f) & (n.tn <= n.d) & (n.un >= 0.0f) & (n.un <= n.d);
}

Seg2DRow seg2d_row(const Seg2DLoopData& data, size_t i)
{
    return {data.a_x0[i], data.a_y0[i], data.a_rx[i], data.a_ry[i]};
}

Seg2DColumns seg2d_columns(const Seg2DLoopData& data)
{
    return {data.b_x0.data(), data.b_y0.data(), data.b_sx.data(), data.b_sy.data(), data.b_x0.size()};
}

// --- 3D ------------------------------------------------------------------------

struct SegmentRow {
    float p0x, p0y, p0z, p1x, p1y, p1z, dx, dy, dz;
};

struct TriangleColumns {
    const float* __restrict v0x;
    const float* __restrict v0y;
    const float* __restrict v0z;
    const float* __restrict ux;
    const float* __restrict uy;
    const float* __restrict uz;
    const float* __restrict vx;
    const float* __restrict vy;
    const float* __restrict vz;
    const float* __restrict nx;
    const float* __restrict ny;
    const float* __restrict nz;
    const float* __restrict uu;
    const float* __restrict uv;
    const float* __restrict vv;
    const float* __restrict D_abs;
    const float* __restrict D_sign;
    size_t size;
};

SegmentRow segment_row(const SegTriLoopData& data, size_t i)
{
    return {data.p0x[i], data.p0y[i], data.p0z[i], data.p1x[i], data.p1y[i],
            data.p1z[i], data.dx[i],  data.dy[i],  data.dz[i]};
}

TriangleColumns triangle_columns(const SegTriLoopData& data)
{
    return {data.v0x.data(), data.v0y.data(), data.v0z.data(), data.ux.data(),    data.uy.data(),
            data.uz.data(),  data.vx.data(),  data.vy.data(),  data.vz.data(),    data.nx.data(),
            data.ny.data(),  data.nz.data(),  data.uu.data(),  data.uv.data(),    data.vv.data(),
            data.D_abs.data(), data.D_sign.data(), data.v0x.size()};
}

// segtri_intersect's den != 0 path for segment s and triangle j: whether they
// meet (seed step 1, then segtri_locate's closed-triangle test) and, in r,
// the plane parameter (meaningful only where they meet).
inline bool segtri_hits(const SegmentRow& s, const TriangleColumns& t, size_t j, float& r)
{
    const float pvx = t.v0x[j] - s.p0x;
    const float pvy = t.v0y[j] - s.p0y;
    const float pvz = t.v0z[j] - s.p0z;
    const float num_raw = t.nx[j] * pvx + t.ny[j] * pvy + t.nz[j] * pvz; // n.(V0 - P0)
    const float den_raw = t.nx[j] * s.dx + t.ny[j] * s.dy + t.nz[j] * s.dz; // n.(P1 - P0)
    const float den_sign = den_raw < 0.0f ? -1.0f : 1.0f;
    const float num = num_raw * den_sign;
    const float den = den_raw * den_sign;
    const bool crosses_plane = (den != 0.0f) & (num >= 0.0f) & (num <= den);

    r = ratio(num, den != 0.0f ? den : 1.0f);
    const float atx = s.p0x + r * s.dx;
    const float aty = s.p0y + r * s.dy;
    const float atz = s.p0z + r * s.dz;
    const bool at_p0 = num == 0.0f;
    const bool at_p1 = num == den;
    const float px = at_p0 ? s.p0x : (at_p1 ? s.p1x : atx);
    const float py = at_p0 ? s.p0y : (at_p1 ? s.p1y : aty);
    const float pz = at_p0 ? s.p0z : (at_p1 ? s.p1z : atz);

    const float wx = px - t.v0x[j];
    const float wy = py - t.v0y[j];
    const float wz = pz - t.v0z[j];
    const float wu = wx * t.ux[j] + wy * t.uy[j] + wz * t.uz[j];
    const float wv = wx * t.vx[j] + wy * t.vy[j] + wz * t.vz[j];
    const float sn = (t.uv[j] * wv - t.vv[j] * wu) * t.D_sign[j]; // s = sn / |D|
    const float tn = (t.uv[j] * wu - t.uu[j] * wv) * t.D_sign[j]; // t = tn / |D|
    const float stn = sn + tn;
    const bool inside = (sn >= 0.0f) & (tn >= 0.0f) & (stn <= t.D_abs[j]);
    return crosses_plane & inside;
}

} // namespace

Seg2DLoopData prepare_seg2d(std::span<const Segment2D> a, std::span<const Segment2D> b)
{
    Seg2DLoopData data;
    for (const Segment2D& s : a) {
        data.a_x0.push_back(s.x0);
        data.a_y0.push_back(s.y0);
        data.a_rx.push_back(s.x1 - s.x0);
        data.a_ry.push_back(s.y1 - s.y0);
    }
    for (const Segment2D& s : b) {
        data.b_x0.push_back(s.x0);
        data.b_y0.push_back(s.y0);
        data.b_sx.push_back(s.x1 - s.x0);
        data.b_sy.push_back(s.y1 - s.y0);
    }
    return data;
}

uint64_t loop_seg2d_count(const Seg2DLoopData& data, std::vector<uint32_t>& per_a)
{
    per_a.assign(data.a_x0.size(), 0);
    const Seg2DColumns b = seg2d_columns(data);
    for_each_row(per_a.size(), [&](size_t i) {
        const Seg2DRow a = seg2d_row(data, i);
        uint32_t hits = 0;
        for (size_t j = 0; j < b.size; ++j) {
            hits += seg2d_hits(seg2d_numerators(a, b, j)) ? 1u : 0u;
        }
        per_a[i] = hits;
    });
    uint64_t total = 0;
    for (uint32_t n : per_a) {
        total += n;
    }
    return total;
}

void loop_seg2d_hits(const Seg2DLoopData& data, std::vector<LoopHit2D>& out)
{
    // Count, then fill at known offsets (as vkisect's GPU backend does): each
    // row writes its hits in b order into its own range of `out`, so the
    // result is ordered by (a, b) whichever thread ran the row, and nothing
    // is reallocated or copied after the fact.
    std::vector<uint32_t> per_a;
    out.resize(loop_seg2d_count(data, per_a));
    std::vector<size_t> first(per_a.size());
    size_t offset = 0;
    for (size_t i = 0; i < per_a.size(); ++i) {
        first[i] = offset;
        offset += per_a[i];
    }
    const Seg2DColumns b = seg2d_columns(data);
    for_each_row(per_a.size(), [&](size_t i) {
        const Seg2DRow a = seg2d_row(data, i);
        LoopHit2D* next = out.data() + first[i];
        alignas(64) uint8_t hit[pairs_per_block];
        for (size_t begin = 0; begin < b.size; begin += pairs_per_block) {
            const size_t n = std::min(pairs_per_block, b.size - begin);
            for (size_t k = 0; k < n; ++k) {
                hit[k] = seg2d_hits(seg2d_numerators(a, b, begin + k)) ? 1 : 0;
            }
            std::fill(hit + n, hit + pairs_per_block, uint8_t{0});
            // Eight flags at a time; most words are zero at realistic hit rates.
            for (size_t w = 0; w < pairs_per_block; w += 8) {
                uint64_t flags;
                std::memcpy(&flags, hit + w, sizeof flags);
                while (flags != 0) {
                    const size_t j = begin + w + static_cast<size_t>(std::countr_zero(flags)) / 8;
                    flags &= flags - 1; // each flag byte is 0 or 1: clears exactly that flag
                    const Seg2DNumerators m = seg2d_numerators(a, b, j);
                    *next++ = {static_cast<uint32_t>(i), static_cast<uint32_t>(j), ratio(m.tn, m.d), ratio(m.un, m.d)};
                }
            }
        }
    });
}

SegTriLoopData prepare_segtri(std::span<const Segment3D> segments, std::span<const Triangle3D> triangles)
{
    SegTriLoopData data;
    for (const Segment3D& s : segments) {
        data.p0x.push_back(s.x0);
        data.p0y.push_back(s.y0);
        data.p0z.push_back(s.z0);
        data.p1x.push_back(s.x1);
        data.p1y.push_back(s.y1);
        data.p1z.push_back(s.z1);
        data.dx.push_back(s.x1 - s.x0);
        data.dy.push_back(s.y1 - s.y0);
        data.dz.push_back(s.z1 - s.z0);
    }
    for (const Triangle3D& t : triangles) {
        // segtri_frame, term for term.
        const float ux = t.x1 - t.x0, uy = t.y1 - t.y0, uz = t.z1 - t.z0;
        const float vx = t.x2 - t.x0, vy = t.y2 - t.y0, vz = t.z2 - t.z0;
        const float uu = ux * ux + uy * uy + uz * uz;
        const float uv = ux * vx + uy * vy + uz * vz;
        const float vv = vx * vx + vy * vy + vz * vz;
        const float D = uv * uv - uu * vv;
        float nx = uy * vz - uz * vy;
        float ny = uz * vx - ux * vz;
        float nz = ux * vy - uy * vx;
        if ((nx == 0.0f && ny == 0.0f && nz == 0.0f) || D == 0.0f) {
            nx = ny = nz = 0.0f; // degenerate: den == 0 for every segment, so no hit
        }
        data.v0x.push_back(t.x0);
        data.v0y.push_back(t.y0);
        data.v0z.push_back(t.z0);
        data.ux.push_back(ux);
        data.uy.push_back(uy);
        data.uz.push_back(uz);
        data.vx.push_back(vx);
        data.vy.push_back(vy);
        data.vz.push_back(vz);
        data.nx.push_back(nx);
        data.ny.push_back(ny);
        data.nz.push_back(nz);
        data.uu.push_back(uu);
        data.uv.push_back(uv);
        data.vv.push_back(vv);
        data.D_abs.push_back(D < 0.0f ? -D : D);
        data.D_sign.push_back(D < 0.0f ? -1.0f : 1.0f);
    }
    return data;
}

uint64_t loop_segtri_count(const SegTriLoopData& data, std::vector<uint32_t>& per_segment)
{
    per_segment.assign(data.p0x.size(), 0);
    const TriangleColumns t = triangle_columns(data);
    for_each_row(per_segment.size(), [&](size_t i) {
        const SegmentRow s = segment_row(data, i);
        uint32_t hits = 0;
        for (size_t j = 0; j < t.size; ++j) {
            float r;
            hits += segtri_hits(s, t, j, r) ? 1u : 0u;
        }
        per_segment[i] = hits;
    });
    uint64_t total = 0;
    for (uint32_t n : per_segment) {
        total += n;
    }
    return total;
}

void loop_segtri_closest(const SegTriLoopData& data, std::vector<uint32_t>& tri, std::vector<float>& r)
{
    constexpr uint32_t miss = std::numeric_limits<uint32_t>::max();
    tri.assign(data.p0x.size(), miss);
    r.assign(data.p0x.size(), 0.0f);
    const TriangleColumns t = triangle_columns(data);
    for_each_row(tri.size(), [&](size_t i) {
        const SegmentRow s = segment_row(data, i);
        // A hit's r is +0 or positive (ratio() never returns -0), so its bit
        // pattern orders as r does; `miss` is above every finite r's pattern.
        alignas(64) uint32_t key[pairs_per_block];
        uint32_t best_key = miss;
        uint32_t best_tri = miss;
        for (size_t begin = 0; begin < t.size; begin += pairs_per_block) {
            const size_t n = std::min(pairs_per_block, t.size - begin);
            for (size_t k = 0; k < n; ++k) {
                float rk;
                key[k] = segtri_hits(s, t, begin + k, rk) ? std::bit_cast<uint32_t>(rk) : miss;
            }
            // A loop of its own: folded into the one above, the compiler sees
            // a conditional minimum it does not vectorize.
            uint32_t block_min = miss;
            for (size_t k = 0; k < n; ++k) {
                block_min = std::min(block_min, key[k]);
            }
            // Strictly smaller only: ties keep the earlier (smaller) triangle.
            if (block_min < best_key) {
                best_key = block_min;
                best_tri = static_cast<uint32_t>(begin + static_cast<size_t>(std::find(key, key + n, block_min) - key));
            }
        }
        tri[i] = best_tri;
        r[i] = best_tri == miss ? 0.0f : std::bit_cast<float>(best_key);
    });
}

void loop_segtri_any(const SegTriLoopData& data, std::vector<uint8_t>& any)
{
    any.assign(data.p0x.size(), 0);
    const TriangleColumns t = triangle_columns(data);
    for_each_row(any.size(), [&](size_t i) {
        const SegmentRow s = segment_row(data, i);
        // Whole blocks are tested branch-free; the row stops after the first block with a hit.
        for (size_t begin = 0; begin < t.size; begin += pairs_per_block) {
            const size_t end = std::min(t.size, begin + pairs_per_block);
            uint32_t hits = 0;
            for (size_t j = begin; j < end; ++j) {
                float r;
                hits += segtri_hits(s, t, j, r) ? 1u : 0u;
            }
            if (hits != 0) {
                any[i] = 1;
                break;
            }
        }
    });
}

} // namespace vkisect::bench
