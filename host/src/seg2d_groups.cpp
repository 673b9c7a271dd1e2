#include "seg2d_groups.hpp"

#include "gpu_buffer.hpp"
#include "huge_pages.hpp"
#include "kernels.hpp"
#include "pair_gpu.hpp"
#include "parallel_rows.hpp"
#include "seg2d_broad_phase.hpp"
#include "shared_types.hpp"
#include "spatial_order.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cstring>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace vkisect::detail {
namespace {

constexpr uint32_t workgroup_size = 64;
constexpr uint32_t binding_count = 8;
// An element is a group of its own when its box's larger extent passes
// this many times the median of the query's nonzero extents.
constexpr float solo_extent_ratio = 4.0f;
// Groups or elements handed to a planning thread at a time.
constexpr size_t plan_chunk = 256;
// The most bytes of records one finish dispatch of a hits query completes.
constexpr uint64_t finish_staging_bytes = uint64_t(32) << 20;

// Collects the slots a walk visits as runs of consecutive slots, and stops
// the walk once runs + slots pass `budget` (the list is then too long).
struct RunCollector {
    std::vector<SlotRun>& runs;
    uint64_t budget;
    uint32_t min_slot;           // slots below it are left out
    const uint32_t* subtree_end; // per node, one past its subtree's largest slot; or null
    uint64_t slots = 0;
    size_t first_run;
    bool over = false;

    // A subtree wholly below min_slot is not walked (a group's box
    // overlaps as many subtrees before its slots as after them).
    bool child_wanted(shared::uint node) const { return subtree_end == nullptr || subtree_end[node] > min_slot; }

    bool visit(shared::uint slot)
    {
        if (slot < min_slot) {
            return false;
        }
        if (runs.size() > first_run && runs.back().first + runs.back().count == slot) {
            ++runs.back().count;
        } else {
            runs.push_back(SlotRun{slot, 1});
        }
        ++slots;
        over = (runs.size() - first_run) + slots > budget;
        return over;
    }
    float end() const { return shared::BVH_FAR; }
};

// The candidate list of one list: every slot from `min_slot` on of every
// leaf overlapping the box (a group), or that the segment's slab traversal
// visits (an element of its own). Appends to `runs`; returns the slots, or
// nothing if the list passes the budget (then `runs` is as it was).
std::optional<uint64_t> collect_runs(const Bvh2DView& b, const shared::BvhBox* box, const Segment2D* solo,
                                     uint32_t min_slot, const uint32_t* subtree_end, uint64_t budget,
                                     std::vector<SlotRun>& runs)
{
    RunCollector c{runs, budget, min_slot, subtree_end, 0, runs.size()};
    bvh_cpu::Walk<RunCollector> walk{b.nodes, c};
    if (box != nullptr) {
        walk.bvh_overlap_traverse(box->lo, box->hi, b.node_count, std::numeric_limits<uint32_t>::max());
    } else {
        walk.bvh_traverse(glm::vec3(solo->x0, solo->y0, 0.0f), glm::vec3(solo->x1, solo->y1, 0.0f), false, b.node_count,
                          std::numeric_limits<uint32_t>::max());
    }
    if (c.over) {
        runs.resize(c.first_run);
        return std::nullopt;
    }
    return c.slots;
}

// One planned list: its runs (in a chunk's run vector from `first_run`) and
// slots.
struct PlannedList {
    size_t first_run = 0;
    size_t run_count = 0;
    uint64_t slots = 0;
    bool fits = false;
};

// Plans lists 0 .. count - 1 on `threads` threads; list(k, runs) appends
// list k's runs and returns its slots or nothing. Chunks of plan_chunk
// lists keep their own run vectors, stitched in order afterwards.
template <class ListFn>
void plan_lists(size_t count, unsigned threads, ListFn&& list, std::vector<PlannedList>& planned,
                std::vector<std::vector<SlotRun>>& chunk_runs)
{
    planned.assign(count, PlannedList{});
    chunk_runs.assign((count + plan_chunk - 1) / plan_chunk, {});
    std::atomic<size_t> next{0};
    auto worker = [&] {
        for (size_t chunk; (chunk = next.fetch_add(1)) < chunk_runs.size();) {
            std::vector<SlotRun>& runs = chunk_runs[chunk];
            for (size_t k = chunk * plan_chunk; k < std::min(count, (chunk + 1) * plan_chunk); ++k) {
                PlannedList& p = planned[k];
                p.first_run = runs.size();
                const std::optional<uint64_t> slots = list(k, runs);
                p.fits = slots.has_value();
                p.slots = slots.value_or(0);
                p.run_count = runs.size() - p.first_run;
            }
        }
    };
    const unsigned n = std::max(1u, std::min<unsigned>(cpu_threads(threads), static_cast<unsigned>(chunk_runs.size())));
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < n; ++t) {
        pool.emplace_back(worker);
    }
    worker();
    for (std::thread& t : pool) {
        t.join();
    }
}

