# vkisect-view: a GLFW window (or an off-screen image written as PNG) showing
# segments, triangles and the intersections vkisect computes on the same
# Vulkan device. Built when GLFW 3.3 and stb's headers are found.
find_package(glfw3 3.3 CONFIG QUIET)
find_path(STB_INCLUDE_DIR stb/stb_image_write.h)
if(NOT glfw3_FOUND OR NOT STB_INCLUDE_DIR)
  message(STATUS "vkisect-view: not built (needs GLFW 3.3 and stb: Debian libglfw3-dev libstb-dev)")
  return()
endif()

# The view transforms (fit_to_view.hpp, orbit_camera.hpp), the palette and
# the scenes (view_scene.hpp), which tests/test_view.cpp uses to find what is
# drawn where.
add_library(vkisect_view_geometry STATIC orbit_camera.cpp view_scene.cpp)
target_include_directories(vkisect_view_geometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vkisect_view_geometry PUBLIC vkisect::vkisect vkisect_tools_common glm::glm
                                            PRIVATE vkisect_build_flags)
# glm's perspective() with Vulkan's clip depth range [0, 1].
target_compile_definitions(vkisect_view_geometry PUBLIC GLM_FORCE_DEPTH_ZERO_TO_ONE)

add_executable(vkisect_view
  main.cpp
  glfw_window.cpp
  gpu_objects.cpp
  intersection_pass.cpp
  offscreen_frame.cpp
  picking.cpp
  png_file.cpp
  renderer.cpp
  run_report.cpp
  screenshot.cpp
  swapchain.cpp
  viewer_device.cpp
  vulkan_instance.cpp
  window_loop.cpp)
set_target_properties(vkisect_view PROPERTIES OUTPUT_NAME vkisect-view RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# example_engine.hpp: the check() and barrier() helpers of the example engine.
target_include_directories(vkisect_view PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../examples ${STB_INCLUDE_DIR})
target_link_libraries(vkisect_view PRIVATE vkisect_view_geometry vkisect_tools_common glfw CLI11::CLI11 vkisect_build_flags)

# The viewer's shaders, embedded as SPIR-V (stage from the file extension).
# Each also depends on the shared include, which vkisect_embed_shader does
# not know about.
set(view_shader_dir ${CMAKE_CURRENT_SOURCE_DIR}/shaders)
function(vkisect_view_shader name source)
  vkisect_embed_shader(vkisect_view SOURCE ${view_shader_dir}/${source} NAME ${name} NO_OPTIMIZE ${ARGN})
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/shaders/${name}.h APPEND
                     DEPENDS ${view_shader_dir}/view_common.glsl)
endfunction()
vkisect_view_shader(view_segments2d_vert segments.vert)
vkisect_view_shader(view_segments3d_vert segments.vert DEFINES VIEW_3D)
vkisect_view_shader(view_hits2d_vert hits.vert)
vkisect_view_shader(view_hits3d_vert hits.vert DEFINES VIEW_3D)
vkisect_view_shader(view_overlaps_vert overlaps.vert)
vkisect_view_shader(view_mesh_vert mesh.vert)
vkisect_view_shader(view_mesh_frag mesh.frag)
vkisect_view_shader(view_flat_frag flat.frag)
vkisect_view_shader(view_marker_frag marker.frag)
