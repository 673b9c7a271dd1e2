add_library(vkisect
  src/context.cpp
  src/error.cpp
  src/gpu_buffer.cpp
  src/input_validation.cpp
  src/pair_gpu.cpp
  src/pair_tiling.cpp
  src/seg2d.cpp
  src/seg2d_cpu.cpp
  src/seg2d_gpu.cpp
  src/segtri.cpp
  src/segtri_cpu.cpp
  src/segtri_gpu.cpp
  src/vulkan_functions.cpp)
add_library(vkisect::vkisect ALIAS vkisect)
target_include_directories(vkisect
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${VKISECT_SHADER_DIR})
target_link_libraries(vkisect PUBLIC Vulkan::Vulkan PRIVATE glm::glm Threads::Threads vkisect_build_flags)
# Every Vulkan call goes through the context's function table.
target_compile_definitions(vkisect PRIVATE VK_NO_PROTOTYPES)
set_target_properties(vkisect PROPERTIES POSITION_INDEPENDENT_CODE ON)

foreach(mode COUNT FILL PAIRS)
  string(TOLOWER ${mode} lower)
  vkisect_embed_shader(vkisect SOURCE ${VKISECT_SHADER_DIR}/seg2d.comp
                       NAME seg2d_${lower}_spv DEFINES SEG2D_MODE_${mode})
endforeach()

foreach(mode COUNT FILL PAIRS CLOSEST ANY)
  string(TOLOWER ${mode} lower)
  vkisect_embed_shader(vkisect SOURCE ${VKISECT_SHADER_DIR}/segtri.comp
                       NAME segtri_${lower}_spv DEFINES SEGTRI_MODE_${mode})
endforeach()
