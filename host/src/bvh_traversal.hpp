// The BVH traversal of shaders/common/bvh_traverse.glsl compiled as C++,
// with the per-mode visits of shaders/segtri_bvh.comp and
// shaders/seg2d_bvh.comp: the CPU scene's and the CPU 2D broad phase's
// queries, and the host's completion of elements the device left
// BVH_UNFINISHED.
#pragma once

#include "bvh_build.hpp"
#include "shared_formulas.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

namespace vkisect::detail {

// A BVH in memory (host vectors, or a mapped device buffer).
struct BvhView {
    const shared::BvhNode* nodes = nullptr;
    const Triangle3D* triangles = nullptr; // slot order
    const uint32_t* triangle_index = nullptr;
    uint32_t node_count = 0;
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

// The segment's pair with one slot, as segtri_bvh.comp's bvh_visit computes it.
struct SegmentVisit {
    const BvhView& bvh;
    vec3 p0, p1;
    bool ray;
    bool exact; // exact precision (query_options.hpp)
    uint32_t seg;

    shared::SegTriRecord test(uint slot) const
    {
        const Triangle3D& t = bvh.triangles[slot];
        shared::SegTriRecord h = shared::segtri_intersect_hit(p0, p1, vec3(t.x0, t.y0, t.z0), vec3(t.x1, t.y1, t.z1),
                                                          vec3(t.x2, t.y2, t.z2), ray, exact);
        h.seg = seg;
        h.tri = bvh.triangle_index[slot];
        return h;
    }
};

inline SegmentVisit segment_visit(const BvhView& bvh, const Segment3D& s, bool ray, bool exact, uint32_t seg)
{
    return SegmentVisit{bvh, vec3(s.x0, s.y0, s.z0), vec3(s.x1, s.y1, s.z1), ray, exact, seg};
}

template <class Visitor>
void traverse(const BvhView& bvh, const SegmentVisit& v, Visitor& visitor)
{
    Walk<Visitor> walk{bvh.nodes, visitor};
    walk.bvh_traverse(v.p0, v.p1, v.ray, bvh.node_count, std::numeric_limits<uint32_t>::max());
}

} // namespace bvh_cpu

// Segment `seg`'s closest hit (kind disjoint if none), as SegTriBackend::closest.
inline shared::SegTriRecord bvh_closest(const BvhView& bvh, const Segment3D& s, bool ray, bool exact, uint32_t seg)
{
    struct Closest {
        const bvh_cpu::SegmentVisit& v;
        shared::SegTriRecord best = shared::segtri_no_hit(shared::SEGTRI_KIND_DISJOINT);
        bool visit(shared::uint slot)
        {
            shared::SegTriRecord h = v.test(slot);
            if (shared::segtri_is_closer_any_order(h, best)) {
                best = h;
            }
            return false;
        }
        float end() const { return shared::segtri_is_hit(best.kind) ? best.r : shared::BVH_FAR; }
    };
    const bvh_cpu::SegmentVisit v = bvh_cpu::segment_visit(bvh, s, ray, exact, seg);
    Closest c{v};
    bvh_cpu::traverse(bvh, v, c);
    return c.best;
}

// Whether the segment hits any triangle.
inline bool bvh_any(const BvhView& bvh, const Segment3D& s, bool ray, bool exact)
{
    struct Any {
        const bvh_cpu::SegmentVisit& v;
        bool found = false;
        bool visit(shared::uint slot)
        {
            found = shared::segtri_is_hit(v.test(slot).kind);
            return found;
        }
        float end() const { return shared::BVH_FAR; }
    };
    const bvh_cpu::SegmentVisit v = bvh_cpu::segment_visit(bvh, s, ray, exact, 0);
    Any a{v};
    bvh_cpu::traverse(bvh, v, a);
    return a.found;
}

// Appends every hit of segment `seg` to `out`, in triangle order.
inline void bvh_hits(const BvhView& bvh, const Segment3D& s, bool ray, bool exact, uint32_t seg,
                     std::vector<SegTriHit>& out)
{
    struct Hits {
        const bvh_cpu::SegmentVisit& v;
        std::vector<SegTriHit>& out;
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
        const bvh_cpu::SegmentVisit& v;
        uint32_t n = 0;
        bool visit(shared::uint slot)
        {
            n += shared::segtri_is_hit(v.test(slot).kind) ? 1u : 0u;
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
        float end() const { return shared::seg2d_is_hit(best.kind) ? best.t : shared::BVH_FAR; }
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
