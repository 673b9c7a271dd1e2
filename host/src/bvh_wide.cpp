#include "bvh_wide.hpp"

#include <array>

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

template <uint32_t Width> HugeArray<WideBvhNode<Width>> collapse_to_wide(std::span<const shared::BvhNode> binary)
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
    // (binary node, wide node to fill), depth first: a node's inner
    // children are allocated together, then the first one's subtree.
    struct Pending {
        uint32_t binary;
        uint32_t wide;
    };
    // At most Width - 1 entries more per level than the level above (a
    // node's inner children but the first go on waiting), over at most
    // BVH_MAX_DEPTH levels.
    std::vector<Pending> pending;
    pending.reserve((Width - 1) * shared::BVH_MAX_DEPTH + 1);
    wide.emplace_back();
    pending.push_back({0, 0});
    while (!pending.empty()) {
        const Pending p = pending.back();
        pending.pop_back();
        // The children: the node's two, each inner one of largest area
        // opened in turn until there are Width, or only leaves (binary
        // leaves, and subtrees small enough to be one). A root that is a
        // leaf stands alone.
        struct Child {
            uint32_t binary;
            SlotRange leaf; // count 0: an inner node
            float area;     // an inner node's half_area (to open the largest)
        };
        auto child_of = [&](uint32_t b) {
            const bool is_leaf = slots[b].count <= wide_leaf_max;
            return Child{b, is_leaf ? slots[b] : SlotRange{}, is_leaf ? 0.0f : half_area(binary[b])};
        };
        std::array<Child, Width> kids{};
        uint32_t arity = 0;
        const shared::BvhNode& top = binary[p.binary];
        if (top.count != 0) {
            kids[arity++] = child_of(p.binary);
        } else {
            kids[arity++] = child_of(top.first);
            kids[arity++] = child_of(top.first + 1);
        }
        while (arity < Width) {
            int open = -1;
            float open_area = -1.0f;
            for (uint32_t k = 0; k < arity; ++k) {
                if (kids[k].leaf.count == 0 && kids[k].area > open_area) {
                    open = static_cast<int>(k);
                    open_area = kids[k].area;
                }
            }
            if (open < 0) {
                break;
            }
            const uint32_t first = binary[kids[open].binary].first;
            kids[open] = child_of(first);
            kids[arity++] = child_of(first + 1);
        }
        // Children are written (and their wide nodes allocated) in order;
        // the pending stack takes them last first, so that the first
        // child's subtree comes next.
        WideBvhNode<Width> node{};
        node.arity = arity;
        std::array<uint32_t, Width> inner_children{};
        uint32_t inner = 0;
        for (uint32_t k = 0; k < Width; ++k) {
            if (k >= arity) {
                // Never entered (the lane is masked by arity); an empty
                // box all the same.
                node.lo_x[k] = node.lo_y[k] = node.lo_z[k] = shared::BVH_FAR;
                node.hi_x[k] = node.hi_y[k] = node.hi_z[k] = -shared::BVH_FAR;
                continue;
            }
            const shared::BvhNode& n = binary[kids[k].binary];
            node.lo_x[k] = n.lo.x;
            node.lo_y[k] = n.lo.y;
            node.lo_z[k] = n.lo.z;
            node.hi_x[k] = n.hi.x;
            node.hi_y[k] = n.hi.y;
            node.hi_z[k] = n.hi.z;
            if (kids[k].leaf.count != 0) {
                node.child[k] = kids[k].leaf.first;
                node.count[k] = static_cast<uint8_t>(kids[k].leaf.count);
            } else {
                node.child[k] = static_cast<uint32_t>(wide.size());
                node.count[k] = 0;
                wide.emplace_back();
                inner_children[inner++] = k;
            }
        }
        for (uint32_t j = inner; j-- > 0;) {
            const uint32_t k = inner_children[j];
            pending.push_back({kids[k].binary, node.child[k]});
        }
        wide[p.wide] = node;
    }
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

template HugeArray<WideBvhNode<wide_bvh_narrow>> collapse_to_wide(std::span<const shared::BvhNode>);
template HugeArray<WideBvhNode<wide_bvh_avx2>> collapse_to_wide(std::span<const shared::BvhNode>);
template void refit_wide(std::span<WideBvhNode<wide_bvh_narrow>>, std::span<const Triangle3D>);
template void refit_wide(std::span<WideBvhNode<wide_bvh_avx2>>, std::span<const Triangle3D>);

} // namespace vkisect::detail
