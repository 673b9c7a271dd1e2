// The BVH traversal of shaders/common/bvh_traverse.glsl compiled as C++,
// with the per-mode visits of shaders/segtri_bvh.comp and
// shaders/seg2d_bvh.comp: the CPU scene's and the CPU 2D broad phase's
// queries, and the host's completion of elements the device left
// BVH_UNFINISHED.
#pragma once

#include "bvh_build.hpp"
#include "bvh_wide.hpp"
#include "shared_formulas.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

namespace vkisect::detail {

// A BVH in memory (host vectors, or a mapped device buffer). With `wide`
// or `wide_avx2` (the CPU scene: bvh_wide.hpp's collapse of `nodes`, at
// most one of them), the queries below traverse that wide tree (the 8-wide
// one with AVX2 instructions, which the CPU must have: cpu_has_avx2);
// without either (the GPU scene's completion of segments the device left
// unfinished) the binary one. Only a built tree is collapsed: the wide
// traversal has no inverted root (a GPU scene made for recording, before
// its build runs) to stand for an empty tree.
struct BvhView {
    const shared::BvhNode* nodes = nullptr;
    const Triangle3D* triangles = nullptr; // slot order
    const uint32_t* triangle_index = nullptr;
    uint32_t node_count = 0;
    const WideBvhNode<wide_bvh_narrow>* wide = nullptr;
    const WideBvhNode<wide_bvh_avx2>* wide_avx2 = nullptr;
};

namespace bvh_cpu {

// The GLSL names (types, constants, glm's min, max, abs) as the shared
// files see them.
using namespace shared;

// One traversal: Visitor provides visit(slot) -> stop, and end().
template <class Visitor>
struct Walk {
    const shared::BvhNode* nodes;
    Visitor& visitor;
    shared::BvhNode bvh_node(uint i) const { return nodes[i]; }
    bool bvh_visit(uint slot) { return visitor.visit(slot); }
    float bvh_end() const { return visitor.end(); }
    // The overlap walk's subtrees: all of them, unless the visitor has
    // child_wanted(node).
    bool bvh_child_wanted(uint node) const
    {
        if constexpr (requires { visitor.child_wanted(node); }) {
            return visitor.child_wanted(node);
        } else {
            return true;
        }
    }
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#define BVH_OVERLAP_CHILD_WANTED
#define BVH_UNROLL
#undef VKISECT_BVH_TRAVERSE_GLSL
#include "common/bvh_traverse.glsl"
#undef VKISECT_BVH_OVERLAP_GLSL
#include "common/bvh_overlap.glsl"
#undef BVH_UNROLL
#undef BVH_OVERLAP_CHILD_WANTED
#pragma GCC diagnostic pop
};

// The segment's pair with one slot, as segtri_bvh.comp computes it.
struct SegmentVisit {
    const BvhView& bvh;
    vec3 p0, p1;
    vec3 d; // p1 - p0, as segtri_intersect rounds it
    bool ray;
    bool exact; // exact precision (query_options.hpp)
    uint32_t seg;

    // segtri_intersect_hit, never inlined: the AVX2 traversal's flatten
    // (wide_traverse_avx2) inlines the first pass of closest, any and
    // count, and leaves this to the baseline build (its exact stage alone is
    // most of the code; those modes call it only for a pair the first pass
    // leaves open, hits for every candidate).
    [[gnu::noinline]] static shared::SegTriRecord full_test(vec3 p0, vec3 p1, vec3 v0, vec3 v1, vec3 v2, bool ray,
                                                            bool exact)
    {
        return shared::segtri_intersect_hit(p0, p1, v0, v1, v2, ray, exact);
    }

    // The triangle in `slot`.
    struct Vertices {
        vec3 v0, v1, v2;
    };
    Vertices vertices(uint slot) const
    {
        const Triangle3D& t = bvh.triangles[slot];
        return Vertices{vec3(t.x0, t.y0, t.z0), vec3(t.x1, t.y1, t.z1), vec3(t.x2, t.y2, t.z2)};
    }
    // A record of the pair, named as the query's (seg, and the slot's
    // triangle index).
    shared::SegTriRecord named(shared::SegTriRecord h, uint slot) const
    {
        h.seg = seg;
        h.tri = bvh.triangle_index[slot];
        return h;
    }