// fn(t) on threads t = 0 .. threads - 1 (0 on the calling thread; an
// exception on any of them reaches the caller: for_each_part).
template <class Fn>
void run_threads(unsigned threads, Fn&& fn)
{
    for_each_part(threads, threads, [&](unsigned t, size_t, size_t) { fn(t); });
}

// fn(k) for k in [0, count), in steps of `step` handed to every core.
template <class Fn>
void parallel_steps(size_t count, size_t step, Fn&& fn)
{
    std::atomic<size_t> next{0};
    run_threads(cpu_threads(0), [&](unsigned) {
        for (size_t k; (k = next.fetch_add(step)) < count;) {
            for (size_t i = k; i < std::min(count, k + step); ++i) {
                fn(i);
            }
        }
    });
}

} // namespace

Seg2DGroupPlan plan_seg2d_groups(const Bvh2DView& b, std::span<const Segment2D> a, bool self, uint32_t group_size,
                                 uint64_t loop_budget, unsigned threads, bool lower_slot_pairs)
{
    lower_slot_pairs = lower_slot_pairs && self;
    const size_t n = a.size();
    // A self query's pairs at the lower slot: each list from its first
    // member's slot on (the members are in slot order); else every slot.
    Seg2DGroupPlan plan;
    plan.lower_slot_pairs = lower_slot_pairs;
    if (lower_slot_pairs) {
        plan.slot_of.resize(n); // the inverse of segment_index
        for (uint32_t slot = 0; slot < n; ++slot) {
            plan.slot_of[b.segment_index[slot]] = slot;
        }
    }
    auto min_slot = [&](uint32_t i) { return lower_slot_pairs ? plan.slot_of[i] + 1 : 0u; };
    // With lower_slot_pairs, each node's end: one past the largest slot of
    // its subtree (children before their parents).
    HugeArray<uint32_t> subtree_end;
    if (lower_slot_pairs && b.node_count != 0) {
        subtree_end.resize(b.node_count);
        const HugeArray<uint32_t> order = nodes_parents_first(std::span(b.nodes, b.node_count));
        for (size_t k = order.size(); k-- > 0;) {
            const shared::BvhNode& node = b.nodes[order[k]];
            subtree_end[order[k]] = node.count != 0 ? node.first + node.count
                                                    : std::max(subtree_end[node.first], subtree_end[node.first + 1]);
        }
    }
    HugeArray<shared::BvhBox> boxes(n);
    HugeArray<float> extents;
    extents.reserve(n);
    for (size_t i = 0; i < n; ++i) {
        boxes[i] = shared::bvh_segment2d_box(glm::vec2(a[i].x0, a[i].y0), glm::vec2(a[i].x1, a[i].y1));
        const float e = std::max(boxes[i].hi.x - boxes[i].lo.x, boxes[i].hi.y - boxes[i].lo.y);
        if (e > 0.0f) {
            extents.push_back(e);
        }
    }
    float solo_extent = std::numeric_limits<float>::infinity();
    if (!extents.empty()) {
        std::nth_element(extents.begin(), extents.begin() + extents.size() / 2, extents.end());
        solo_extent = extents[extents.size() / 2] * solo_extent_ratio;
    }
    // A self query's BVH slot order, else the Morton order of the midpoints
    // (the boxes' centres).
    const HugeArray<uint32_t> order =
        self ? HugeArray<uint32_t>(b.segment_index, b.segment_index + n) : spatial_order(a, false, threads);

    HugeArray<uint32_t> grouped, solos;
    for (uint32_t i : order) {
        const float e = std::max(boxes[i].hi.x - boxes[i].lo.x, boxes[i].hi.y - boxes[i].lo.y);
        (e > solo_extent ? solos : grouped).push_back(i);
    }

    const size_t group_count = (grouped.size() + group_size - 1) / group_size;
    std::vector<PlannedList> group_lists;
    std::vector<std::vector<SlotRun>> group_runs;
    plan_lists(
        group_count, threads,
        [&](size_t g, std::vector<SlotRun>& runs) {
            shared::BvhBox box = boxes[grouped[g * group_size]];
            for (size_t k = g * group_size + 1; k < std::min(grouped.size(), (g + 1) * group_size); ++k) {
                box.lo = glm::min(box.lo, boxes[grouped[k]].lo);
                box.hi = glm::max(box.hi, boxes[grouped[k]].hi);
            }
            return collect_runs(b, &box, nullptr, min_slot(grouped[g * group_size]),
                                subtree_end.empty() ? nullptr : subtree_end.data(), loop_budget, runs);
        },
        group_lists, group_runs);

    plan.group_size = group_size;
    plan.position_index.reserve(n);
    plan.group_first_run.reserve(group_count + solos.size() + 1);
    for (size_t g = 0; g < group_count; ++g) {
        const size_t first = g * group_size;
        const size_t last = std::min(grouped.size(), first + group_size);
        if (!group_lists[g].fits) {
            solos.insert(solos.end(), grouped.begin() + first, grouped.begin() + last);
            continue;
        }
        plan.group_first_run.push_back(static_cast<uint32_t>(plan.runs.size()));
        const std::vector<SlotRun>& runs = group_runs[g / plan_chunk];
        plan.runs.insert(plan.runs.end(), runs.begin() + group_lists[g].first_run,
                         runs.begin() + group_lists[g].first_run + group_lists[g].run_count);
        plan.position_index.insert(plan.position_index.end(), grouped.begin() + first, grouped.begin() + last);
        plan.candidate_pairs += (last - first) * group_lists[g].slots;
    }
    // Only the last group may be short: a group that did not fit moved whole.
    plan.solo_first = static_cast<uint32_t>(plan.position_index.size());

    std::vector<PlannedList> solo_lists;
    std::vector<std::vector<SlotRun>> solo_runs;
    plan_lists(
        solos.size(), threads,
        [&](size_t k, std::vector<SlotRun>& runs) {
            return collect_runs(b, nullptr, &a[solos[k]], min_slot(solos[k]), nullptr, loop_budget, runs);
        },
        solo_lists, solo_runs);
    std::vector<uint32_t> on_host;
    for (size_t k = 0; k < solos.size(); ++k) {
        if (!solo_lists[k].fits) {
            on_host.push_back(solos[k]);
            continue;
        }
        plan.group_first_run.push_back(static_cast<uint32_t>(plan.runs.size()));
        const std::vector<SlotRun>& runs = solo_runs[k / plan_chunk];
        plan.runs.insert(plan.runs.end(), runs.begin() + solo_lists[k].first_run,
                         runs.begin() + solo_lists[k].first_run + solo_lists[k].run_count);
        plan.position_index.push_back(solos[k]);
        plan.candidate_pairs += solo_lists[k].slots;
    }
    plan.group_first_run.push_back(static_cast<uint32_t>(plan.runs.size()));
    plan.device_end = static_cast<uint32_t>(plan.position_index.size());
    plan.position_index.insert(plan.position_index.end(), on_host.begin(), on_host.end());

    plan.segments.resize(n);
    for (size_t p = 0; p < n; ++p) {
        plan.segments[p] = a[plan.position_index[p]];
    }
    return plan;
}

