// Every compiled kernel and its context pipeline slot, for the host API
// backends and the Recorder alike. The kernels have internal linkage, as the
// SPIR-V arrays of the generated headers do: an inline (external) variable
// referring to a translation unit's own array would be an ODR violation (the
// asan-ubsan build's linker discarded the arrays it referred to).
#pragma once

#include "pair_gpu.hpp"

#include <vkisect/error.hpp>
#include <vkisect/query_options.hpp>

#include <bvh_refit_gather_spv.h>
#include <bvh_refit_level_spv.h>
#include <hit_scan_spv.h>
#include <lbvh_bounds_spv.h>
#include <lbvh_box_level_spv.h>
#include <lbvh_fit_spv.h>
#include <lbvh_hierarchy_spv.h>
#include <lbvh_leaves_spv.h>
#include <lbvh_morton_spv.h>
#include <lbvh_sort_count_spv.h>
#include <lbvh_sort_scan_spv.h>
#include <lbvh_sort_scatter_spv.h>
#include <seg2d_bvh_closest_float_spv.h>
#include <seg2d_bvh_closest_float_storage_spv.h>
#include <seg2d_bvh_closest_spv.h>
#include <seg2d_bvh_closest_storage_spv.h>
#include <seg2d_bvh_count_float_spv.h>
#include <seg2d_bvh_count_float_storage_spv.h>
#include <seg2d_bvh_count_spv.h>
#include <seg2d_bvh_count_storage_spv.h>
#include <seg2d_bvh_fill_float_spv.h>
#include <seg2d_bvh_fill_float_storage_spv.h>
#include <seg2d_bvh_fill_spv.h>
#include <seg2d_bvh_fill_storage_spv.h>
#include <seg2d_closest_float_spv.h>
#include <seg2d_closest_spv.h>
#include <seg2d_count_float_spv.h>
#include <seg2d_count_spv.h>
#include <seg2d_fill_float_spv.h>
#include <seg2d_fill_spv.h>
#include <seg2d_finish_float_spv.h>
#include <seg2d_finish_settled_float_spv.h>
#include <seg2d_finish_settled_spv.h>
#include <seg2d_finish_spv.h>
#include <seg2d_groups_count_float_spv.h>
#include <seg2d_groups_count_float_storage_spv.h>
#include <seg2d_groups_count_spv.h>
#include <seg2d_groups_count_storage_spv.h>
#include <seg2d_groups_mask_float_spv.h>
#include <seg2d_groups_mask_float_storage_spv.h>
#include <seg2d_groups_mask_spv.h>
#include <seg2d_groups_mask_storage_spv.h>
#include <seg2d_pairs_float_spv.h>
#include <seg2d_pairs_spv.h>
#include <segtri_any_float_spv.h>
#include <segtri_any_spv.h>
#include <segtri_bvh_any_float_spv.h>
#include <segtri_bvh_any_float_storage_spv.h>
#include <segtri_bvh_any_spv.h>
#include <segtri_bvh_any_storage_spv.h>
#include <segtri_bvh_closest_float_spv.h>
#include <segtri_bvh_closest_float_storage_spv.h>
#include <segtri_bvh_closest_spv.h>
#include <segtri_bvh_closest_storage_spv.h>
#include <segtri_bvh_count_float_spv.h>
#include <segtri_bvh_count_float_storage_spv.h>
#include <segtri_bvh_count_spv.h>
#include <segtri_bvh_count_storage_spv.h>
#include <segtri_bvh_fill_float_spv.h>
#include <segtri_bvh_fill_float_storage_spv.h>
#include <segtri_bvh_fill_spv.h>
#include <segtri_bvh_fill_storage_spv.h>
#include <segtri_closest_float_spv.h>
#include <segtri_closest_spv.h>
#include <segtri_count_float_spv.h>
#include <segtri_count_spv.h>
#include <segtri_fill_float_spv.h>
#include <segtri_fill_spv.h>
#include <segtri_finish_float_spv.h>
#include <segtri_finish_spv.h>
#include <segtri_pairs_float_spv.h>
#include <segtri_pairs_spv.h>