    // The pair's record.
    shared::SegTriRecord test(uint slot) const
    {
        const Vertices t = vertices(slot);
        return named(full_test(p0, p1, t.v0, t.v1, t.v2, ray, exact), slot);
    }
    // Whether the pair hits, and its r, as the kernel's hits_slot decides:
    // the branch-free first pass where it decides, segtri_intersect where it
    // does not (their kinds and r agree, segtri.glsl). `filtered`: exact
    // precision's first pass proved the hit (filtered_record gives its
    // record).
    bool hits(uint slot, float& r, bool& filtered) const
    {
        const Vertices t = vertices(slot);
        const shared::SegTriFiltered q =
            shared::segtri_first_pass(shared::segtri_frame(t.v0, t.v1, t.v2), t.v0, p0, p1, d, ray, exact);
        filtered = exact && q.hit;
        if (!q.undecided) {
            r = q.r;
            return q.hit;
        }
        const shared::SegTriRecord h = full_test(p0, p1, t.v0, t.v1, t.v2, ray, exact);
        r = h.r;
        return shared::segtri_is_hit(h.kind);
    }
    bool hits(uint slot, float& r) const
    {
        bool filtered;
        return hits(slot, r, filtered);
    }
    // test(slot) for a hit that hits() found `filtered`, at its r: the same
    // record (segtri_filtered_hit), for a fraction of the cost.
    shared::SegTriRecord filtered_record(uint slot, float r) const
    {
        const Vertices t = vertices(slot);
        return named(shared::segtri_filtered_hit(p0, d, t.v0, t.v1, t.v2, shared::segtri_frame(t.v0, t.v1, t.v2), r),
                     slot);
    }
};

inline SegmentVisit segment_visit(const BvhView& bvh, const Segment3D& s, bool ray, bool exact, uint32_t seg)
{
    const vec3 p0(s.x0, s.y0, s.z0);
    const vec3 p1(s.x1, s.y1, s.z1);
    return SegmentVisit{bvh, p0, p1, p1 - p0, ray, exact, seg};
}

// bvh_traverse.glsl's box test on a wide node's boxes at once (GCC's
// vector extensions: SSE on x86-64, NEON on AArch64, AVX2 in the 8-wide
// traversal), lane for lane the same operations in the same order, so that
// each lane decides as the scalar test would on its box.
template <uint32_t Width> struct Lanes;
template <> struct Lanes<wide_bvh_narrow> {
    using Float = float __attribute__((vector_size(16)));
    using Mask = int32_t __attribute__((vector_size(16)));
};
// (Used only inside the AVX2 traversal, wide_traverse_avx2, and passed by
// reference: their ABI without AVX does not arise.)
template <> struct Lanes<wide_bvh_avx2> {
    using Float = float __attribute__((vector_size(32)));
    using Mask = int32_t __attribute__((vector_size(32)));
};

// The segment's part of the test, computed once per traversal.
struct WideSegment {
    vec3 p0, d, inv;
    bool tiny[3]; // |d| below 2^-126: bvh_axis_interval's in-slab case
    float pad;
};

template <class Float, class Mask>
[[gnu::always_inline]] inline void wide_axis_interval(const Float& lo, const Float& hi, float p, float d, float inv,
                                                      bool tiny, Float& near, Float& far)
{
    const Float everything_lo = Float{} - BVH_FAR;
    const Float everything_hi = Float{} + BVH_FAR;
    if (tiny) {
        const Mask above = d > 0.0f ? Mask{} - 1 : (lo <= p);
        const Mask below = d < 0.0f ? Mask{} - 1 : (p <= hi);
        const Mask in_slab = above & below;
        near = in_slab ? everything_lo : everything_hi;
        far = in_slab ? everything_hi : everything_lo;
        return;
    }
    const Float t0 = (lo - p) * inv;
    const Float t1 = (hi - p) * inv;
    near = t1 < t0 ? t1 : t0; // glm::min(t0, t1)
    far = t0 < t1 ? t1 : t0;  // glm::max(t0, t1)
}

// Each child's entry parameter (bvh_box_entry), and which children are
// entered at or before `end`.
template <uint32_t Width>
[[gnu::always_inline]] inline void wide_box_entries(const WideBvhNode<Width>& n, const WideSegment& s, float end,
                                                    typename Lanes<Width>::Float& entry,
                                                    typename Lanes<Width>::Mask& entered)
{
    using Float = typename Lanes<Width>::Float;
    using Mask = typename Lanes<Width>::Mask;
    Float lo_x, lo_y, lo_z, hi_x, hi_y, hi_z;
    __builtin_memcpy(&lo_x, n.lo_x, sizeof lo_x);
    __builtin_memcpy(&lo_y, n.lo_y, sizeof lo_y);
    __builtin_memcpy(&lo_z, n.lo_z, sizeof lo_z);
    __builtin_memcpy(&hi_x, n.hi_x, sizeof hi_x);
    __builtin_memcpy(&hi_y, n.hi_y, sizeof hi_y);
    __builtin_memcpy(&hi_z, n.hi_z, sizeof hi_z);
    Float nx, fx, ny, fy, nz, fz;
    wide_axis_interval<Float, Mask>(lo_x - s.pad, hi_x + s.pad, s.p0.x, s.d.x, s.inv.x, s.tiny[0], nx, fx);
    wide_axis_interval<Float, Mask>(lo_y - s.pad, hi_y + s.pad, s.p0.y, s.d.y, s.inv.y, s.tiny[1], ny, fy);
    wide_axis_interval<Float, Mask>(lo_z - s.pad, hi_z + s.pad, s.p0.z, s.d.z, s.inv.z, s.tiny[2], nz, fz);
    // max(x, max(y, z)) and min(x, min(y, z)) as glm computes them.
    const Float near_yz = ny < nz ? nz : ny;
    Float t_near = nx < near_yz ? near_yz : nx;
    const Float far_yz = fz < fy ? fz : fy;
    Float t_far = far_yz < fx ? far_yz : fx;
    // bvh_widen
    const Float below = Float{} + (1.0f - BVH_T_SLACK);
    const Float above = Float{} + (1.0f + BVH_T_SLACK);
    t_near = t_near * (t_near >= 0.0f ? below : above);
    t_far = t_far * (t_far >= 0.0f ? above : below);
    entry = t_near < 0.0f ? Float{} : t_near; // glm::max(t_near, 0)
    Mask lane{};
    for (uint32_t k = 0; k < Width; ++k) {
        lane[k] = static_cast<int32_t>(k);
    }
    entered = (entry <= t_far) & (entry <= end) & (lane < static_cast<int32_t>(n.arity));
}

// A wide leaf's triangles (up to wide_leaf_max = 4) culled at once: the
// lanes whose pair is certainly a miss in exact arithmetic, by the exact
// filter's own criteria (segtri_filter in shaders/common/segtri.glsl: both
// ends strictly on one side of the plane, the plane crossed behind the
// start or past the end, or two edge volumes of strictly opposite signs,
// where the line passes outside the triangle; a segment in the plane, or a
// degenerate triangle's line met by the segment's, has every edge volume
// 0), with the signs computed in double (GCC's vector extensions: 4 lanes,
// AVX in the 8-wide traversal, the one that culls). A certain miss is one
// in exact precision too (its kinds are exact), so a culled pair changes no
// exact result: only exact precision's queries cull. On the sphere
// workload's count it leaves 315,724 of 3,267,540 candidates, exactly the
// hits, where the first pass cost each candidate some 46 ns
// (BENCHMARKS.md, "A faster build, and a leaf's triangles culled at once").
//
// Why double decides these signs: from float inputs every value below is a
// sum of products of at most three differences of inputs, rounded at most
// 10 times on the way from an input to the value, so its error is below
// 10 * 2^-53 * B < 2^-49 * B, B the same sum over the terms' absolute
// values (computed alongside, within a factor 1 + 2^-49 of the exact one).
// A float input's differences, their products of three and the sums stay
// within double's normal range (every nonzero one a multiple of 2^-447,
// none reaching 2^392): nothing underflows or overflows. A sign counts as
// certain only where |value| > 2^-40 * B, over 2^9 times that error;
// B == 0 means every term is 0, so is the value, and no sign is certain.
// (The criteria restate segtri_filter's certain misses, not its error
// bounds: a change to those criteria in segtri.glsl is to be made here too;
// LeafCullKeepsEveryHit compares the two on every test set.)
struct LeafSegment {
    using Double = double __attribute__((vector_size(32)));
    Double p0[3]; // broadcast
    Double d[3];  // p1 - p0, in double
    Double abs_d[3];
    bool ray;
};

inline LeafSegment leaf_segment(const SegmentVisit& v)
{
    LeafSegment s;
    for (int a = 0; a < 3; ++a) {
        const double p0 = v.p0[a];
        const double d = double(v.p1[a]) - p0;
        s.p0[a] = LeafSegment::Double{} + p0;
        s.d[a] = LeafSegment::Double{} + d;
        s.abs_d[a] = LeafSegment::Double{} + (d < 0.0 ? -d : d);
    }
    s.ray = v.ray;
    return s;
}

// Bit k set: triangle k of the `count` from `triangles` may hit (not
// certainly missed); bits from count on clear.
[[gnu::always_inline]] inline uint32_t leaf_maybe_hits(const Triangle3D* triangles, uint32_t count,
                                                       const LeafSegment& s)
{
    using Double = LeafSegment::Double;
    using Mask = int64_t __attribute__((vector_size(32)));
    constexpr uint32_t lanes = 4;
    static_assert(wide_leaf_max <= lanes);
    // The coordinates, lane by lane (lanes from count on repeat triangle 0).
    float f[lanes][9];
    for (uint32_t k = 0; k < lanes; ++k) {
        __builtin_memcpy(f[k], &triangles[k < count ? k : 0], sizeof f[k]);
    }
    Double c[9];
    for (int j = 0; j < 9; ++j) {
        c[j] = Double{f[0][j], f[1][j], f[2][j], f[3][j]};
    }
    // (The helpers take and give vectors by reference: their ABI by value
    // would depend on AVX.)
    auto abs3 = [](const Double(&x)[3], Double(&out)[3]) {
        for (int i = 0; i < 3; ++i) {
            out[i] = reinterpret_cast<Double>(reinterpret_cast<Mask>(x[i]) & (Mask{} + INT64_MAX)); // sign cleared
        }
    };
    auto dot = [](const Double(&x)[3], const Double(&y)[3], Double& out) {
        out = x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
    };
    const Double u[3] = {c[3] - c[0], c[4] - c[1], c[5] - c[2]};
    const Double v[3] = {c[6] - c[0], c[7] - c[1], c[8] - c[2]};
    const Double a[3] = {c[0] - s.p0[0], c[1] - s.p0[1], c[2] - s.p0[2]};
    Double au[3], av[3], aa[3];
    abs3(u, au);
    abs3(v, av);
    abs3(a, aa);
    // n = u x v and m = d x a, with their bounds.
    const Double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const Double nb[3] = {au[1] * av[2] + au[2] * av[1], au[2] * av[0] + au[0] * av[2], au[0] * av[1] + au[1] * av[0]};
    const Double m[3] = {s.d[1] * a[2] - s.d[2] * a[1], s.d[2] * a[0] - s.d[0] * a[2], s.d[0] * a[1] - s.d[1] * a[0]};
    const Double mb[3] = {s.abs_d[1] * aa[2] + s.abs_d[2] * aa[1], s.abs_d[2] * aa[0] + s.abs_d[0] * aa[2],
                          s.abs_d[0] * aa[1] + s.abs_d[1] * aa[0]};
    constexpr double margin = 0x1p-40;
    Double num, den, b_num, b_den, vm, w0, b_w0, b_w2;
    dot(n, a, num);
    dot(n, s.d, den);
    dot(nb, aa, b_num);
    dot(nb, s.abs_d, b_den);
    dot(u, m, w0);
    dot(v, m, vm);
    dot(au, mb, b_w0);
    dot(av, mb, b_w2);
    const Double dn = den - num;
    const Double e_num = margin * b_num;
    const Double e_den = margin * b_den;
    const Double e_dn = e_num + e_den;
    const Double w2 = -vm;
    const Double w1 = (den - w0) - w2;
    const Double e0 = margin * b_w0;
    const Double e2 = margin * b_w2;
    const Double e1 = (e_den + e0) + e2;
    const Mask all = Mask{} - 1;
    const Mask segment = s.ray ? Mask{} : all;
    const Mask same_side = segment & (((num > e_num) & (dn < -e_dn)) | ((num < -e_num) & (dn > e_dn)));
    const Mask den_positive = den > e_den;
    const Mask den_negative = den < -e_den;
    const Mask behind = (den_positive & (num < -e_num)) | (den_negative & (num > e_num));
    const Mask beyond = segment & ((den_positive & (dn < -e_dn)) | (den_negative & (dn > e_dn)));
    const Mask any_positive = (w0 > e0) | (w1 > e1) | (w2 > e2);
    const Mask any_negative = (w0 < -e0) | (w1 < -e1) | (w2 < -e2);
    const Mask miss = same_side | behind | beyond | (any_positive & any_negative);
    uint32_t maybe = 0;
    for (uint32_t k = 0; k < lanes; ++k) {
        maybe |= static_cast<uint32_t>(miss[k] == 0) << k;
    }
    return maybe & ((1u << count) - 1u);
}

// bvh_traverse on a wide tree: the same segments' boxes and stops, each
// node's entered children visited nearer entry first (ties: in child
// order), the others stacked with their entries and skipped when popped
// past end(). A visitor whose end() never shrinks and whose result does
// not depend on the order of its visits (any, count, hits) declares
// `void in_any_order() const`, and its children are visited in child order
// instead, without the sort (BENCHMARKS.md, "Less work around the walk":
// count 0.169-0.175 -> 0.161-0.164 s on the sphere workload).
template <uint32_t Width, class Visitor>
[[gnu::always_inline]] inline void wide_traverse(const WideBvhNode<Width>* nodes, const SegmentVisit& v,
                                                 Visitor& visitor)
{
    WideSegment s;
    s.p0 = v.p0;
    s.d = v.d;
    for (int a = 0; a < 3; ++a) {
        s.inv[a] = s.d[a] != 0.0f ? 1.0f / s.d[a] : 0.0f;
        s.tiny[a] = abs(s.d[a]) < 1.17549435e-38f;
    }
    const vec3 m = max(abs(v.p0), abs(v.p1));
    s.pad = max(m.x, max(m.y, m.z)) * BVH_SEGMENT_PAD_MAGNITUDE;
    const float fixed_end = v.ray ? BVH_FAR : 1.0f;
    // The leaf cull's part of the segment: only the 8-wide traversal culls
    // (the 4-wide one runs on SSE alone, where the cull's 4 doubles take
    // two instructions each: no faster there, any 5% slower; BENCHMARKS.md).
    constexpr bool culls = Width == wide_bvh_avx2;
    LeafSegment leaf;
    if constexpr (culls) {
        leaf = leaf_segment(v);
    }

    struct Entry {
        uint32_t child;
        uint32_t count; // 0: an inner node
        float entry;
    };
    // Each step pushes at most Width - 1 entries and the wide tree is no
    // deeper than the binary one (BVH_MAX_DEPTH).
    Entry stack[(Width - 1) * BVH_MAX_DEPTH + 1];
    uint32_t sp = 0;
    Entry at{0, 0, 0.0f};
    for (;;) {
        if (at.count == 0) {
            typename Lanes<Width>::Float entry;
            const WideBvhNode<Width>& n = nodes[at.child];
            typename Lanes<Width>::Mask entered;
            wide_box_entries<Width>(n, s, min(fixed_end, visitor.end()), entry, entered);
            // The entered children, nearest first (insertion sort), or in
            // child order for a visitor that takes any order.
            constexpr bool sorted = !requires(const Visitor& x) { x.in_any_order(); };
            Entry near[Width];
            uint32_t found = 0;
            for (uint32_t k = 0; k < Width; ++k) {
                if (entered[k] != 0) {
                    Entry e{n.child[k], n.count[k], entry[k]};
                    // Node loads are where the traversal waits: fetch the
                    // children now (about 8% faster on the sphere).
                    if (e.count == 0) {
                        for (size_t line = 0; line < sizeof(WideBvhNode<Width>); line += 64) {
                            __builtin_prefetch(reinterpret_cast<const char*>(&nodes[e.child]) + line);
                        }
                    } else {
                        __builtin_prefetch(&v.bvh.triangles[e.child]);
                    }
                    uint32_t j = found++;
                    if constexpr (sorted) {
                        for (; j > 0 && near[j - 1].entry > e.entry; --j) {
                            near[j] = near[j - 1];
                        }
                    }
                    near[j] = e;
                }
            }
            if (found != 0) {
                for (uint32_t j = found; j-- > 1;) {
                    stack[sp++] = near[j];
                }
                at = near[0];
                continue;
            }
        } else {
            uint32_t maybe = (1u << at.count) - 1u;
            if constexpr (culls) {
                if (v.exact) {
                    maybe = leaf_maybe_hits(&v.bvh.triangles[at.child], at.count, leaf);
                }
            }
            for (uint32_t k = 0; k < at.count; ++k) {
                if ((maybe >> k & 1u) != 0 && visitor.visit(at.child + k)) {
                    return;
                }
            }
        }
        // The nearest stacked entry still wanted.
        for (;;) {
            if (sp == 0) {
                return;
            }
            at = stack[--sp];
            if (at.entry <= min(fixed_end, visitor.end())) {
                break;
            }
        }
    }
}

// The 8-wide traversal, its whole call tree (the visits and the pair
// tests, shared_formulas.hpp) compiled here with AVX2 instructions: call it
// only where cpu_has_avx2. (AVX2, not FMA: with -ffp-contract=off every
// operation rounds as the baseline build's does, so the results are the
// same bit for bit.)
#if VKISECT_AVX2_TRAVERSAL
template <class Visitor>
[[gnu::target("avx2"), gnu::flatten]] void wide_traverse_avx2(const WideBvhNode<wide_bvh_avx2>* nodes,
                                                              const SegmentVisit& v, Visitor& visitor)
{
    wide_traverse<wide_bvh_avx2>(nodes, v, visitor);
}
#endif

template <class Visitor>
void traverse(const BvhView& bvh, const SegmentVisit& v, Visitor& visitor)
{
    if (bvh.node_count == 0) {
        return;
    }
#if VKISECT_AVX2_TRAVERSAL
    if (bvh.wide_avx2 != nullptr) {
        wide_traverse_avx2(bvh.wide_avx2, v, visitor);
        return;
    }
#endif
    if (bvh.wide != nullptr) {
        wide_traverse<wide_bvh_narrow>(bvh.wide, v, visitor);
        return;
    }
    Walk<Visitor> walk{bvh.nodes, visitor};
    walk.bvh_traverse(v.p0, v.p1, v.ray, bvh.node_count, std::numeric_limits<uint32_t>::max());
}

} // namespace bvh_cpu

constexpr uint32_t bvh_no_slot = std::numeric_limits<uint32_t>::max();

// A segment's closest hit: the smallest r, ties to the smaller triangle
// index (slot bvh_no_slot if none), and whether exact precision's first
// pass proved it (its record is then SegmentVisit::filtered_record's).
struct BvhClosestHit {
    uint32_t slot = bvh_no_slot;
    float r = 0.0f;
    bool filtered = false;
};

inline BvhClosestHit bvh_closest_hit(const BvhView& bvh, const Segment3D& s, bool ray, bool exact)
{
    struct Closest {
        const bvh_cpu::SegmentVisit& v;
        BvhClosestHit best;
        // segtri_is_closer_any_order on (r, triangle index). The indices
        // are read only for a tie in r (a load from the index array is
        // often a cache miss).
        bool visit(shared::uint slot)
        {
            float r;
            bool filtered;
            if (v.hits(slot, r, filtered)) {
                if (best.slot == bvh_no_slot || r < best.r ||
                    (r == best.r && v.bvh.triangle_index[slot] < v.bvh.triangle_index[best.slot])) {
                    best = BvhClosestHit{slot, r, filtered};
                }
            }
            return false;
        }
        float end() const
        {
            return best.slot != bvh_no_slot ? shared::segtri_closest_end(best.r, v.exact) : shared::BVH_FAR;
        }
    };
    const bvh_cpu::SegmentVisit v = bvh_cpu::segment_visit(bvh, s, ray, exact, 0);
    Closest c{v, {}};
    bvh_cpu::traverse(bvh, v, c);
    return c.best;
}

// The record of segment `seg`'s closest hit `hit` (found, slot not
// bvh_no_slot): segtri_intersect_hit's, computed once, as the kernel does.
inline shared::SegTriRecord bvh_closest_record(const BvhView& bvh, const Segment3D& s, bool ray, bool exact,
                                               uint32_t seg, const BvhClosestHit& hit)
{
    const bvh_cpu::SegmentVisit v = bvh_cpu::segment_visit(bvh, s, ray, exact, seg);
    return hit.filtered ? v.filtered_record(hit.slot, hit.r) : v.test(hit.slot);
}

// Segment `seg`'s closest hit (kind disjoint if none), as SegTriBackend::closest.
inline shared::SegTriRecord bvh_closest(const BvhView& bvh, const Segment3D& s, bool ray, bool exact, uint32_t seg)
{
    const BvhClosestHit hit = bvh_closest_hit(bvh, s, ray, exact);
    return hit.slot != bvh_no_slot ? bvh_closest_record(bvh, s, ray, exact, seg, hit)
                                   : shared::segtri_no_hit(shared::SEGTRI_KIND_DISJOINT);
}

// Whether the segment hits any triangle.
inline bool bvh_any(const BvhView& bvh, const Segment3D& s, bool ray, bool exact)
{
    struct Any {
        void in_any_order() const {} // the first hit found stops it: any hit will do
        const bvh_cpu::SegmentVisit& v;
        bool found = false;
        bool visit(shared::uint slot)
        {
            float r;
            found = v.hits(slot, r);
            return found;
        }
        float end() const { return shared::BVH_FAR; }
    };
    const bvh_cpu::SegmentVisit v = bvh_cpu::segment_visit(bvh, s, ray, exact, 0);
    Any a{v};
    bvh_cpu::traverse(bvh, v, a);
    return a.found;
}

// Appends every hit of segment `seg` to `out` (a vector of SegTriHit), in
// triangle order.
template <class Out> void bvh_hits(const BvhView& bvh, const Segment3D& s, bool ray, bool exact, uint32_t seg, Out& out)
{
    struct Hits {
        void in_any_order() const {} // sorted by triangle below
        const bvh_cpu::SegmentVisit& v;
        Out& out;
        bool visit(shared::uint slot)
        {
            shared::SegTriRecord h = v.test(slot);
            if (shared::segtri_is_hit(h.kind)) {
                out.push_back(to_public(h));
            }
            return false;
        }
        float end() const { return shared::BVH_FAR; }
    };
    const size_t first = out.size();
    const bvh_cpu::SegmentVisit v = bvh_cpu::segment_visit(bvh, s, ray, exact, seg);
    Hits h{v, out};
    bvh_cpu::traverse(bvh, v, h);
    std::sort(out.begin() + first, out.end(), [](const SegTriHit& a, const SegTriHit& b) { return a.tri < b.tri; });
}

// The segment's number of hits.
inline uint32_t bvh_count(const BvhView& bvh, const Segment3D& s, bool ray, bool exact)
{
    struct Count {
        void in_any_order() const {} // a sum over every candidate
        const bvh_cpu::SegmentVisit& v;
        uint32_t n = 0;
        bool visit(shared::uint slot)
        {
            float r;
            n += v.hits(slot, r) ? 1u : 0u;
            return false;
        }
        float end() const { return shared::BVH_FAR; }
    };
    const bvh_cpu::SegmentVisit v = bvh_cpu::segment_visit(bvh, s, ray, exact, 0);
    Count c{v};
    bvh_cpu::traverse(bvh, v, c);
    return c.n;
}

// ---- 2D: segments and rays of A through the BVH of B (bvh_build.hpp's
// Bvh2D), traversed at z = 0, each candidate decided by the formula of
// shaders/common/seg2d.glsl, as shaders/seg2d_bvh.comp does.

struct Bvh2DView {
    const shared::BvhNode* nodes = nullptr;
    const Segment2D* segments = nullptr; // slot order
    const uint32_t* segment_index = nullptr;
    uint32_t node_count = 0;
};

// Which B elements pair with A element `a`: every one in an A x B query;
// in a self query (A against itself) those after `a` for counts and hits
// (pairs a < b, once) and every other one for closest (self_closest); and
// how the pairs are decided (exact: QueryOptions::precision is exact).
struct Seg2DPairFilter {
    uint32_t a = 0;
    bool self = false;
    bool self_closest = false;
    bool exact = true;
    bool wanted(uint32_t b) const { return !self || (self_closest ? b != a : b > a); }
};

namespace bvh_cpu {

// A's pair with one slot of B.
struct Seg2DVisit {
    const Bvh2DView& bvh;
    vec2 p0, p1;
    bool ray;
    Seg2DPairFilter filter;