std::optional<Seg2DGroupPlan> plan_seg2d_groups_for(const Context::Impl& ctx, const Bvh2DView& b,
                                                    const Seg2DQuery& query, const QueryOptions& options, bool for_hits)
{
    const TilingLimits limits = device_tiling_limits(ctx, options);
    const uint64_t n_a = query.a.size();
    const uint64_t n_b = b_side(query).size();
    // At most half of llvmpipe's loop cap on every device (two passes);
    // options.max_traversal_steps lowers it (tests), never raises it.
    const uint64_t budget =
        std::min<uint64_t>(options.max_traversal_steps != 0 ? options.max_traversal_steps : default_max_b_per_dispatch,
                           default_max_b_per_dispatch);
    // A, B, the per-position arrays and one list's mask in one binding each
    // (the runs are checked once planned).
    if (std::max(n_a, n_b) * sizeof(Segment2D) > limits.max_binding_bytes ||
        (n_a + 1) * sizeof(uint32_t) > limits.max_binding_bytes ||
        (budget / 32 + 1) * sizeof(uint32_t) > limits.max_binding_bytes || n_a >= UINT32_MAX) {
        return std::nullopt;
    }
    const uint32_t group_size = std::clamp<uint32_t>(ctx.subgroup_size, 1, workgroup_size);
    Seg2DGroupPlan plan = plan_seg2d_groups(b, query.a, query.self, group_size, budget, 0, for_hits);
    if (plan.runs.size() * sizeof(SlotRun) > limits.max_binding_bytes ||
        plan.group_first_run.size() * sizeof(uint32_t) > limits.max_binding_bytes) {
        return std::nullopt;
    }
    return plan;
}

namespace {

GpuBuffer upload(Context::Impl& ctx, const void* data, uint64_t bytes)
{
    GpuBuffer buffer(ctx, std::max<uint64_t>(bytes, 16));
    if (bytes != 0) {
        std::memcpy(buffer.data(), data, bytes);
    }
    return buffer;
}

// What the kernel's binding 7 holds per device position: its A index, or
// with lower_slot_pairs its slot.
std::vector<uint32_t> position_keys(const Seg2DGroupPlan& plan)
{
    std::vector<uint32_t> keys(plan.position_index.begin(), plan.position_index.begin() + plan.device_end);
    if (plan.lower_slot_pairs) {
        for (uint32_t& k : keys) {
            k = plan.slot_of[k];
        }
    }
    return keys;
}

// The plan's buffers on the device and its dispatches.
class DeviceGroups {
public:
    DeviceGroups(Context::Impl& ctx, const Bvh2D& b, const Seg2DGroupPlan& plan)
        : ctx_(ctx),
          arena_(ctx),
          plan_(plan),
          a_(upload(ctx, plan.segments.data(), uint64_t(plan.device_end) * sizeof(Segment2D))),
          b_(upload(ctx, b.segments.data(), b.segments.size() * sizeof(Segment2D))),
          group_first_run_(upload(ctx, plan.group_first_run.data(), plan.group_first_run.size() * sizeof(uint32_t))),
          runs_(upload(ctx, plan.runs.data(), plan.runs.size() * sizeof(SlotRun))),
          slot_index_(upload(ctx, b.segment_index.data(), b.segment_index.size() * sizeof(uint32_t))),
          position_index_(upload(ctx, position_keys(plan).data(), uint64_t(plan.device_end) * sizeof(uint32_t)))
    {}

