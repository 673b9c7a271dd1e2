// The BVH traversal of shaders/common/bvh_traverse.glsl compiled as C++,
// with the per-mode visits of shaders/segtri_bvh.comp: the CPU scene's
// queries, and the host's completion of segments the device left
// BVH_UNFINISHED.
#pragma once

#include "bvh_build.hpp"
#include "shared_formulas.hpp"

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
    const BvhView& bvh;
    Visitor& visitor;
    shared::BvhNode bvh_node(uint i) const { return bvh.nodes[i]; }
    bool bvh_visit(uint slot) { return visitor.visit(slot); }
    float bvh_end() const { return visitor.end(); }
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#define BVH_UNROLL
#undef VKISECT_BVH_TRAVERSE_GLSL
#include "common/bvh_traverse.glsl"
#undef BVH_UNROLL
#pragma GCC diagnostic pop
};

// The segment's pair with one slot, as segtri_bvh.comp's bvh_visit computes it.
struct SegmentVisit {
    const BvhView& bvh;
    vec3 p0, p1;
    bool ray;
    uint32_t seg;

    shared::SegTriRecord test(uint slot) const
    {
        const Triangle3D& t = bvh.triangles[slot];
        shared::SegTriRecord h = shared::segtri_intersect(p0, p1, vec3(t.x0, t.y0, t.z0), vec3(t.x1, t.y1, t.z1),
                                                          vec3(t.x2, t.y2, t.z2), ray);
        h.seg = seg;
        h.tri = bvh.triangle_index[slot];
        return h;
    }
};

inline SegmentVisit segment_visit(const BvhView& bvh, const Segment3D& s, bool ray, uint32_t seg)
{
    return SegmentVisit{bvh, vec3(s.x0, s.y0, s.z0), vec3(s.x1, s.y1, s.z1), ray, seg};
}

template <class Visitor>
void traverse(const BvhView& bvh, const SegmentVisit& v, Visitor& visitor)
{
    Walk<Visitor> walk{bvh, visitor};
    walk.bvh_traverse(v.p0, v.p1, v.ray, bvh.node_count, std::numeric_limits<uint32_t>::max());
}

} // namespace bvh_cpu

// Segment `seg`'s closest hit (kind disjoint if none), as SegTriBackend::closest.
inline shared::SegTriRecord bvh_closest(const BvhView& bvh, const Segment3D& s, bool ray, uint32_t seg)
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
    const bvh_cpu::SegmentVisit v = bvh_cpu::segment_visit(bvh, s, ray, seg);
    Closest c{v};
    bvh_cpu::traverse(bvh, v, c);
    return c.best;
}

// Whether the segment hits any triangle.
inline bool bvh_any(const BvhView& bvh, const Segment3D& s, bool ray)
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
    const bvh_cpu::SegmentVisit v = bvh_cpu::segment_visit(bvh, s, ray, 0);
    Any a{v};
    bvh_cpu::traverse(bvh, v, a);
    return a.found;
}

// Appends every hit of segment `seg` to `out`, in triangle order.
inline void bvh_hits(const BvhView& bvh, const Segment3D& s, bool ray, uint32_t seg, std::vector<SegTriHit>& out)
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
    const bvh_cpu::SegmentVisit v = bvh_cpu::segment_visit(bvh, s, ray, seg);
    Hits h{v, out};
    bvh_cpu::traverse(bvh, v, h);
    std::sort(out.begin() + first, out.end(), [](const SegTriHit& a, const SegTriHit& b) { return a.tri < b.tri; });
}

// The segment's number of hits.
inline uint32_t bvh_count(const BvhView& bvh, const Segment3D& s, bool ray)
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
    const bvh_cpu::SegmentVisit v = bvh_cpu::segment_visit(bvh, s, ray, 0);
    Count c{v};
    bvh_cpu::traverse(bvh, v, c);
    return c.n;
}

} // namespace vkisect::detail
