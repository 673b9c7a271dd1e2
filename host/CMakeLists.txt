add_library(vkisect
  src/bvh_build.cpp
  src/bvh_gpu.cpp
  src/bvh_wide.cpp
  src/lbvh_build.cpp
  src/context.cpp
  src/error.cpp
  src/gpu_buffer.cpp
  src/huge_pages.cpp
  src/input_validation.cpp
  src/pair_gpu.cpp
  src/pair_tiling.cpp
  src/record.cpp
  src/seg2d.cpp
  src/seg2d_cpu.cpp
  src/seg2d_gpu.cpp
  src/seg2d_groups.cpp
  src/segtri.cpp
  src/segtri_cpu.cpp
  src/segtri_gpu.cpp
  src/spatial_order.cpp
  src/segtri_scene.cpp
  src/segtri_scene_cpu.cpp
  src/segtri_scene_gpu.cpp
  src/version.cpp
  src/vulkan_functions.cpp)
add_library(vkisect::vkisect ALIAS vkisect)
target_include_directories(vkisect
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${VKISECT_SHADER_DIR})
# The public headers need C++20 (std::span): a consumer that sets no standard,
# or an older one, gets it from the target.
target_compile_features(vkisect PUBLIC cxx_std_20)
# GLM (header-only) and the warning flags only compile vkisect itself: as
# BUILD_INTERFACE they stay out of the installed package, where a static
# vkisect would otherwise list them as $<LINK_ONLY:...> link dependencies.
# Threads is a real link dependency (vkisectConfig.cmake finds it).
target_link_libraries(vkisect PUBLIC Vulkan::Vulkan
  PRIVATE $<BUILD_INTERFACE:glm::glm> Threads::Threads $<BUILD_INTERFACE:vkisect_build_flags>)