    // Runs `kernel` over device positions [first, last) with `per_position`
    // (binding 2) and `out` (binding 3; null for count) bound.
    void run(const PairKernel& kernel, uint64_t first, uint64_t last, VkDescriptorBufferInfo per_position,
             VkDescriptorBufferInfo out, uint32_t flags, const QueryOptions& options)
    {
        const TilingLimits limits = device_tiling_limits(ctx_, options);
        const uint64_t chunk = std::max<uint64_t>(1, limits.max_workgroups_x) * workgroup_size;
        // B and its slots' indices, bound whole, as texels where they fit
        // (of 16 bytes and of words), else as storage buffers.
        const PairKernel& k = kernel_for_texels(kernel, std::max(b_.size() / 16, slot_index_.size() / 4), limits);
        for (uint64_t begin = first; begin < last; begin += chunk) {
            shared::Seg2DGroupsDispatch pc{};
            pc.position_first = static_cast<uint32_t>(begin);
            pc.position_count = static_cast<uint32_t>(std::min<uint64_t>(chunk, last - begin));
            pc.flags = flags;
            pc.group_size = plan_.group_size;
            pc.solo_first = plan_.solo_first;
            std::array<VkDescriptorBufferInfo, binding_count> bindings{};
            bindings[0] = a_.range(0, a_.size());
            bindings[1] = b_.range(0, b_.size());
            bindings[2] = per_position;
            bindings[3] = out;
            bindings[4] = group_first_run_.range(0, group_first_run_.size());
            bindings[5] = runs_.range(0, runs_.size());
            bindings[6] = slot_index_.range(0, slot_index_.size());
            bindings[7] = position_index_.range(0, position_index_.size());
            submit_dispatch(ctx_, arena_, k, bindings, &pc, sizeof pc,
                            static_cast<uint32_t>((pc.position_count + workgroup_size - 1) / workgroup_size),
                            options.stats);
        }
    }

private:
    Context::Impl& ctx_;
    DescriptorArena arena_;
    const Seg2DGroupPlan& plan_;
    GpuBuffer a_, b_, group_first_run_, runs_, slot_index_, position_index_;
};

uint32_t query_flags(const Seg2DQuery& query, const Seg2DGroupPlan& plan)
{
    return (query.self ? shared::PAIR_FLAG_SELF : 0u) | (plan.lower_slot_pairs ? shared::PAIR_FLAG_LOWER_SLOT : 0u);
}

void begin_stats(const Context::Impl& ctx, const QueryOptions& options)
{
    if (options.stats != nullptr) {
        *options.stats = QueryStats{};
        options.stats->device_timed = ctx.timestamp_valid_bits != 0;
    }
}

// Counts by A index: the device's for its positions, the host's for the rest.
std::vector<uint32_t> counts_by_a(Context::Impl& ctx, DeviceGroups& device, const Bvh2D& b, const Seg2DGroupPlan& plan,
                                  const Seg2DQuery& query, const QueryOptions& options)
{
    GpuBuffer counts(ctx, std::max<uint64_t>(16, uint64_t(plan.device_end) * sizeof(uint32_t)));
    const PairKernel& kernel = seg2d_kernels(options.precision, ctx.float64, "seg2d count").groups_count;
    device.run(kernel, 0, plan.device_end, counts.range(0, counts.size()), VkDescriptorBufferInfo{},
               query_flags(query, plan), options);
    std::vector<uint32_t> by_a(query.a.size(), 0);
    const auto* c = counts.as<uint32_t>();
    for (uint32_t p = 0; p < plan.device_end; ++p) {
        by_a[plan.position_index[p]] = c[p];
    }
    const Bvh2DView view = view_of(b);
    for (size_t p = plan.device_end; p < plan.position_index.size(); ++p) {
        const uint32_t i = plan.position_index[p];
        by_a[i] = bvh2d_count(view, query.a[i], false, pair_filter(query, options, i, false));
    }
    return by_a;
}

} // namespace