namespace vkisect::detail {

// A elements per invocation of the kernels that hold several: the count
// kernels' and the others' (SEG2D_A_PER_INVOCATION, SEGTRI_A_PER_INVOCATION
// of each kernel; set in host/CMakeLists.txt).
inline constexpr uint32_t seg2d_count_a_per_invocation = VKISECT_SEG2D_COUNT_A_PER_INVOCATION;
inline constexpr uint32_t seg2d_a_per_invocation = VKISECT_SEG2D_A_PER_INVOCATION;
inline constexpr uint32_t segtri_count_a_per_invocation = VKISECT_SEGTRI_COUNT_A_PER_INVOCATION;
inline constexpr uint32_t segtri_a_per_invocation = VKISECT_SEGTRI_A_PER_INVOCATION;
// Mesa 22.3's llvmpipe returned wrong counts for a kernel holding 40 or more
// A elements per invocation in a private array, with spirv-val and the
// validation layer silent; the GPU tests compare every kernel with the C++
// reference at the values built.
constexpr bool below_mesa_22_3_miscompile(uint32_t per_invocation)
{
    return per_invocation >= 1 && per_invocation < 40;
}
static_assert(below_mesa_22_3_miscompile(seg2d_count_a_per_invocation), "see the Mesa 22.3 note above");
static_assert(below_mesa_22_3_miscompile(seg2d_a_per_invocation), "see the Mesa 22.3 note above");
static_assert(below_mesa_22_3_miscompile(segtri_count_a_per_invocation), "see the Mesa 22.3 note above");
static_assert(below_mesa_22_3_miscompile(segtri_a_per_invocation), "see the Mesa 22.3 note above");
// The pass kernels' second pass flags an invocation's segments in the bits
// of one uint (shaders/seg2d.comp, shaders/segtri.comp).
static_assert(seg2d_count_a_per_invocation <= 32 && seg2d_a_per_invocation <= 32 && segtri_count_a_per_invocation <= 32 &&
                  segtri_a_per_invocation <= 32,
              "at most 32 elements per invocation");

// Workgroups of the finish kernels: a grid of 65536 invocations that steps
// through the stored hits (shaders/common/hit_finish.glsl).
inline constexpr uint32_t finish_groups = 1024;

// The pass kernels' loop iterations per B element (PairKernel::b_iterations,
// shaders/seg2d.comp, shaders/segtri.comp): pass 1, then pass 2 for each of
// an invocation's K segments.
constexpr uint32_t seg2d_count_passes = 1 + seg2d_count_a_per_invocation;
constexpr uint32_t seg2d_passes = 1 + seg2d_a_per_invocation;
constexpr uint32_t segtri_count_passes = 1 + segtri_count_a_per_invocation;
constexpr uint32_t segtri_passes = 1 + segtri_a_per_invocation;
constexpr uint32_t segtri_count_group = 64 * segtri_count_a_per_invocation; // segments a workgroup holds
constexpr uint32_t segtri_group = 64 * segtri_a_per_invocation;

const PairKernel seg2d_count_kernel{0, seg2d_count_spv, 64 * seg2d_count_a_per_invocation, 0, true, seg2d_count_passes};
const PairKernel seg2d_fill_kernel{1, seg2d_fill_spv, 64 * seg2d_a_per_invocation, 0, false, seg2d_passes};
const PairKernel seg2d_pairs_kernel{2, seg2d_pairs_spv};
const PairKernel segtri_count_kernel{3, segtri_count_spv, segtri_count_group, 0, true, segtri_count_passes};
const PairKernel segtri_fill_kernel{4, segtri_fill_spv, segtri_group, 0, false, segtri_passes};
const PairKernel segtri_pairs_kernel{5, segtri_pairs_spv};
const PairKernel segtri_closest_kernel{6, segtri_closest_spv, segtri_group, 0, false, segtri_passes};
const PairKernel segtri_any_kernel{7, segtri_any_spv, segtri_group, 0, true, segtri_passes};
const PairKernel hit_scan_kernel{8, hit_scan_spv, 64, 1};
const PairKernel seg2d_finish_kernel{9, seg2d_finish_spv, 64, finish_groups};
const PairKernel segtri_finish_kernel{10, segtri_finish_spv, 64, finish_groups};

// The BVH kernels (shaders/segtri_bvh.comp, shaders/seg2d_bvh.comp) read
// their BVH's buffers (BvhDeviceQueries, host/src/bvh_gpu.hpp) as texel
// buffers: the nodes (binding 4) of two 16-byte texels each, the slots'
// indices (5) of words, the primitives (1) of words (triangles, 9 each) or
// of 16-byte texels (2D segments, one each). Each has a storage twin
// (VKISECT_STORAGE_READS, pipeline ids from 54) for buffers past the
// device's maxTexelBufferElements.
constexpr PairKernel bvh_kernel(uint32_t pipeline_id, std::span<const uint32_t> spirv, bool primitive_words,
                                const PairKernel& storage_twin)
{
    return PairKernel{.pipeline_id = pipeline_id,
                      .spirv = spirv,
                      .texel_bindings = (1u << 4) | (primitive_words ? 0u : 1u << 1),
                      .word_texel_bindings = (1u << 5) | (primitive_words ? 1u << 1 : 0u),
                      .storage_twin = &storage_twin};
}

// The scene kernels (shaders/segtri_bvh.comp): one segment per invocation,
// bindings of their own (seven), BvhDispatch push constants; dispatched
// through record_dispatch.
const PairKernel segtri_bvh_closest_storage_kernel{54, segtri_bvh_closest_storage_spv};
const PairKernel segtri_bvh_closest_kernel =
    bvh_kernel(11, segtri_bvh_closest_spv, true, segtri_bvh_closest_storage_kernel);
const PairKernel segtri_bvh_any_storage_kernel{56, segtri_bvh_any_storage_spv};
const PairKernel segtri_bvh_any_kernel = bvh_kernel(12, segtri_bvh_any_spv, true, segtri_bvh_any_storage_kernel);
const PairKernel segtri_bvh_count_storage_kernel{58, segtri_bvh_count_storage_spv};
const PairKernel segtri_bvh_count_kernel = bvh_kernel(13, segtri_bvh_count_spv, true, segtri_bvh_count_storage_kernel);
const PairKernel segtri_bvh_fill_storage_kernel{60, segtri_bvh_fill_storage_spv};
const PairKernel segtri_bvh_fill_kernel = bvh_kernel(14, segtri_bvh_fill_spv, true, segtri_bvh_fill_storage_kernel);
// The scene's device refit (shaders/bvh_refit.comp), BvhRefitDispatch push constants.
const PairKernel bvh_refit_gather_kernel{15, bvh_refit_gather_spv};
const PairKernel bvh_refit_level_kernel{16, bvh_refit_level_spv};

// 2D closest, all pairs (shaders/seg2d.comp): one A element per invocation.
const PairKernel seg2d_closest_kernel{17, seg2d_closest_spv};
// The 2D broad phase (shaders/seg2d_bvh.comp), as the scene kernels.
const PairKernel seg2d_bvh_closest_storage_kernel{62, seg2d_bvh_closest_storage_spv};
const PairKernel seg2d_bvh_closest_kernel =
    bvh_kernel(18, seg2d_bvh_closest_spv, false, seg2d_bvh_closest_storage_kernel);
const PairKernel seg2d_bvh_count_storage_kernel{64, seg2d_bvh_count_storage_spv};
const PairKernel seg2d_bvh_count_kernel = bvh_kernel(19, seg2d_bvh_count_spv, false, seg2d_bvh_count_storage_kernel);
const PairKernel seg2d_bvh_fill_storage_kernel{66, seg2d_bvh_fill_storage_spv};
const PairKernel seg2d_bvh_fill_kernel = bvh_kernel(20, seg2d_bvh_fill_spv, false, seg2d_bvh_fill_storage_kernel);
// The 2D broad phase by groups (shaders/seg2d_groups.comp), Seg2DGroupsDispatch push constants;
// B in slot order (binding 1) and the slots' B indices (6) are texel buffers
// of 16-byte texels and of words; storage twins as the BVH kernels'.
constexpr PairKernel groups_kernel(uint32_t pipeline_id, std::span<const uint32_t> spirv,
                                   const PairKernel& storage_twin)
{
    return PairKernel{.pipeline_id = pipeline_id,
                      .spirv = spirv,
                      .texel_bindings = 1u << 1,
                      .word_texel_bindings = 1u << 6,
                      .storage_twin = &storage_twin};
}
const PairKernel seg2d_groups_count_storage_kernel{68, seg2d_groups_count_storage_spv};
const PairKernel seg2d_groups_count_kernel =
    groups_kernel(30, seg2d_groups_count_spv, seg2d_groups_count_storage_kernel);
const PairKernel seg2d_groups_mask_storage_kernel{70, seg2d_groups_mask_storage_spv};
const PairKernel seg2d_groups_mask_kernel = groups_kernel(31, seg2d_groups_mask_spv, seg2d_groups_mask_storage_kernel);

// The scene's device build (shaders/lbvh_build.comp), LbvhDispatch push constants.
const PairKernel lbvh_bounds_kernel{21, lbvh_bounds_spv};
const PairKernel lbvh_morton_kernel{22, lbvh_morton_spv};
const PairKernel lbvh_sort_count_kernel{23, lbvh_sort_count_spv};
const PairKernel lbvh_sort_scan_kernel{24, lbvh_sort_scan_spv};
const PairKernel lbvh_sort_scatter_kernel{25, lbvh_sort_scatter_spv};
const PairKernel lbvh_hierarchy_kernel{26, lbvh_hierarchy_spv};
const PairKernel lbvh_leaves_kernel{27, lbvh_leaves_spv};
const PairKernel lbvh_box_level_kernel{28, lbvh_box_level_spv};
const PairKernel lbvh_fit_kernel{29, lbvh_fit_spv};

const HitKernels segtri_hit_kernels{segtri_count_kernel, segtri_fill_kernel, segtri_finish_kernel};

// The 2D kernels in float precision (SEG2D_PRECISION_FLOAT): the same
// sources without the exact stage.
const PairKernel seg2d_count_float_kernel{32, seg2d_count_float_spv, 64 * seg2d_count_a_per_invocation, 0, true,
                                           seg2d_count_passes};
const PairKernel seg2d_fill_float_kernel{33, seg2d_fill_float_spv, 64 * seg2d_a_per_invocation, 0, false, seg2d_passes};
const PairKernel seg2d_pairs_float_kernel{34, seg2d_pairs_float_spv};
const PairKernel seg2d_finish_float_kernel{35, seg2d_finish_float_spv, 64, finish_groups};
const PairKernel seg2d_closest_float_kernel{36, seg2d_closest_float_spv};
const PairKernel seg2d_bvh_closest_float_storage_kernel{63, seg2d_bvh_closest_float_storage_spv};
const PairKernel seg2d_bvh_closest_float_kernel =
    bvh_kernel(37, seg2d_bvh_closest_float_spv, false, seg2d_bvh_closest_float_storage_kernel);
const PairKernel seg2d_bvh_count_float_storage_kernel{65, seg2d_bvh_count_float_storage_spv};
const PairKernel seg2d_bvh_count_float_kernel =
    bvh_kernel(38, seg2d_bvh_count_float_spv, false, seg2d_bvh_count_float_storage_kernel);
const PairKernel seg2d_bvh_fill_float_storage_kernel{67, seg2d_bvh_fill_float_storage_spv};
const PairKernel seg2d_bvh_fill_float_kernel =
    bvh_kernel(39, seg2d_bvh_fill_float_spv, false, seg2d_bvh_fill_float_storage_kernel);
const PairKernel seg2d_groups_count_float_storage_kernel{69, seg2d_groups_count_float_storage_spv};
const PairKernel seg2d_groups_count_float_kernel =
    groups_kernel(40, seg2d_groups_count_float_spv, seg2d_groups_count_float_storage_kernel);
const PairKernel seg2d_groups_mask_float_storage_kernel{71, seg2d_groups_mask_float_storage_spv};
const PairKernel seg2d_groups_mask_float_kernel =
    groups_kernel(41, seg2d_groups_mask_float_spv, seg2d_groups_mask_float_storage_kernel);
// The 2D finish of the broad phase by groups (SEG2D_FINISH_SETTLED): records
// it cannot settle without a branch are left for a second dispatch of `finish`;
// it stores only each record's kind and start, the host the rest, and reads
// each record's A and B as the host prefilled them (PAIR_FLAG_OWNER_IN_RECORD).
const PairKernel seg2d_finish_settled_kernel{52, seg2d_finish_settled_spv, 64, finish_groups};
const PairKernel seg2d_finish_settled_float_kernel{53, seg2d_finish_settled_float_spv, 64, finish_groups};

// Every 2D kernel of one precision (QueryOptions::precision).
struct Seg2DKernels {
    const PairKernel& count;
    const PairKernel& fill;
    const PairKernel& finish;
    const PairKernel& pairs;
    const PairKernel& closest;
    const PairKernel& bvh_closest;
    const PairKernel& bvh_count;
    const PairKernel& bvh_fill;
    const PairKernel& groups_count;
    const PairKernel& groups_mask;
    const PairKernel& finish_settled;
    HitKernels hits;
};

const Seg2DKernels seg2d_exact_kernels{
    seg2d_count_kernel,          seg2d_fill_kernel,
    seg2d_finish_kernel,         seg2d_pairs_kernel,
    seg2d_closest_kernel,        seg2d_bvh_closest_kernel,
    seg2d_bvh_count_kernel,      seg2d_bvh_fill_kernel,
    seg2d_groups_count_kernel,   seg2d_groups_mask_kernel,
    seg2d_finish_settled_kernel, {seg2d_count_kernel, seg2d_fill_kernel, seg2d_finish_kernel}};
const Seg2DKernels seg2d_float_kernels{
    seg2d_count_float_kernel,          seg2d_fill_float_kernel,
    seg2d_finish_float_kernel,         seg2d_pairs_float_kernel,
    seg2d_closest_float_kernel,        seg2d_bvh_closest_float_kernel,
    seg2d_bvh_count_float_kernel,      seg2d_bvh_fill_float_kernel,
    seg2d_groups_count_float_kernel,   seg2d_groups_mask_float_kernel,
    seg2d_finish_settled_float_kernel, {seg2d_count_float_kernel, seg2d_fill_float_kernel, seg2d_finish_float_kernel}};

// Exact precision needs shaderFloat64 (enabled on the VkDevice): without it
// a query is refused with ErrorCode::unsupported_feature. `what` names it.
static inline void require_exact_support(Precision precision, bool device_float64, const char* what)
{
    if (precision == Precision::exact && !device_float64) {
        throw Error(ErrorCode::unsupported_feature,
                    std::string(what) +
                        ": exact precision needs shaderFloat64, which this device lacks (or a lent device was "
                        "created without); use Precision::float32 (vkisect --precision float) or the CPU backend");
    }
}

// The 2D kernels of `precision` on a device with or without shaderFloat64
// (require_exact_support).
static inline const Seg2DKernels& seg2d_kernels(Precision precision, bool device_float64, const char* what)
{
    require_exact_support(precision, device_float64, what);
    return precision == Precision::float32 ? seg2d_float_kernels : seg2d_exact_kernels;
}

// The 3D kernels in float precision (without SEGTRI_PRECISION_EXACT).
const PairKernel segtri_count_float_kernel{42, segtri_count_float_spv, segtri_count_group, 0, true,
                                           segtri_count_passes};
const PairKernel segtri_fill_float_kernel{43, segtri_fill_float_spv, segtri_group, 0, false, segtri_passes};
const PairKernel segtri_pairs_float_kernel{44, segtri_pairs_float_spv};
const PairKernel segtri_closest_float_kernel{45, segtri_closest_float_spv, segtri_group, 0, false, segtri_passes};
const PairKernel segtri_any_float_kernel{46, segtri_any_float_spv, segtri_group, 0, true, segtri_passes};
const PairKernel segtri_finish_float_kernel{47, segtri_finish_float_spv, 64, finish_groups};
const PairKernel segtri_bvh_closest_float_storage_kernel{55, segtri_bvh_closest_float_storage_spv};
const PairKernel segtri_bvh_closest_float_kernel =
    bvh_kernel(48, segtri_bvh_closest_float_spv, true, segtri_bvh_closest_float_storage_kernel);
const PairKernel segtri_bvh_any_float_storage_kernel{57, segtri_bvh_any_float_storage_spv};
const PairKernel segtri_bvh_any_float_kernel =
    bvh_kernel(49, segtri_bvh_any_float_spv, true, segtri_bvh_any_float_storage_kernel);
const PairKernel segtri_bvh_count_float_storage_kernel{59, segtri_bvh_count_float_storage_spv};
const PairKernel segtri_bvh_count_float_kernel =
    bvh_kernel(50, segtri_bvh_count_float_spv, true, segtri_bvh_count_float_storage_kernel);
const PairKernel segtri_bvh_fill_float_storage_kernel{61, segtri_bvh_fill_float_storage_spv};
const PairKernel segtri_bvh_fill_float_kernel =
    bvh_kernel(51, segtri_bvh_fill_float_spv, true, segtri_bvh_fill_float_storage_kernel);

// Every 3D kernel of one precision.
struct SegTriKernels {
    const PairKernel& count;
    const PairKernel& pairs;
    const PairKernel& closest;
    const PairKernel& any;
    const PairKernel& bvh_closest;
    const PairKernel& bvh_any;
    const PairKernel& bvh_count;
    const PairKernel& bvh_fill;
    HitKernels hits;
};

const SegTriKernels segtri_exact_kernels{segtri_count_kernel,     segtri_pairs_kernel,       segtri_closest_kernel,
                                         segtri_any_kernel,       segtri_bvh_closest_kernel, segtri_bvh_any_kernel,
                                         segtri_bvh_count_kernel, segtri_bvh_fill_kernel,    segtri_hit_kernels};
const SegTriKernels segtri_float_kernels{
    segtri_count_float_kernel,
    segtri_pairs_float_kernel,
    segtri_closest_float_kernel,
    segtri_any_float_kernel,
    segtri_bvh_closest_float_kernel,
    segtri_bvh_any_float_kernel,
    segtri_bvh_count_float_kernel,
    segtri_bvh_fill_float_kernel,
    {segtri_count_float_kernel, segtri_fill_float_kernel, segtri_finish_float_kernel}};

// The 3D kernels of `precision`. Exact precision needs no shaderFloat64:
// the kernels decide what the filter decides and leave the rest to the host
// (SEGTRI_KIND_UNDECIDED, shaders/common/segtri.glsl).
static inline const SegTriKernels& segtri_kernels(Precision precision)
{
    return precision == Precision::float32 ? segtri_float_kernels : segtri_exact_kernels;
}

} // namespace vkisect::detail
