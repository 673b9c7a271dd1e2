#include "bvh_build.hpp"

#include <glm/glm.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <future>
#include <thread>

namespace vkisect::detail {
namespace {

using glm::vec3;

constexpr uint32_t bin_count = 16;
// Depth from which splits are medians (see build_bvh in the header).
constexpr uint32_t sah_depth_limit = 28;
static_assert(sah_depth_limit + 32 <= shared::BVH_MAX_DEPTH);
static_assert(shared::BVH_MAX_DEPTH + 1 < shared::BVH_STACK_SIZE);
// Subtrees at least this large are built on a thread of their own (to the
// thread count), below the first levels.
constexpr size_t parallel_subtree = 1u << 15;

struct Box {
    vec3 lo{std::numeric_limits<float>::max()};
    vec3 hi{-std::numeric_limits<float>::max()};
    void grow(const Box& b)
    {
        lo = glm::min(lo, b.lo);
        hi = glm::max(hi, b.hi);
    }
    void grow(vec3 p)
    {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    float half_area() const
    {
        vec3 e = glm::max(hi - lo, vec3(0.0f));
        return e.x * e.y + e.y * e.z + e.z * e.x;
    }
};

struct Primitive {
    Box box;         // padded, as bvh_types.glsl states
    vec3 centroid;   // of the unpadded bounds
};

Primitive primitive(const Triangle3D& t)
{
    vec3 a(t.x0, t.y0, t.z0), b(t.x1, t.y1, t.z1), c(t.x2, t.y2, t.z2);
    Box box;
    box.grow(a);
    box.grow(b);
    box.grow(c);
    vec3 extent = box.hi - box.lo;
    vec3 magnitude = glm::max(glm::abs(box.lo), glm::abs(box.hi));
    float pad = std::max({extent.x, extent.y, extent.z}) * shared::BVH_TRIANGLE_PAD_EXTENT +
                std::max({magnitude.x, magnitude.y, magnitude.z}) * shared::BVH_TRIANGLE_PAD_MAGNITUDE;
    Primitive p;
    p.centroid = (box.lo + box.hi) * 0.5f;
    p.box.lo = box.lo - vec3(pad);
    p.box.hi = box.hi + vec3(pad);
    return p;
}

// One subtree under construction: its nodes, numbered from 0 locally.
struct Builder {
    const std::vector<Primitive>& prims;
    std::vector<uint32_t>& ids; // permuted in place into slot order
    unsigned threads;

    struct Subtree {
        std::vector<shared::BvhNode> nodes;
        uint32_t depth = 0;
    };

    // Splits [begin, end) and returns the index of the first element of the
    // right part, or begin when it should stay a leaf.
    size_t split(size_t begin, size_t end, uint32_t depth, const Box& bounds)
    {
        const size_t n = end - begin;
        if (n <= 2) {
            return begin; // a leaf (BVH_MAX_LEAF >= 2)
        }
        Box centroids;
        for (size_t i = begin; i < end; ++i) {
            centroids.grow(prims[ids[i]].centroid);
        }
        vec3 extent = centroids.hi - centroids.lo;
        int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
        if (extent[axis] <= 0.0f) {
            // Every centroid at one point: halve by slot, or keep a small leaf.
            return n <= shared::BVH_MAX_LEAF ? begin : begin + n / 2;
        }
        if (depth >= sah_depth_limit) {
            size_t mid = begin + n / 2;
            std::nth_element(ids.begin() + begin, ids.begin() + mid, ids.begin() + end, [&](uint32_t a, uint32_t b) {
                return prims[a].centroid[axis] < prims[b].centroid[axis];
            });
            return mid;
        }
        std::array<Box, bin_count> bin_box{};
        std::array<size_t, bin_count> bin_n{};
        const float scale = float(bin_count) / extent[axis];
        auto bin_of = [&](uint32_t id) {
            int b = int((prims[id].centroid[axis] - centroids.lo[axis]) * scale);
            return uint32_t(std::clamp(b, 0, int(bin_count) - 1));
        };
        for (size_t i = begin; i < end; ++i) {
            uint32_t b = bin_of(ids[i]);
            bin_box[b].grow(prims[ids[i]].box);
            ++bin_n[b];
        }
        // SAH cost of splitting after bin k: sweep from both sides.
        std::array<float, bin_count> left_cost{};
        Box acc;
        size_t count = 0;
        for (uint32_t k = 0; k + 1 < bin_count; ++k) {
            acc.grow(bin_box[k]);
            count += bin_n[k];
            left_cost[k] = count == 0 ? 0.0f : acc.half_area() * float(count);
        }
        acc = Box{};
        count = 0;
        float best_cost = std::numeric_limits<float>::max();
        uint32_t best_k = 0;
        for (uint32_t k = bin_count - 1; k > 0; --k) {
            acc.grow(bin_box[k]);
            count += bin_n[k];
            float cost = left_cost[k - 1] + (count == 0 ? 0.0f : acc.half_area() * float(count));
            if (cost < best_cost) {
                best_cost = cost;
                best_k = k - 1;
            }
        }
        // Leaf or split (traversal step 1, triangle test 1, relative to the parent's area).
        const float leaf_cost = float(n);
        const float split_cost = 1.0f + best_cost / std::max(bounds.half_area(), std::numeric_limits<float>::min());
        if (n <= shared::BVH_MAX_LEAF && leaf_cost <= split_cost) {
            return begin;
        }
        auto mid = std::partition(ids.begin() + begin, ids.begin() + end,
                                  [&](uint32_t id) { return bin_of(id) <= best_k; });
        size_t m = size_t(mid - ids.begin());
        if (m == begin || m == end) {
            m = begin + n / 2; // unreachable with a non-empty extent; kept as a safe split
        }
        return m;
    }