std::vector<uint32_t> seg2d_groups_count(Context::Impl& ctx, const Bvh2D& b, const Seg2DGroupPlan& plan,
                                         const Seg2DQuery& query, const QueryOptions& options)
{
    begin_stats(ctx, options);
    std::lock_guard lock(ctx.query_mutex);
    const size_t messages_before = ctx.message_count();
    DeviceGroups device(ctx, b, plan);
    std::vector<uint32_t> counts = counts_by_a(ctx, device, b, plan, query, options);
    ctx.throw_if_new_messages(messages_before);
    if (options.progress) {
        options.progress(query.pair_count(), query.pair_count());
    }
    return counts;
}

namespace {

// The list position p takes: its group's, or its own from solo_first on.
uint32_t list_of(const Seg2DGroupPlan& plan, uint32_t p)
{
    return p < plan.solo_first ? p / plan.group_size
                               : (plan.solo_first + plan.group_size - 1) / plan.group_size + (p - plan.solo_first);
}

// Every hit of each device position as B indices in B order, from the mask
// kernel: hit_b[first[p], first[p + 1]) for position p.
struct PositionHits {
    HugeArray<uint64_t> first;
    HugeArray<uint32_t> hit_b;
};

PositionHits mask_hits(Context::Impl& ctx, DeviceGroups& device, const Bvh2D& b, const Seg2DGroupPlan& plan,
                       uint32_t flags, const QueryOptions& options)
{
    const uint32_t positions = plan.device_end;
    std::vector<uint64_t> list_slots(plan.group_first_run.size() - 1, 0);
    for (size_t g = 0; g + 1 < plan.group_first_run.size(); ++g) {
        for (uint32_t r = plan.group_first_run[g]; r < plan.group_first_run[g + 1]; ++r) {
            list_slots[g] += plan.runs[r].count;
        }
    }
    auto words_of = [&](uint32_t p) { return (list_slots[list_of(plan, p)] + 31) / 32; };

    // Chunks of positions whose words fit one binding.
    const TilingLimits limits = device_tiling_limits(ctx, options);
    const uint64_t word_capacity = std::max<uint64_t>(4, limits.max_binding_bytes / sizeof(uint32_t));
    GpuBuffer mask_first(ctx, std::max<uint64_t>(16, uint64_t(positions) * sizeof(uint32_t)));
    GpuBuffer mask;
    HugeArray<uint32_t> counts(positions, 0);
    std::vector<HugeArray<uint32_t>> chunk_masks;
    std::vector<std::pair<uint32_t, uint32_t>> chunks;
    PositionHits out;
    for (uint32_t begin = 0; begin < positions;) {
        uint32_t end = begin;
        uint64_t words = 0;
        auto* mf = mask_first.as<uint32_t>();
        while (end < positions && (end == begin || words + words_of(end) <= word_capacity)) {
            mf[end] = static_cast<uint32_t>(words); // within the chunk
            words += words_of(end);
            ++end;
        }
        if (words > word_capacity) {
            // plan_seg2d_groups_for keeps every list's bits within one binding.
            throw std::logic_error("a 2D group list's mask exceeds one storage binding");
        }
        if (mask.handle() == VK_NULL_HANDLE || mask.size() < words * sizeof(uint32_t)) {
            mask = GpuBuffer();
            mask = GpuBuffer(ctx, std::max<uint64_t>(16, words * sizeof(uint32_t)));
        }
        device.run(seg2d_kernels(options.precision, ctx.float64, "seg2d hits").groups_mask, begin, end,
                   mask_first.range(0, mask_first.size()),
                   mask.range(0, std::max<uint64_t>(16, words * sizeof(uint32_t))), flags, options);
        chunk_masks.emplace_back(mask.as<uint32_t>(), mask.as<uint32_t>() + words);
        chunks.emplace_back(begin, end);
        const uint32_t* m = chunk_masks.back().data();
        for (uint32_t p = begin; p < end; ++p) {
            uint32_t n = 0;
            for (uint64_t w = mf[p]; w < mf[p] + words_of(p); ++w) {
                n += static_cast<uint32_t>(__builtin_popcount(m[w]));
            }
            counts[p] = n;
        }
        begin = end;
    }

    out.first.assign(positions + 1, 0);
    for (uint32_t p = 0; p < positions; ++p) {
        out.first[p + 1] = out.first[p] + counts[p];
    }
    out.hit_b = huge_vector<uint32_t>(out.first[positions]);
    // Bits to B indices, in list order, then sorted: on every core.
    const auto* word_first_of = mask_first.as<uint32_t>();
    auto decode = [&](size_t chunk_index, uint32_t p) {
        const uint32_t* m = chunk_masks[chunk_index].data() + word_first_of[p];
        const uint32_t g = list_of(plan, p);
        const uint64_t words = words_of(p);
        uint32_t* to = out.hit_b.data() + out.first[p];
        uint32_t r = plan.group_first_run[g];
        uint64_t run_base = 0; // list index of run r's first slot
        for (uint64_t w = 0; w < words; ++w) {
            for (uint32_t bits = m[w]; bits != 0; bits &= bits - 1) {
                const uint64_t c = w * 32 + static_cast<uint64_t>(__builtin_ctz(bits));
                while (run_base + plan.runs[r].count <= c) {
                    run_base += plan.runs[r].count;
                    ++r;
                }
                *to++ = b.segment_index[plan.runs[r].first + (c - run_base)];
            }
        }
        if (!plan.lower_slot_pairs) {
            std::sort(out.hit_b.data() + out.first[p], to);
        }
    };
    parallel_steps(positions, 1024, [&](size_t k) {
        const uint32_t p = static_cast<uint32_t>(k);
        const size_t chunk_index =
            std::upper_bound(chunks.begin(), chunks.end(), std::make_pair(p, UINT32_MAX)) - chunks.begin() - 1;
        decode(chunk_index, p);
    });
    return out;
}

// The partners of A element i, which the host decides (past the device's
// loop budget), as the device would give them: its B indices in B order, or
// with lower_slot_pairs the elements in later slots that meet it, decided
// with the smaller index as A.
std::vector<uint32_t> host_partners(const Bvh2DView& view, const Seg2DGroupPlan& plan, const Seg2DQuery& query,
                                    const QueryOptions& options, uint32_t i, uint32_t slot)
{
    std::vector<uint32_t> partners;
    if (!plan.lower_slot_pairs) {
        std::vector<Hit2D> hits;
        bvh2d_hits(view, query.a[i], false, pair_filter(query, options, i, false), hits);
        for (const Hit2D& h : hits) {
            partners.push_back(h.b);
        }
        return partners;
    }
    struct LaterSlots {
        const Bvh2DView& view;
        std::span<const Segment2D> a;
        uint32_t i, slot;
        bool exact;
        std::vector<uint32_t>& partners;
        bool visit(shared::uint s)
        {
            const uint32_t j = view.segment_index[s];
            const Segment2D& p = a[std::min(i, j)];
            const Segment2D& q = a[std::max(i, j)];
            if (s > slot && shared::seg2d_meets(glm::vec2(p.x0, p.y0), glm::vec2(p.x1, p.y1), glm::vec2(q.x0, q.y0),
                                                glm::vec2(q.x1, q.y1), false, exact)) {
                partners.push_back(j);
            }
            return false;
        }
        float end() const { return shared::BVH_FAR; }
    };
    LaterSlots visitor{view, query.a, i, slot, options.precision == Precision::exact, partners};
    bvh_cpu::Walk<LaterSlots> walk{view.nodes, visitor};
    const Segment2D& s = query.a[i];
    const shared::BvhBox box = shared::bvh_segment2d_box(glm::vec2(s.x0, s.y0), glm::vec2(s.x1, s.y1));
    walk.bvh_overlap_traverse(box.lo, box.hi, view.node_count, std::numeric_limits<uint32_t>::max());
    return partners;
}

// Lists of values by key, filled from sources 0 .. count - 1, where
// pairs(s, emit) calls emit(key, value) for each pair of source s. Each
// list holds its values in source order (and in emit order within a
// source): the threads take consecutive shares of the sources, and thread
// t's entries of list k follow those of the threads before it.
struct KeyedLists {
    HugeArray<uint64_t> first;
    HugeArray<uint32_t> values;

