#include "bvh_build.hpp"
#include "huge_pages.hpp"
#include "parallel_rows.hpp"

#include <glm/glm.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <future>
#include <thread>

namespace vkisect::detail {
namespace {

using glm::vec3;

constexpr uint32_t bin_count = 16;
// Ranges of up to this many primitives split by a sweep over their sorted
// centroids instead of bins. (A range that reaches the sweep has 3 or more:
// split always, as the bins' cost test would, every range above
// BVH_MAX_LEAF = 2 being split.)
constexpr size_t sweep_max = 16;
static_assert(sweep_max > shared::BVH_MAX_LEAF && shared::BVH_MAX_LEAF < 3);
// Depth from which splits are medians (see build_bvh in the header).
constexpr uint32_t sah_depth_limit = 28;
static_assert(sah_depth_limit + 32 <= shared::BVH_MAX_DEPTH);
static_assert(shared::BVH_MAX_DEPTH + 1 < shared::BVH_STACK_SIZE);
// Subtrees at least this large are built on a thread of their own (to the
// thread count), below the first levels.
constexpr size_t parallel_subtree = 1u << 15;

// Four floats (GCC's vector extensions: SSE on x86-64, NEON on AArch64):
// a box's corner in lanes 0 to 2, lane 3 unused.
using Float4 = float __attribute__((vector_size(16)));
using Int4 = int32_t __attribute__((vector_size(16)));

// glm::min(a, b) and glm::max(a, b) lane by lane, the same comparisons
// (so the same result for signed zeros).
inline Float4 min4(Float4 a, Float4 b) { return b < a ? b : a; }
inline Float4 max4(Float4 a, Float4 b) { return a < b ? b : a; }

inline Float4 float4(vec3 v) { return Float4{v.x, v.y, v.z, 0.0f}; }
inline vec3 vec3_of(Float4 v) { return vec3(v[0], v[1], v[2]); }

struct Box {
    Float4 lo = Float4{} + std::numeric_limits<float>::max();
    Float4 hi = Float4{} - std::numeric_limits<float>::max();
    void grow(const Box& b)
    {
        lo = min4(lo, b.lo);
        hi = max4(hi, b.hi);
    }
    void grow(Float4 p)
    {
        lo = min4(lo, p);
        hi = max4(hi, p);
    }
    float half_area() const
    {
        const vec3 e = glm::max(vec3_of(hi) - vec3_of(lo), vec3(0.0f));
        return e.x * e.y + e.y * e.z + e.z * e.x;
    }
};

// A primitive's padded box (bvh_types.glsl), its id (the index in the
// caller's array) in lo's unused lane: 32 bytes, which the binning reads
// and the partition moves at every level.
struct Primitive {
    Float4 lo_id;
    Float4 hi;
    // lo with lane 3 zero (it holds the id's bits).
    Float4 lo() const
    {
        const Int4 xyz{-1, -1, -1, 0};
        return reinterpret_cast<Float4>(reinterpret_cast<Int4>(lo_id) & xyz);
    }
    Box box() const { return Box{lo(), hi}; }
    uint32_t id() const { return static_cast<uint32_t>(reinterpret_cast<Int4>(lo_id)[3]); }
    // The centroid of the unpadded bounds: the padding is symmetric, so the
    // padded box's centre is it (up to rounding, which only moves a split).
    Float4 centroid() const { return (lo() + hi) * 0.5f; }
    float centroid(int axis) const { return (lo_id[axis] + hi[axis]) * 0.5f; }
};
static_assert(sizeof(Primitive) == 32); // the working set bvh_build.hpp states

shared::BvhBox triangle_box(const Triangle3D& t)
{
    return shared::bvh_triangle_box(vec3(t.x0, t.y0, t.z0), vec3(t.x1, t.y1, t.z1), vec3(t.x2, t.y2, t.z2));
}

Primitive primitive(const shared::BvhBox& box, uint32_t id)
{
    Primitive p;
    Int4 lo_id = reinterpret_cast<Int4>(float4(box.lo));
    lo_id[3] = static_cast<int32_t>(id);
    p.lo_id = reinterpret_cast<Float4>(lo_id);
    p.hi = float4(box.hi);
    return p;
}

// A range of primitives with its bounds and the bounds of its centroids.
struct Range {
    size_t begin, end;
    Box bounds, centroids;
};

Range range_of(const HugeArray<Primitive>& prims, size_t begin, size_t end)
{
    Range r{begin, end, {}, {}};
    for (size_t i = begin; i < end; ++i) {
        r.bounds.grow(prims[i].box());
        r.centroids.grow(prims[i].centroid());
    }
    return r;
}

// Builds subtrees over `prims`, which it permutes in place into slot order
// (the primitives themselves, not indices: every pass reads them in order).
struct Builder {
    HugeArray<Primitive>& prims;