    Box bounds_of(size_t begin, size_t end) const
    {
        Box b;
        for (size_t i = begin; i < end; ++i) {
            b.grow(prims[ids[i]].box);
        }
        return b;
    }

    // Builds [begin, end) into `tree` at node `index` (already allocated).
    void build(Subtree& tree, uint32_t index, size_t begin, size_t end, uint32_t depth, const Box& bounds,
               unsigned spare_threads)
    {
        tree.depth = std::max(tree.depth, depth);
        size_t mid = split(begin, end, depth, bounds);
        shared::BvhNode& node = tree.nodes[index];
        node.lo = bounds.lo;
        node.hi = bounds.hi;
        if (mid == begin) {
            node.first = static_cast<uint32_t>(begin);
            node.count = static_cast<uint32_t>(end - begin);
            return;
        }
        const uint32_t child = static_cast<uint32_t>(tree.nodes.size());
        tree.nodes[index].first = child;
        tree.nodes[index].count = 0;
        tree.nodes.resize(tree.nodes.size() + 2);
        Box left = bounds_of(begin, mid);
        Box right = bounds_of(mid, end);
        if (spare_threads > 0 && end - mid >= parallel_subtree && mid - begin >= parallel_subtree) {
            // The right subtree on another thread, into nodes of its own,
            // appended after the left one's.
            Subtree right_tree;
            right_tree.nodes.resize(1);
            const unsigned right_threads = spare_threads / 2;
            auto done = std::async(std::launch::async, [&] {
                build(right_tree, 0, mid, end, depth + 1, right, right_threads);
            });
            build(tree, child, begin, mid, depth + 1, left, spare_threads - 1 - right_threads);
            done.get();
            append(tree, child + 1, right_tree);
        } else {
            build(tree, child, begin, mid, depth + 1, left, spare_threads);
            build(tree, child + 1, mid, end, depth + 1, right, spare_threads);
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

BvhData build_bvh(std::span<const Triangle3D> triangles, unsigned threads)
{
    BvhData out;
    const size_t n = triangles.size();
    if (n == 0) {
        return out;
    }
    threads = threads != 0 ? threads : std::max(1u, std::thread::hardware_concurrency());
    std::vector<Primitive> prims(n);
    for (size_t i = 0; i < n; ++i) {
        prims[i] = primitive(triangles[i]);
    }
    std::vector<uint32_t> ids(n);
    for (size_t i = 0; i < n; ++i) {
        ids[i] = static_cast<uint32_t>(i);
    }
    Builder builder{prims, ids, threads};
    Builder::Subtree tree;
    tree.nodes.reserve(n);
    tree.nodes.resize(1);
    builder.build(tree, 0, 0, n, 0, builder.bounds_of(0, n), threads - 1);
    out.nodes = std::move(tree.nodes);
    out.depth = tree.depth;
    out.triangles.resize(n);
    out.triangle_index = std::move(ids);
    for (size_t slot = 0; slot < n; ++slot) {
        out.triangles[slot] = triangles[out.triangle_index[slot]];
    }
    return out;
}

} // namespace vkisect::detail