    std::span<const uint32_t> of(size_t k) const { return {values.data() + first[k], values.data() + first[k + 1]}; }
};

template <class Pairs>
KeyedLists keyed_lists(size_t count, size_t keys, Pairs&& pairs)
{
    // At most 4 threads: each keeps 8 bytes per list.
    const unsigned threads = std::max(1u, std::min({cpu_threads(0), 4u, static_cast<unsigned>(count / 4096 + 1)}));
    auto share = [&](unsigned t) { return std::make_pair(count * t / threads, count * (t + 1) / threads); };
    std::vector<HugeArray<uint64_t>> next(threads, HugeArray<uint64_t>(keys, 0));
    run_threads(threads, [&](unsigned t) {
        const auto [begin, end] = share(t);
        for (size_t s = begin; s < end; ++s) {
            pairs(s, [&](uint32_t k, uint32_t) { ++next[t][k]; });
        }
    });
    KeyedLists out;
    out.first.assign(keys + 1, 0);
    for (size_t k = 0; k < keys; ++k) {
        uint64_t at = out.first[k];
        for (unsigned t = 0; t < threads; ++t) {
            const uint64_t n = next[t][k];
            next[t][k] = at;
            at += n;
        }
        out.first[k + 1] = at;
    }
    out.values = huge_vector<uint32_t>(out.first[keys]);
    run_threads(threads, [&](unsigned t) {
        const auto [begin, end] = share(t);
        for (size_t s = begin; s < end; ++s) {
            pairs(s, [&](uint32_t k, uint32_t v) { out.values[next[t][k]++] = v; });
        }
    });
    return out;
}

// Every A element's hits as B indices in B order: A i's are of(i). From
// each position's partners: the pair of position p's element i and partner
// j is A i's hit j, or with lower_slot_pairs the smaller index's hit with
// the larger. The latter come in no order; two stable passes (a radix sort)
// put them in B order without sorting each list: into lists by the larger
// index, holding the smaller, then, in the larger index's order, into lists
// by the smaller. (Lists by slot, whose writes stay near each other within
// a position, took longer in both passes: BENCHMARKS.md.)
KeyedLists element_hits(const Bvh2D& b, const Seg2DGroupPlan& plan, const PositionHits& device_hits,
                        const Seg2DQuery& query, const QueryOptions& options)
{
    const size_t n = query.a.size();
    const Bvh2DView view = view_of(b);
    std::vector<std::vector<uint32_t>> on_host(plan.position_index.size() - plan.device_end);
    for (size_t p = plan.device_end; p < plan.position_index.size(); ++p) {
        const uint32_t i = plan.position_index[p];
        on_host[p - plan.device_end] =
            host_partners(view, plan, query, options, i, plan.lower_slot_pairs ? plan.slot_of[i] : 0);
    }
    auto partners_of = [&](size_t p) -> std::span<const uint32_t> {
        if (p >= plan.device_end) {
            return on_host[p - plan.device_end];
        }
        return {device_hits.hit_b.data() + device_hits.first[p], device_hits.hit_b.data() + device_hits.first[p + 1]};
    };
    const size_t positions = plan.position_index.size();
    if (!plan.lower_slot_pairs) { // each position's partners came in B order
        return keyed_lists(positions, n, [&](size_t p, auto&& emit) {
            const uint32_t i = plan.position_index[p];
            for (uint32_t j : partners_of(p)) {
                emit(i, j);
            }
        });
    }
    const KeyedLists by_larger = keyed_lists(positions, n, [&](size_t p, auto&& emit) {
        const uint32_t i = plan.position_index[p];
        for (uint32_t j : partners_of(p)) {
            emit(std::max(i, j), std::min(i, j));
        }
    });
    return keyed_lists(n, n, [&](size_t larger, auto&& emit) {
        for (uint32_t smaller : by_larger.of(larger)) {
            emit(smaller, static_cast<uint32_t>(larger));
        }
    });
}

// Appends the settled finish's `n` records to `out` and returns the
// positions in `out` of those it left unsettled (SEG2D_KIND_UNSETTLED).
// The settled finish stores each record's start only: a settled record is
// a point, whose end is its start (seg2d_intersect_settled).
std::vector<size_t> append_settled(const shared::Hit2DRecord* records, uint64_t n, std::vector<Hit2D>& out)
{
    std::vector<size_t> unsettled;
    const auto* done = reinterpret_cast<const Hit2D*>(records); // the same layout (shared_types.hpp)
    constexpr uint64_t chunk = 1024;                            // scanned while in cache
    for (uint64_t begin = 0; begin < n; begin += chunk) {
        const size_t first = out.size();
        out.insert(out.end(), done + begin, done + std::min(n, begin + chunk));
        for (size_t k = first; k < out.size(); ++k) {
            Hit2D& h = out[k];
            if (static_cast<uint32_t>(h.kind) == shared::SEG2D_KIND_UNSETTLED) {
                unsettled.push_back(k);
            }
            h.t_end = h.t;
            h.u_end = h.u;
            h.x_end = h.x;
            h.y_end = h.y;
        }
    }
    return unsettled;
}

} // namespace