    struct Subtree {
        HugeArray<shared::BvhNode> nodes;
        uint32_t depth = 0;
    };

    // A small range's split (3 to sweep_max primitives): the primitives
    // sorted by centroid on `axis`, and SAH over every split of that order
    // (exact, where the bins would approximate it at a cost that does not
    // shrink with the range). Both sides nonempty.
    void sweep_split(const Range& r, int axis, Range& left, Range& right)
    {
        const size_t n = r.end - r.begin;
        Primitive* p = &prims[r.begin];
        std::sort(p, p + n,
                  [&](const Primitive& a, const Primitive& b) { return a.centroid(axis) < b.centroid(axis); });
        std::array<float, sweep_max> left_cost{};
        Box acc;
        for (size_t k = 0; k + 1 < n; ++k) {
            acc.grow(p[k].box());
            left_cost[k] = acc.half_area() * float(k + 1);
        }
        acc = Box{};
        float best_cost = std::numeric_limits<float>::max();
        size_t best_m = n / 2;
        for (size_t m = n - 1; m > 0; --m) {
            acc.grow(p[m].box());
            const float cost = left_cost[m - 1] + acc.half_area() * float(n - m);
            if (cost < best_cost) {
                best_cost = cost;
                best_m = m;
            }
        }
        left = range_of(prims, r.begin, r.begin + best_m);
        right = range_of(prims, r.begin + best_m, r.end);
    }

    // Splits r into `left` and `right`; false when r should stay a leaf.
    bool split(const Range& r, uint32_t depth, Range& left, Range& right)
    {
        const size_t n = r.end - r.begin;
        if (n <= 2) {
            return false; // a leaf (BVH_MAX_LEAF >= 2)
        }
        const vec3 extent = vec3_of(r.centroids.hi) - vec3_of(r.centroids.lo);
        int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
        // The bins need a finite, nonzero scale: an extent below
        // bin_count / FLT_MAX (subnormal coordinates) or past FLT_MAX
        // (coordinates of both signs near it) would put every centroid in
        // one bin and leave a side empty (an empty leaf, which looks like an
        // inner node to nodes_parents_first and to the refit).
        const float bin_scale = float(bin_count) / extent[axis];
        const bool binnable = extent[axis] > 0.0f && std::isfinite(extent[axis]) && std::isfinite(bin_scale);
        if (!binnable || depth >= sah_depth_limit) {
            // Every centroid at one point (halve by slot, or keep a small
            // leaf), or deep: the median of the largest centroid axis.
            if (extent[axis] <= 0.0f && n <= shared::BVH_MAX_LEAF) {
                return false;
            }
            const size_t mid = r.begin + n / 2;
            if (extent[axis] > 0.0f) {
                std::nth_element(
                    prims.begin() + r.begin, prims.begin() + mid, prims.begin() + r.end,
                    [&](const Primitive& a, const Primitive& b) { return a.centroid(axis) < b.centroid(axis); });
            }
            left = range_of(prims, r.begin, mid);
            right = range_of(prims, mid, r.end);
            return true;
        }
        if (n <= sweep_max) {
            sweep_split(r, axis, left, right);
            return true;
        }
        struct Bin {
            Box bounds, centroids;
            size_t n = 0;
        };
        const float scale = bin_scale;
        const float lo = r.centroids.lo[axis];
        auto bin_of = [&](const Primitive& p) {
            int b = int((p.centroid(axis) - lo) * scale);
            return uint32_t(std::clamp(b, 0, int(bin_count) - 1));
        };
        // Consecutive primitives are near each other and often share a
        // bin: each fills one of bin_sets sets of bins in turn, so that a
        // bin's update does not wait on the one before (binning 1M of the
        // sphere's triangles: 4.4 -> 3.0 ms), and the sets are merged.
        // (Bounds are minima and maxima: the merged bins are the same, up
        // to the sign of a zero bound, which no box test tells apart.)
        constexpr size_t bin_sets = 4;
        std::array<std::array<Bin, bin_count>, bin_sets> sets{};
        for (size_t i = r.begin; i < r.end; ++i) {
            const Primitive& p = prims[i];
            Bin& b = sets[(i - r.begin) % bin_sets][bin_of(p)];
            b.bounds.grow(p.box());
            b.centroids.grow(p.centroid());
            ++b.n;
        }
        std::array<Bin, bin_count>& bins = sets[0];
        for (size_t set = 1; set < bin_sets; ++set) {
            for (uint32_t k = 0; k < bin_count; ++k) {
                bins[k].bounds.grow(sets[set][k].bounds);
                bins[k].centroids.grow(sets[set][k].centroids);
                bins[k].n += sets[set][k].n;
            }
        }
        // SAH cost of splitting after bin k: sweep from both sides.
        std::array<float, bin_count> left_cost{};
        Box acc;
        size_t count = 0;
        for (uint32_t k = 0; k + 1 < bin_count; ++k) {
            acc.grow(bins[k].bounds);
            count += bins[k].n;
            left_cost[k] = count == 0 ? 0.0f : acc.half_area() * float(count);
        }
        acc = Box{};
        count = 0;
        float best_cost = std::numeric_limits<float>::max();
        uint32_t best_k = 0;
        for (uint32_t k = bin_count - 1; k > 0; --k) {
            acc.grow(bins[k].bounds);
            count += bins[k].n;
            float cost = left_cost[k - 1] + (count == 0 ? 0.0f : acc.half_area() * float(count));
            if (cost < best_cost) {
                best_cost = cost;
                best_k = k - 1;
            }
        }
        // Leaf or split (traversal step 1, triangle test 1, relative to the parent's area).
        const float leaf_cost = float(n);
        const float split_cost = 1.0f + best_cost / std::max(r.bounds.half_area(), std::numeric_limits<float>::min());
        if (n <= shared::BVH_MAX_LEAF && leaf_cost <= split_cost) {
            return false;
        }
        auto mid = std::partition(prims.begin() + r.begin, prims.begin() + r.end,
                                  [&](const Primitive& p) { return bin_of(p) <= best_k; });
        const size_t m = size_t(mid - prims.begin());
        left = Range{r.begin, m, {}, {}};
        right = Range{m, r.end, {}, {}};
        for (uint32_t k = 0; k < bin_count; ++k) {
            Range& side = k <= best_k ? left : right;
            if (bins[k].n != 0) {
                side.bounds.grow(bins[k].bounds);
                side.centroids.grow(bins[k].centroids);
            }
        }
        // The lowest and the highest bin are never empty, so neither side is.
        return true;
    }

