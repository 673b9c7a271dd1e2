add_library(vkisect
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
  src/segtri.cpp
  src/segtri_cpu.cpp
  src/segtri_gpu.cpp
  src/vulkan_functions.cpp)
add_library(vkisect::vkisect ALIAS vkisect)
target_include_directories(vkisect
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${VKISECT_SHADER_DIR})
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

# A elements each invocation of the count, fill, closest and any kernels holds
# in registers (BENCHMARKS.md: the variants measured). The count kernels, also
# the first pass of every hits query, hold 32: the fastest measured on
# lavapipe, at 256 and at 512 bits. The others hold 16: at 32 the closest
# kernel's first compilation with a cold shader cache took 13 s instead of
# 2.7 to 3.5 s. Mesa 22.3's llvmpipe miscompiled 40 or more; the tests check the
# kernels at the values built.
set(VKISECT_SEG2D_COUNT_A_PER_INVOCATION 32 CACHE STRING "A segments per invocation of the 2D count kernel")
set(VKISECT_SEG2D_A_PER_INVOCATION 16 CACHE STRING "A segments per invocation of the 2D fill kernel")
set(VKISECT_SEGTRI_COUNT_A_PER_INVOCATION 32 CACHE STRING "segments per invocation of the 3D count kernel")
set(VKISECT_SEGTRI_A_PER_INVOCATION 16 CACHE STRING "segments per invocation of the 3D fill, closest and any kernels")
target_compile_definitions(vkisect PRIVATE
  VKISECT_SEG2D_COUNT_A_PER_INVOCATION=${VKISECT_SEG2D_COUNT_A_PER_INVOCATION}
  VKISECT_SEG2D_A_PER_INVOCATION=${VKISECT_SEG2D_A_PER_INVOCATION}
  VKISECT_SEGTRI_COUNT_A_PER_INVOCATION=${VKISECT_SEGTRI_COUNT_A_PER_INVOCATION}
  VKISECT_SEGTRI_A_PER_INVOCATION=${VKISECT_SEGTRI_A_PER_INVOCATION})

foreach(mode COUNT FILL FINISH PAIRS)
  string(TOLOWER ${mode} lower)
  set(per_invocation ${VKISECT_SEG2D_A_PER_INVOCATION})
  if(mode STREQUAL "COUNT")
    set(per_invocation ${VKISECT_SEG2D_COUNT_A_PER_INVOCATION})
  endif()
  vkisect_embed_shader(vkisect SOURCE ${VKISECT_SHADER_DIR}/seg2d.comp NAME seg2d_${lower}_spv
                       DEFINES SEG2D_MODE_${mode} SEG2D_A_PER_INVOCATION=${per_invocation})
endforeach()

foreach(mode COUNT FILL FINISH PAIRS CLOSEST ANY)
  string(TOLOWER ${mode} lower)
  set(per_invocation ${VKISECT_SEGTRI_A_PER_INVOCATION})
  if(mode STREQUAL "COUNT")
    set(per_invocation ${VKISECT_SEGTRI_COUNT_A_PER_INVOCATION})
  endif()
  vkisect_embed_shader(vkisect SOURCE ${VKISECT_SHADER_DIR}/segtri.comp NAME segtri_${lower}_spv
                       DEFINES SEGTRI_MODE_${mode} SEGTRI_A_PER_INVOCATION=${per_invocation})
endforeach()

vkisect_embed_shader(vkisect SOURCE ${VKISECT_SHADER_DIR}/hit_scan.comp NAME hit_scan_spv)
