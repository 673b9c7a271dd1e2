// Queries through a host-built BVH held in device buffers, one query element
// (a 3D segment, a 2D segment, a ray) per invocation: the 3D scene
// (shaders/segtri_bvh.comp) and the 2D broad phase (shaders/seg2d_bvh.comp)
// both run through it. The kernels share one binding layout:
//   0 query elements of the dispatch, 1 primitives in slot order,
//   2 per-element results (fill: the offsets, one more than the elements),
//   3 hit records (fill), 4 nodes, 5 each slot's index in the caller's
//   array, 6 the number of query elements (a uint; UINT32_MAX here)
// and BvhDispatch push constants. Elements go in chunks that fit one binding
// and one dispatch. An element the device left BVH_UNFINISHED (llvmpipe's
// loop cap) or with more hits than one binding holds is the caller's to
// finish on the host.
#pragma once

#include "bvh_build.hpp"
#include "context_impl.hpp"
#include "gpu_buffer.hpp"
#include "pair_gpu.hpp"

#include <vkisect/query_options.hpp>

#include <cstdint>
#include <functional>
#include <vector>

namespace vkisect::detail {

// The elements of one query: `count` records of `bytes` each, tightly packed.
struct BvhQueryElements {
    const void* data = nullptr;
    uint64_t count = 0;
    uint64_t bytes = 0;
    uint32_t flags = 0; // PAIR_FLAG_A_RAYS, PAIR_FLAG_SELF
};

class BvhDeviceQueries {
public:
    // Uploads the BVH: `nodes` (node_count BvhNode), the primitives in slot
    // order (primitive_count of primitive_bytes) and each slot's index; with
    // null pointers, allocates them for a build on the device instead.
    // Throws Error(invalid_input) if the primitives or the nodes do not fit
    // one storage binding; `what` names the primitives in that message.
    // The kernels read them as texel buffers where they fit (texels()),
    // else as storage buffers (PairKernel::storage_twin).
    BvhDeviceQueries(Context::Impl& ctx, const void* nodes, uint64_t node_count, const void* primitives,
                     uint64_t primitive_count, uint64_t primitive_bytes, const uint32_t* slot_index, const char* what);

    // Runs a per-element kernel chunk by chunk; on_chunk(first, n, records)
    // receives each chunk's records (record_bytes each). Resets and fills
    // options.stats; progress counts an element as its pairs with every
    // primitive decided.
    void per_element(const BvhQueryElements& q, const PairKernel& kernel, uint64_t record_bytes,
                     const std::function<void(uint64_t first, uint64_t n, const void* records)>& on_chunk,
                     const QueryOptions& options);

    // Every hit: the count kernel, then per run of elements whose hits fit
    // one binding their offsets and the fill kernel. For each element in
    // order, on_element(i, on_device, records, n) receives its n records (in traversal
    // order) with on_device true; with on_device false the device did not
    // finish it, or it has more hits than one binding holds, and the caller
    // finds its hits on the host.
    void hits(const BvhQueryElements& q, const PairKernel& count_kernel, const PairKernel& fill_kernel,
              uint64_t record_bytes,
              const std::function<void(uint64_t i, bool on_device, const void* records, uint64_t n)>& on_element,
              const QueryOptions& options);

    // Node steps an element may take on this device before it is left
    // BVH_UNFINISHED: 8000 on CPU devices (llvmpipe's loop cap), unbounded
    // on others; options.max_traversal_steps overrides it.
    uint32_t step_budget() const { return step_budget_; }
    // The most texels one of the BVH's buffers holds, read as texels.
    uint64_t texels() const { return texels_; }

    uint32_t node_count() const { return node_count_; }
    uint64_t primitive_count() const { return primitive_count_; }
    GpuBuffer& nodes() { return nodes_; }
    GpuBuffer& primitives() { return primitives_; }
    GpuBuffer& slot_index() { return index_; }

private:
    uint64_t chunk_elements(const TilingLimits& limits) const;
    shared::BvhDispatch push_constants(const BvhQueryElements& q, uint64_t first, uint64_t n,
                                       const QueryOptions& options) const;
    void upload_elements(const BvhQueryElements& q, uint64_t first, uint64_t n);
    void dispatch(const PairKernel& kernel, const shared::BvhDispatch& pc, uint64_t element_bytes,
                  uint64_t per_element_bytes, uint64_t hit_bytes, const QueryOptions& options);

    Context::Impl& ctx_;
    DescriptorArena arena_;
    GpuBuffer nodes_, primitives_, index_;
    GpuBuffer no_limit_; // binding 6: UINT32_MAX
    uint32_t node_count_ = 0;
    uint64_t primitive_count_ = 0;
    uint32_t step_budget_ = 0;
    uint64_t texels_ = 0;
    // Query buffers, kept and grown for later queries (used under the query mutex).
    GpuBuffer elements_, per_element_, hits_;
};

} // namespace vkisect::detail