    // Builds range r into `tree` at node `index` (already allocated);
    // subtrees of parallel_subtree primitives or more on both sides go to
    // threads while `spare_threads` remain.
    void build(Subtree& tree, uint32_t index, const Range& r, uint32_t depth, unsigned spare_threads)
    {
        tree.depth = std::max(tree.depth, depth);
        Range left, right;
        const bool inner = split(r, depth, left, right);
        shared::BvhNode& node = tree.nodes[index];
        node.lo = vec3_of(r.bounds.lo);
        node.hi = vec3_of(r.bounds.hi);
        if (!inner) {
            node.first = static_cast<uint32_t>(r.begin);
            node.count = static_cast<uint32_t>(r.end - r.begin);
            return;
        }
        const uint32_t child = static_cast<uint32_t>(tree.nodes.size());
        node.first = child;
        node.count = 0;
        tree.nodes.resize(tree.nodes.size() + 2); // invalidates `node`
        if (spare_threads > 0 && right.end - right.begin >= parallel_subtree &&
            left.end - left.begin >= parallel_subtree) {
            // The right subtree on another thread, into nodes of its own,
            // appended after the left one's.
            Subtree right_tree;
            right_tree.nodes.reserve(2 * (right.end - right.begin) - 1);
            right_tree.nodes.resize(1);
            const unsigned right_threads = spare_threads / 2;
            auto done = std::async(std::launch::async, [&] { build(right_tree, 0, right, depth + 1, right_threads); });
            build(tree, child, left, depth + 1, spare_threads - 1 - right_threads);
            done.get();
            append(tree, child + 1, right_tree);
        } else {
            build(tree, child, left, depth + 1, spare_threads);
            build(tree, child + 1, right, depth + 1, spare_threads);
        }
    }

