#include "bvh_wide.hpp"

#include <algorithm>
#include <array>
#include <future>
#include <vector>

namespace vkisect::detail {
namespace {

static_assert(shared::BVH_MAX_LEAF <= wide_leaf_max && wide_leaf_max <= 255); // a leaf's count is a uint8_t

float half_area(const shared::BvhNode& n)
{
    const glm::vec3 e = n.hi - n.lo;
    return e.x * e.y + e.y * e.z + e.z * e.x;
}

// Each binary node's subtree: its first slot and its number of triangles
// (build_bvh splits ranges in place, so a subtree's slots are consecutive),
// from one pass over the nodes from the last (children come after their
// parent).
struct SlotRange {
    uint32_t first = 0;
    uint32_t count = 0;
};

HugeArray<SlotRange> subtree_slots(std::span<const shared::BvhNode> binary)
{
    HugeArray<SlotRange> slots(binary.size());
    for (size_t i = binary.size(); i-- > 0;) {
        const shared::BvhNode& n = binary[i];
        if (n.count != 0) {
            slots[i] = SlotRange{n.first, n.count};
        } else {
            const SlotRange& left = slots[n.first];
            slots[i] = SlotRange{left.first, left.count + slots[n.first + 1].count};
        }
    }
    return slots;
}

} // namespace

bool cpu_has_avx2()
{
#if VKISECT_AVX2_TRAVERSAL
    static const bool has = [] {
        __builtin_cpu_init(); // in case this runs before the constructors that set the CPU model up
        return __builtin_cpu_supports("avx2") != 0;
    }();
    return has;
#else
    return false;
#endif
}

uint32_t cpu_wide_width() { return cpu_has_avx2() ? wide_bvh_avx2 : wide_bvh_narrow; }

namespace {

// A wide node's children before their wide nodes exist: the binary node's
// two, each inner one of largest surface area opened in turn until there
// are Width, or only leaves (binary leaves, and subtrees small enough to be
// one). A root that is a leaf stands alone.
struct WideChild {
    uint32_t binary;
    SlotRange leaf; // count 0: an inner node
    float area;     // an inner node's half_area (to open the largest)
};

template <uint32_t Width> struct WideChildren {
    std::array<WideChild, Width> kids{};
    uint32_t arity = 0;
};

template <uint32_t Width>
WideChildren<Width> children_of(std::span<const shared::BvhNode> binary, const HugeArray<SlotRange>& slots, uint32_t b)
{
    auto child_of = [&](uint32_t c) {
        const bool is_leaf = slots[c].count <= wide_leaf_max;
        return WideChild{c, is_leaf ? slots[c] : SlotRange{}, is_leaf ? 0.0f : half_area(binary[c])};
    };
    WideChildren<Width> w;
    const shared::BvhNode& top = binary[b];
    if (top.count != 0) {
        w.kids[w.arity++] = child_of(b);
        return w;
    }
    w.kids[w.arity++] = child_of(top.first);
    w.kids[w.arity++] = child_of(top.first + 1);
    while (w.arity < Width) {
        int open = -1;
        float open_area = -1.0f;
        for (uint32_t k = 0; k < w.arity; ++k) {
            if (w.kids[k].leaf.count == 0 && w.kids[k].area > open_area) {
                open = static_cast<int>(k);
                open_area = w.kids[k].area;
            }
        }
        if (open < 0) {
            break;
        }
        const uint32_t first = binary[w.kids[open].binary].first;
        w.kids[open] = child_of(first);
        w.kids[w.arity++] = child_of(first + 1);
    }
    return w;
}

// The wide node of `w`: its children's boxes and leaves; an inner child's
// node index is the caller's to set (count 0).
template <uint32_t Width>
WideBvhNode<Width> node_of(std::span<const shared::BvhNode> binary, const WideChildren<Width>& w)
{
    WideBvhNode<Width> node{};
    node.arity = w.arity;
    for (uint32_t k = 0; k < Width; ++k) {
        if (k >= w.arity) {
            // Never entered (the lane is masked by arity); an empty box all
            // the same.
            node.lo_x[k] = node.lo_y[k] = node.lo_z[k] = shared::BVH_FAR;
            node.hi_x[k] = node.hi_y[k] = node.hi_z[k] = -shared::BVH_FAR;
            continue;
        }
        const shared::BvhNode& n = binary[w.kids[k].binary];
        node.lo_x[k] = n.lo.x;
        node.lo_y[k] = n.lo.y;
        node.lo_z[k] = n.lo.z;
        node.hi_x[k] = n.hi.x;
        node.hi_y[k] = n.hi.y;
        node.hi_z[k] = n.hi.z;
        node.child[k] = w.kids[k].leaf.first;
        node.count[k] = static_cast<uint8_t>(w.kids[k].leaf.count);
    }
    return node;
}

// (binary node, its wide node's index in the array being filled).
struct Pending {
    uint32_t binary;
    uint32_t wide;
};

// The wide nodes of `pending`'s binary nodes (their places allocated in
// `out`) and of their subtrees, depth first: a node's inner children are
// allocated together, then the first one's subtree comes next. At most
// Width - 1 entries more per level wait than on the level above, over at
// most BVH_MAX_DEPTH levels.
template <uint32_t Width>
void collapse_pending(std::span<const shared::BvhNode> binary, const HugeArray<SlotRange>& slots,
                      HugeArray<WideBvhNode<Width>>& out, std::vector<Pending> pending)
{
    pending.reserve(pending.size() + (Width - 1) * shared::BVH_MAX_DEPTH + 1);
    while (!pending.empty()) {
        const Pending p = pending.back();
        pending.pop_back();
        const WideChildren<Width> w = children_of<Width>(binary, slots, p.binary);
        WideBvhNode<Width> node = node_of<Width>(binary, w);
        std::array<uint32_t, Width> inner_children{};
        uint32_t inner = 0;
        for (uint32_t k = 0; k < w.arity; ++k) {
            if (w.kids[k].leaf.count == 0) {
                node.child[k] = static_cast<uint32_t>(out.size());
                out.emplace_back();
                inner_children[inner++] = k;
            }
        }
        // The pending stack takes them last first, so that the first
        // child's subtree comes next.
        for (uint32_t j = inner; j-- > 0;) {
            const uint32_t k = inner_children[j];
            pending.push_back({w.kids[k].binary, node.child[k]});
        }
        out[p.wide] = node;
    }
}

} // namespace

template <uint32_t Width>
HugeArray<WideBvhNode<Width>> collapse_to_wide(std::span<const shared::BvhNode> binary, unsigned threads)
{
    HugeArray<WideBvhNode<Width>> wide;
    if (binary.empty()) {
        return wide;
    }
    // Each wide node but the root takes the place of a binary inner node
    // with a parent, of which there are fewer than binary.size() / 2 (an
    // address-space bound: only the nodes written are resident).
    wide.reserve(binary.size() / 2 + 1);
    const HugeArray<SlotRange> slots = subtree_slots(binary);
    const WideChildren<Width> top = children_of<Width>(binary, slots, 0);
    std::vector<uint32_t> inner; // the root's inner children (k)
    for (uint32_t k = 0; k < top.arity; ++k) {
        if (top.kids[k].leaf.count == 0) {
            inner.push_back(k);
        }
    }
    if (threads < 2 || binary.size() < collapse_parallel_min_nodes || inner.size() < 2) {
        wide.emplace_back();
        collapse_pending<Width>(binary, slots, wide, {{0, 0}});
        return wide;
    }
    // The root's inner children in two groups of about as many triangles
    // (in child order: the first ones here, the others on a thread of their
    // own into nodes of their own, appended after and renumbered).
    uint64_t total = 0;
    for (uint32_t k : inner) {
        total += slots[top.kids[k].binary].count;
    }
    size_t split = 0;
    for (uint64_t here = 0; split + 1 < inner.size() && 2 * here < total; ++split) {
        here += slots[top.kids[inner[split]].binary].count;
    }
    split = std::max<size_t>(split, 1);
    WideBvhNode<Width> root = node_of<Width>(binary, top);
    wide.emplace_back();
    std::vector<Pending> here, there;
    HugeArray<WideBvhNode<Width>> other;
    other.reserve(binary.size() / 2 + 1);
    for (size_t j = 0; j < inner.size(); ++j) {
        const uint32_t k = inner[j];
        HugeArray<WideBvhNode<Width>>& out = j < split ? wide : other;
        root.child[k] = static_cast<uint32_t>(out.size());
        out.emplace_back();
        (j < split ? here : there).push_back({top.kids[k].binary, root.child[k]});
    }
    std::reverse(here.begin(), here.end()); // the first child's subtree first
    std::reverse(there.begin(), there.end());
    auto done = std::async(std::launch::async, [&] { collapse_pending<Width>(binary, slots, other, there); });
    collapse_pending<Width>(binary, slots, wide, here);
    done.get();
    const uint32_t base = static_cast<uint32_t>(wide.size());
    for (size_t j = split; j < inner.size(); ++j) {
        root.child[inner[j]] += base;
    }
    for (WideBvhNode<Width> n : other) {
        for (uint32_t k = 0; k < n.arity; ++k) {
            n.child[k] += n.count[k] == 0 ? base : 0;
        }
        wide.push_back(n);
    }
    wide[0] = root;
    return wide;
}

template <uint32_t Width>
void refit_wide(std::span<WideBvhNode<Width>> wide, std::span<const Triangle3D> slot_triangles)
{
    // Children after their parent: from the last node back, each inner
    // child's node is done before its box is taken.
    for (size_t i = wide.size(); i-- > 0;) {
        WideBvhNode<Width>& n = wide[i];
        for (uint32_t k = 0; k < n.arity; ++k) {
            glm::vec3 lo(shared::BVH_FAR), hi(-shared::BVH_FAR);
            if (n.count[k] != 0) {
                for (uint32_t j = 0; j < n.count[k]; ++j) {
                    const Triangle3D& t = slot_triangles[n.child[k] + j];
                    const shared::BvhBox b = shared::bvh_triangle_box(
                        glm::vec3(t.x0, t.y0, t.z0), glm::vec3(t.x1, t.y1, t.z1), glm::vec3(t.x2, t.y2, t.z2));
                    lo = glm::min(lo, b.lo);
                    hi = glm::max(hi, b.hi);
                }
            } else {
                const WideBvhNode<Width>& c = wide[n.child[k]];
                for (uint32_t j = 0; j < c.arity; ++j) {
                    lo = glm::min(lo, glm::vec3(c.lo_x[j], c.lo_y[j], c.lo_z[j]));
                    hi = glm::max(hi, glm::vec3(c.hi_x[j], c.hi_y[j], c.hi_z[j]));
                }
            }
            n.lo_x[k] = lo.x;
            n.lo_y[k] = lo.y;
            n.lo_z[k] = lo.z;
            n.hi_x[k] = hi.x;
            n.hi_y[k] = hi.y;
            n.hi_z[k] = hi.z;
        }
    }
}

template HugeArray<WideBvhNode<wide_bvh_narrow>> collapse_to_wide(std::span<const shared::BvhNode>, unsigned);
template HugeArray<WideBvhNode<wide_bvh_avx2>> collapse_to_wide(std::span<const shared::BvhNode>, unsigned);
template void refit_wide(std::span<WideBvhNode<wide_bvh_narrow>>, std::span<const Triangle3D>);
template void refit_wide(std::span<WideBvhNode<wide_bvh_avx2>>, std::span<const Triangle3D>);

} // namespace vkisect::detail