std::vector<Hit2D> seg2d_groups_hits(Context::Impl& ctx, const Bvh2D& b, const Seg2DGroupPlan& plan,
                                     const Seg2DQuery& query, const QueryOptions& options)
{
    begin_stats(ctx, options);
    std::lock_guard lock(ctx.query_mutex);
    const size_t messages_before = ctx.message_count();
    DeviceGroups device(ctx, b, plan);
    const PositionHits device_hits = mask_hits(ctx, device, b, plan, query_flags(query, plan), options);

    // Every element's range of the result: A i's hits are out[first[i], first[i + 1]).
    const size_t n = query.a.size();
    const Bvh2DView view = view_of(b);
    const KeyedLists element = element_hits(b, plan, device_hits, query, options);
    auto hits_of = [&](size_t i) { return element.of(i); };
    HugeArray<uint64_t> first(n + 1, 0);
    for (size_t i = 0; i < n; ++i) {
        first[i + 1] = first[i] + hits_of(i).size();
    }

    // seg2d.comp's finish kernel completes the records, with A and B in the
    // caller's order, in runs of A elements whose records fit one binding.
    const std::span<const Segment2D> b_elements = b_side(query);
    GpuBuffer a_all = upload(ctx, query.a.data(), n * sizeof(Segment2D));
    GpuBuffer b_all = upload(ctx, b_elements.data(), b_elements.size() * sizeof(Segment2D));
    const uint32_t a_count = static_cast<uint32_t>(n);
    const uint32_t b_count = static_cast<uint32_t>(b_elements.size());
    GpuBuffer a_total = upload(ctx, &a_count, sizeof a_count);
    GpuBuffer b_total = upload(ctx, &b_count, sizeof b_count);
    GpuBuffer unused_counter(ctx, sizeof(shared::HitCounter));
    GpuBuffer offsets(ctx, std::max<uint64_t>(16, n * sizeof(uint32_t)));
    GpuBuffer records;
    DescriptorArena arena(ctx);
    const TilingLimits limits = device_tiling_limits(ctx, options);
    // Records per finish dispatch: one binding's worth, at most
    // finish_staging_bytes, whose buffer every run reuses (a buffer of the
    // whole result would be faulted in besides the result itself).
    const uint64_t capacity = std::max<uint64_t>(
        1, std::min(limits.max_binding_bytes, finish_staging_bytes) / sizeof(shared::Hit2DRecord));
    std::vector<Hit2D> out;
    out.reserve(first[n]);
    advise_huge_pages(out.data(), out.capacity() * sizeof(Hit2D)); // faulting 4 KiB pages costs more than the copy
    for (size_t begin = 0; begin < n;) {
        size_t end = begin + 1; // an element with more hits than one binding holds is a run of its own
        while (end < n && first[end + 1] - first[begin] <= capacity) {
            ++end;
        }
        const uint64_t run_hits = first[end] - first[begin];
        if (run_hits > capacity) {
            bvh2d_hits(view, query.a[begin], false, pair_filter(query, options, begin, false), out);
        } else if (run_hits != 0) {
            if (records.handle() == VK_NULL_HANDLE || records.size() < run_hits * sizeof(shared::Hit2DRecord)) {
                records = GpuBuffer();
                records = GpuBuffer(ctx, run_hits * sizeof(shared::Hit2DRecord));
            }
            auto* rec = records.as<shared::Hit2DRecord>();
            auto* offset = offsets.as<uint32_t>();
            // Each record's A and B for the finish, on every core.
            parallel_steps(end - begin, 1024, [&](size_t k) {
                const size_t i = begin + k;
                offset[i] = static_cast<uint32_t>(first[i] - first[begin]);
                const std::span<const uint32_t> hit_b = hits_of(i);
                for (size_t h = 0; h < hit_b.size(); ++h) {
                    rec[offset[i] + h].a = static_cast<uint32_t>(i);
                    rec[offset[i] + h].b = hit_b[h];
                }
            });
            // The finish of records[0, count) (their A and B in place), with
            // `kernel`: every record's A index is read from it.
            auto finish = [&](const PairKernel& kernel, uint64_t count) {
                shared::PairDispatch pc{};
                pc.a_begin = static_cast<uint32_t>(begin); // offset[begin] == 0
                pc.a_count = static_cast<uint32_t>(end);
                pc.b_count = b_count;
                pc.out_capacity = static_cast<uint32_t>(count);
                pc.flags = shared::PAIR_FLAG_OWNER_IN_RECORD;
                std::array<VkDescriptorBufferInfo, pair_binding_count> bindings{};
                bindings[bind_a] = a_all.range(0, a_all.size());
                bindings[bind_b] = b_all.range(0, b_all.size());
                bindings[bind_per_a] = offsets.range(0, offsets.size());
                bindings[bind_out] = records.range(0, count * sizeof(shared::Hit2DRecord));
                bindings[bind_a_count] = a_total.range(0, sizeof(uint32_t));
                bindings[bind_b_count] = b_total.range(0, sizeof(uint32_t));
                bindings[bind_counter] = unused_counter.range(0, unused_counter.size());
                submit_dispatch(ctx, arena, kernel, bindings, &pc, sizeof pc, finish_groups, options.stats);
            };
            const Seg2DKernels& kernels = seg2d_kernels(options.precision, ctx.float64, "seg2d hits");
            finish(kernels.finish_settled, run_hits);
            // The records the settled finish left (touches, overlaps, pairs
            // within exact precision's filter bound), gathered to the
            // buffer's front and completed by the whole finish, on the
            // device as every other record.
            const std::vector<size_t> unsettled = append_settled(rec, run_hits, out);
            if (!unsettled.empty()) {
                for (size_t k = 0; k < unsettled.size(); ++k) {
                    rec[k].a = out[unsettled[k]].a;
                    rec[k].b = out[unsettled[k]].b;
                }
                finish(kernels.finish, unsettled.size());
                for (size_t k = 0; k < unsettled.size(); ++k) {
                    out[unsettled[k]] = to_public(rec[k]);
                }
            }
        }
        if (options.progress) {
            options.progress(query.pair_count() / n * end, query.pair_count());
        }
        begin = end;
    }
    ctx.throw_if_new_messages(messages_before);
    return out;
}

} // namespace vkisect::detail