# Every Vulkan call goes through the context's function table.
target_compile_definitions(vkisect PRIVATE VK_NO_PROTOTYPES)
set_target_properties(vkisect PROPERTIES POSITION_INDEPENDENT_CODE ON
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
# vkisect::version() (src/version.cpp) is the project's VERSION; only that
# file recompiles when it changes.
set_source_files_properties(src/version.cpp PROPERTIES COMPILE_DEFINITIONS "VKISECT_VERSION=\"${PROJECT_VERSION}\"")

# A elements each invocation of the count, fill, closest and any kernels holds
# in registers (BENCHMARKS.md: the variants measured). The 2D count kernel,
# also the first pass of every 2D hits query, holds 32: the fastest measured
# on lavapipe, at 256 and at 512 bits. The others hold 16: at 32 the closest
# kernel's first compilation with a cold shader cache took 13 s instead of
# 2.7 to 3.5 s, and the 3D count kernel in exact precision ran 1.45 times as
# long as at 16 (float: 0.93 times). Mesa 22.3's llvmpipe miscompiled 40 or
# more; the tests check the kernels at the values built.
set(VKISECT_SEG2D_COUNT_A_PER_INVOCATION 32 CACHE STRING "A segments per invocation of the 2D count kernel")
set(VKISECT_SEG2D_A_PER_INVOCATION 16 CACHE STRING "A segments per invocation of the 2D fill kernel")
set(VKISECT_SEGTRI_COUNT_A_PER_INVOCATION 16 CACHE STRING "segments per invocation of the 3D count kernel")
set(VKISECT_SEGTRI_A_PER_INVOCATION 16 CACHE STRING "segments per invocation of the 3D fill, closest and any kernels")
target_compile_definitions(vkisect PRIVATE
  VKISECT_SEG2D_COUNT_A_PER_INVOCATION=${VKISECT_SEG2D_COUNT_A_PER_INVOCATION}
  VKISECT_SEG2D_A_PER_INVOCATION=${VKISECT_SEG2D_A_PER_INVOCATION}
  VKISECT_SEGTRI_COUNT_A_PER_INVOCATION=${VKISECT_SEGTRI_COUNT_A_PER_INVOCATION}
  VKISECT_SEGTRI_A_PER_INVOCATION=${VKISECT_SEGTRI_A_PER_INVOCATION})

# One SPIR-V variant per mode of a kernel family's source (seg2d, segtri):
# <family>_<mode>_spv, compiled with <FAMILY>_MODE_<mode> and the family's
# per-invocation count (the count kernel's own for COUNT).
# Each mode also gets <family>_<mode>_float_spv, compiled with
# SEG2D_PRECISION_FLOAT (float32 decisions, no exact stage, no shaderFloat64).
# <FAMILY>_EXACT_DEFINES: what the exact variant adds (the 3D kernels have no
# 2D exact stage and decide with exact precision's filter:
# SEG2D_PRECISION_FLOAT SEGTRI_PRECISION_EXACT).
function(vkisect_embed_kernel_family family count_per_invocation per_invocation)
  string(TOUPPER ${family} prefix)
  foreach(mode IN LISTS ARGN)
    string(TOLOWER ${mode} lower)
    set(k ${per_invocation})
    if(mode STREQUAL "COUNT")
      set(k ${count_per_invocation})
    endif()
    vkisect_embed_shader(vkisect SOURCE ${VKISECT_SHADER_DIR}/${family}.comp NAME ${family}_${lower}_spv
                         DEFINES ${prefix}_MODE_${mode} ${prefix}_A_PER_INVOCATION=${k} ${${prefix}_EXACT_DEFINES})
    vkisect_embed_shader(vkisect SOURCE ${VKISECT_SHADER_DIR}/${family}.comp NAME ${family}_${lower}_float_spv
                         DEFINES ${prefix}_MODE_${mode} ${prefix}_A_PER_INVOCATION=${k} SEG2D_PRECISION_FLOAT)
  endforeach()
endfunction()

# The pair kernels in two precisions: exact (the default; the exact stage needs
# shaderFloat64) and float (*_float_spv).
vkisect_embed_kernel_family(seg2d ${VKISECT_SEG2D_COUNT_A_PER_INVOCATION} ${VKISECT_SEG2D_A_PER_INVOCATION}
  COUNT FILL FINISH PAIRS CLOSEST)
set(SEGTRI_EXACT_DEFINES SEG2D_PRECISION_FLOAT SEGTRI_PRECISION_EXACT)
vkisect_embed_kernel_family(segtri ${VKISECT_SEGTRI_COUNT_A_PER_INVOCATION} ${VKISECT_SEGTRI_A_PER_INVOCATION}
  COUNT FILL FINISH PAIRS CLOSEST ANY)

# The 2D finish that leaves the records it cannot settle without a branch to
# a second dispatch of the whole finish (the broad phase by groups,
# host/src/seg2d_groups.cpp).
vkisect_embed_shader(vkisect SOURCE ${VKISECT_SHADER_DIR}/seg2d.comp NAME seg2d_finish_settled_spv
                     DEFINES SEG2D_MODE_FINISH SEG2D_FINISH_SETTLED)
vkisect_embed_shader(vkisect SOURCE ${VKISECT_SHADER_DIR}/seg2d.comp NAME seg2d_finish_settled_float_spv
                     DEFINES SEG2D_MODE_FINISH SEG2D_FINISH_SETTLED SEG2D_PRECISION_FLOAT)
vkisect_embed_shader(vkisect SOURCE ${VKISECT_SHADER_DIR}/hit_scan.comp NAME hit_scan_spv)
# The scene kernels: BVH traversal, one segment per invocation.
foreach(mode IN ITEMS CLOSEST ANY COUNT FILL)
  string(TOLOWER ${mode} lower)
  vkisect_embed_shader(vkisect SOURCE ${VKISECT_SHADER_DIR}/segtri_bvh.comp NAME segtri_bvh_${lower}_spv
                       DEFINES SEGTRI_BVH_MODE_${mode} ${SEGTRI_EXACT_DEFINES})
  vkisect_embed_shader(vkisect SOURCE ${VKISECT_SHADER_DIR}/segtri_bvh.comp NAME segtri_bvh_${lower}_float_spv
                       DEFINES SEGTRI_BVH_MODE_${mode} SEG2D_PRECISION_FLOAT)
  # Storage twins: the scene read as storage buffers (past maxTexelBufferElements).
  vkisect_embed_shader(vkisect SOURCE ${VKISECT_SHADER_DIR}/segtri_bvh.comp NAME segtri_bvh_${lower}_storage_spv
                       DEFINES SEGTRI_BVH_MODE_${mode} ${SEGTRI_EXACT_DEFINES} VKISECT_STORAGE_READS)
  vkisect_embed_shader(vkisect SOURCE ${VKISECT_SHADER_DIR}/segtri_bvh.comp NAME segtri_bvh_${lower}_float_storage_spv
                       DEFINES SEGTRI_BVH_MODE_${mode} SEG2D_PRECISION_FLOAT VKISECT_STORAGE_READS)
endforeach()
# The 2D broad phase: A through the BVH of B.
foreach(mode IN ITEMS CLOSEST COUNT FILL)
  string(TOLOWER ${mode} lower)
  vkisect_embed_shader(vkisect SOURCE ${VKISECT_SHADER_DIR}/seg2d_bvh.comp NAME seg2d_bvh_${lower}_spv
                       DEFINES SEG2D_BVH_MODE_${mode})
  vkisect_embed_shader(vkisect SOURCE ${VKISECT_SHADER_DIR}/seg2d_bvh.comp NAME seg2d_bvh_${lower}_float_spv
                       DEFINES SEG2D_BVH_MODE_${mode} SEG2D_PRECISION_FLOAT)
  vkisect_embed_shader(vkisect SOURCE ${VKISECT_SHADER_DIR}/seg2d_bvh.comp NAME seg2d_bvh_${lower}_storage_spv
                       DEFINES SEG2D_BVH_MODE_${mode} VKISECT_STORAGE_READS)
  vkisect_embed_shader(vkisect SOURCE ${VKISECT_SHADER_DIR}/seg2d_bvh.comp NAME seg2d_bvh_${lower}_float_storage_spv
                       DEFINES SEG2D_BVH_MODE_${mode} SEG2D_PRECISION_FLOAT VKISECT_STORAGE_READS)
endforeach()
# The 2D broad phase by groups: hits and counts of segments.
foreach(mode IN ITEMS COUNT MASK)
  string(TOLOWER ${mode} lower)
  vkisect_embed_shader(vkisect SOURCE ${VKISECT_SHADER_DIR}/seg2d_groups.comp NAME seg2d_groups_${lower}_spv
                       DEFINES SEG2D_GROUPS_MODE_${mode})
  vkisect_embed_shader(vkisect SOURCE ${VKISECT_SHADER_DIR}/seg2d_groups.comp NAME seg2d_groups_${lower}_float_spv
                       DEFINES SEG2D_GROUPS_MODE_${mode} SEG2D_PRECISION_FLOAT)
  vkisect_embed_shader(vkisect SOURCE ${VKISECT_SHADER_DIR}/seg2d_groups.comp NAME seg2d_groups_${lower}_storage_spv
                       DEFINES SEG2D_GROUPS_MODE_${mode} VKISECT_STORAGE_READS)
  vkisect_embed_shader(vkisect SOURCE ${VKISECT_SHADER_DIR}/seg2d_groups.comp NAME seg2d_groups_${lower}_float_storage_spv
                       DEFINES SEG2D_GROUPS_MODE_${mode} SEG2D_PRECISION_FLOAT VKISECT_STORAGE_READS)
endforeach()
# The scene's device refit from an engine's indexed mesh.
foreach(mode IN ITEMS GATHER LEVEL)
  string(TOLOWER ${mode} lower)
  vkisect_embed_shader(vkisect SOURCE ${VKISECT_SHADER_DIR}/bvh_refit.comp NAME bvh_refit_${lower}_spv
                       DEFINES BVH_REFIT_MODE_${mode})
endforeach()
# The scene's BVH built on the device (an LBVH).
foreach(mode IN ITEMS BOUNDS MORTON SORT_COUNT SORT_SCAN SORT_SCATTER HIERARCHY LEAVES BOX_LEVEL FIT)
  string(TOLOWER ${mode} lower)
  vkisect_embed_shader(vkisect SOURCE ${VKISECT_SHADER_DIR}/lbvh_build.comp NAME lbvh_${lower}_spv
                       DEFINES LBVH_MODE_${mode})
endforeach()