    // Moves `sub` (its root to node `at`, the rest after tree's nodes).
    static void append(Subtree& tree, uint32_t at, const Subtree& sub)
    {
        const uint32_t base = static_cast<uint32_t>(tree.nodes.size()) - 1; // sub node k > 0 goes to base + k
        auto relocate = [&](shared::BvhNode n) {
            if (n.count == 0) {
                n.first += base;
            }
            return n;
        };
        tree.nodes[at] = relocate(sub.nodes[0]);
        tree.nodes.reserve(tree.nodes.size() + sub.nodes.size() - 1);
        for (size_t k = 1; k < sub.nodes.size(); ++k) {
            tree.nodes.push_back(relocate(sub.nodes[k]));
        }
        tree.depth = std::max(tree.depth, sub.depth);
    }
};

} // namespace

BvhTree build_bvh_tree(size_t n, const std::function<shared::BvhBox(size_t)>& box_of, unsigned threads)
{
    BvhTree out;
    if (n == 0) {
        return out;
    }
    threads = threads != 0 ? threads : std::max(1u, std::thread::hardware_concurrency());
    // The passes over every primitive run in parts on every thread
    // (parallel_parts: from 65,536 on).
    const unsigned parts = parallel_parts(n, threads);
    HugeArray<Primitive> prims = huge_vector<Primitive>(n);
    for_each_part(n, parts, [&](unsigned, size_t begin, size_t end) {
        for (size_t i = begin; i < end; ++i) {
            prims[i] = primitive(box_of(i), static_cast<uint32_t>(i));
        }
    });
    Builder builder{prims};
    Builder::Subtree tree;
    tree.nodes.reserve(2 * n - 1); // a binary tree over n leaves or fewer
    tree.nodes.resize(1);
    builder.build(tree, 0, range_of(prims, 0, n), 0, threads - 1);
    out.nodes = std::move(tree.nodes);
    out.depth = tree.depth;
    out.slot_index = huge_vector<uint32_t>(n);
    for_each_part(n, parts, [&](unsigned, size_t begin, size_t end) {
        for (size_t slot = begin; slot < end; ++slot) {
            out.slot_index[slot] = prims[slot].id();
        }
    });
    return out;
}

namespace {

// The primitives in slot order, on up to `threads` threads.
template <class T>
HugeArray<T> in_slot_order(std::span<const T> primitives, const HugeArray<uint32_t>& slot_index, unsigned threads)
{
    HugeArray<T> out = huge_vector<T>(primitives.size());
    for_each_part(out.size(), parallel_parts(out.size(), threads), [&](unsigned, size_t begin, size_t end) {
        for (size_t slot = begin; slot < end; ++slot) {
            out[slot] = primitives[slot_index[slot]];
        }
    });
    return out;
}

} // namespace

BvhData build_bvh(std::span<const Triangle3D> triangles, unsigned threads)
{
    BvhTree tree = build_bvh_tree(triangles.size(), [&](size_t i) { return triangle_box(triangles[i]); }, threads);
    BvhData out;
    out.nodes = std::move(tree.nodes);
    out.depth = tree.depth;
    out.triangle_index = std::move(tree.slot_index);
    out.triangles = in_slot_order(triangles, out.triangle_index, threads);
    return out;
}

Bvh2D build_bvh_2d(std::span<const Segment2D> segments, unsigned threads)
{
    BvhTree tree = build_bvh_tree(
        segments.size(),
        [&](size_t i) {
            const Segment2D& s = segments[i];
            return shared::bvh_segment2d_box(glm::vec2(s.x0, s.y0), glm::vec2(s.x1, s.y1));
        },
        threads);
    Bvh2D out;
    out.nodes = std::move(tree.nodes);
    out.depth = tree.depth;
    out.segment_index = std::move(tree.slot_index);
    out.segments = in_slot_order(segments, out.segment_index, threads);
    return out;
}

HugeArray<uint32_t> nodes_parents_first(std::span<const shared::BvhNode> nodes)
{
    HugeArray<uint32_t> order;
    if (nodes.empty()) {
        return order;
    }
    order.reserve(nodes.size());
    std::vector<uint32_t> stack{0};
    while (!stack.empty()) {
        const uint32_t i = stack.back();
        stack.pop_back();
        order.push_back(i);
        if (nodes[i].count == 0) {
            stack.push_back(nodes[i].first + 1);
            stack.push_back(nodes[i].first);
        }
    }
    return order;
}

void refit_bvh(std::span<shared::BvhNode> nodes, std::span<Triangle3D> slot_triangles,
               std::span<const uint32_t> triangle_index, std::span<const Triangle3D> triangles)
{
    for (size_t slot = 0; slot < slot_triangles.size(); ++slot) {
        slot_triangles[slot] = triangles[triangle_index[slot]];
    }
    // Children before their parents, whatever the node order (the device
    // build's is not depth first).
    const HugeArray<uint32_t> order = nodes_parents_first(nodes);
    for (size_t k = order.size(); k-- > 0;) {
        shared::BvhNode& n = nodes[order[k]];
        Box box;
        if (n.count != 0) {
            for (uint32_t j = 0; j < n.count; ++j) {
                const shared::BvhBox b = triangle_box(slot_triangles[n.first + j]);
                box.grow(Box{float4(b.lo), float4(b.hi)});
            }
        } else {
            for (uint32_t child : {n.first, n.first + 1}) {
                box.grow(Box{float4(nodes[child].lo), float4(nodes[child].hi)});
            }
        }
        n.lo = vec3_of(box.lo);
        n.hi = vec3_of(box.hi);
    }
}

} // namespace vkisect::detail