    // The slot's B index, or UINT32_MAX when the pair is not one of the query's.
    uint32_t b_of(uint slot) const
    {
        const uint32_t b = bvh.segment_index[slot];
        return filter.wanted(b) ? b : std::numeric_limits<uint32_t>::max();
    }
    bool meets(uint slot) const
    {
        const Segment2D& s = bvh.segments[slot];
        return shared::seg2d_meets(p0, p1, vec2(s.x0, s.y0), vec2(s.x1, s.y1), ray, filter.exact);
    }
    shared::Hit2DRecord record(uint slot, uint32_t b) const
    {
        const Segment2D& s = bvh.segments[slot];
        shared::Hit2DRecord h = shared::seg2d_intersect(p0, p1, vec2(s.x0, s.y0), vec2(s.x1, s.y1), ray, filter.exact);
        h.a = filter.a;
        h.b = b;
        return h;
    }
};

// The slab traversal (closest, and rays), nearer child first.
template <class Visitor>
void traverse_2d(const Seg2DVisit& v, Visitor& visitor)
{
    Walk<Visitor> walk{v.bvh.nodes, visitor};
    walk.bvh_traverse(vec3(v.p0, 0.0f), vec3(v.p1, 0.0f), v.ray, v.bvh.node_count,
                      std::numeric_limits<uint32_t>::max());
}

// Every candidate, in no order (counts and hits): a segment walks the tree
// with its padded box (shaders/common/bvh_overlap.glsl, faster here than
// the slab test), a ray with the slab test. The kernels keep the slab test
// (bvh_overlap.glsl says why); the candidates differ, the results do not.
template <class Visitor>
void traverse_2d_all(const Seg2DVisit& v, Visitor& visitor)
{
    if (v.ray) {
        traverse_2d(v, visitor);
        return;
    }
    Walk<Visitor> walk{v.bvh.nodes, visitor};
    const shared::BvhBox box = shared::bvh_segment2d_box(v.p0, v.p1);
    walk.bvh_overlap_traverse(box.lo, box.hi, v.bvh.node_count, std::numeric_limits<uint32_t>::max());
}

inline Seg2DVisit seg2d_visit(const Bvh2DView& bvh, const Segment2D& a, bool ray, Seg2DPairFilter filter)
{
    return Seg2DVisit{bvh, vec2(a.x0, a.y0), vec2(a.x1, a.y1), ray, filter};
}

} // namespace bvh_cpu

// A element filter.a's hit with the smallest t, ties to the smaller b
// (kind disjoint if none), as Seg2DBackend::closest.
inline shared::Hit2DRecord bvh2d_closest(const Bvh2DView& bvh, const Segment2D& a, bool ray, Seg2DPairFilter filter)
{
    struct Closest {
        const bvh_cpu::Seg2DVisit& v;
        shared::Hit2DRecord best{};
        bool visit(shared::uint slot)
        {
            const uint32_t b = v.b_of(slot);
            if (b != std::numeric_limits<uint32_t>::max() && v.meets(slot)) {
                shared::Hit2DRecord h = v.record(slot, b);
                if (shared::seg2d_is_closer(h, best)) {
                    best = h;
                }
            }
            return false;
        }
        float end() const
        {
            return shared::seg2d_is_hit(best.kind) ? shared::seg2d_closest_end(best.t, v.filter.exact)
                                                   : shared::BVH_FAR;
        }
    };
    const bvh_cpu::Seg2DVisit v = bvh_cpu::seg2d_visit(bvh, a, ray, filter);
    Closest c{v};
    c.best.kind = shared::SEG2D_KIND_DISJOINT;
    bvh_cpu::traverse_2d(v, c);
    return c.best;
}

// A element filter.a's number of hits.
inline uint32_t bvh2d_count(const Bvh2DView& bvh, const Segment2D& a, bool ray, Seg2DPairFilter filter)
{
    struct Count {
        const bvh_cpu::Seg2DVisit& v;
        uint32_t n = 0;
        bool visit(shared::uint slot)
        {
            n += v.b_of(slot) != std::numeric_limits<uint32_t>::max() && v.meets(slot) ? 1u : 0u;
            return false;
        }
        float end() const { return shared::BVH_FAR; }
    };
    const bvh_cpu::Seg2DVisit v = bvh_cpu::seg2d_visit(bvh, a, ray, filter);
    Count c{v};
    bvh_cpu::traverse_2d_all(v, c);
    return c.n;
}

// Appends every hit of A element filter.a to `out`, in B order.
inline void bvh2d_hits(const Bvh2DView& bvh, const Segment2D& a, bool ray, Seg2DPairFilter filter,
                       std::vector<Hit2D>& out)
{
    struct Hits {
        const bvh_cpu::Seg2DVisit& v;
        std::vector<Hit2D>& out;
        bool visit(shared::uint slot)
        {
            const uint32_t b = v.b_of(slot);
            if (b != std::numeric_limits<uint32_t>::max() && v.meets(slot)) {
                out.push_back(to_public(v.record(slot, b)));
            }
            return false;
        }
        float end() const { return shared::BVH_FAR; }
    };
    const size_t first = out.size();
    const bvh_cpu::Seg2DVisit v = bvh_cpu::seg2d_visit(bvh, a, ray, filter);
    Hits h{v, out};
    bvh_cpu::traverse_2d_all(v, h);
    std::sort(out.begin() + first, out.end(), [](const Hit2D& x, const Hit2D& y) { return x.b < y.b; });
}

} // namespace vkisect::detail
