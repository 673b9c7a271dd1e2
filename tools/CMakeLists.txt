find_package(CLI11 CONFIG REQUIRED)
find_path(FAST_FLOAT_INCLUDE_DIR fast_float/fast_float.h REQUIRED)

# Input parsing and scene generation shared by the tools and the tests.
add_library(vkisect_tools_common STATIC common/csv_input.cpp common/exact_segtri.cpp common/mesh_input.cpp common/scenes.cpp common/scenes3d.cpp)
target_include_directories(vkisect_tools_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common
                                                PRIVATE ${FAST_FLOAT_INCLUDE_DIR})
target_link_libraries(vkisect_tools_common PUBLIC vkisect::vkisect PRIVATE vkisect_build_flags)

add_executable(vkisect_cli cli/main.cpp cli/csv_output.cpp)
set_target_properties(vkisect_cli PROPERTIES OUTPUT_NAME vkisect RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(vkisect_cli PRIVATE vkisect_tools_common CLI11::CLI11 vkisect_build_flags)

add_executable(vkisect_accuracy accuracy/main.cpp)
set_target_properties(vkisect_accuracy PROPERTIES OUTPUT_NAME vkisect-accuracy RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(vkisect_accuracy PRIVATE vkisect_tools_common CLI11::CLI11 vkisect_build_flags)
# Its 2D oracle (--2d) is CGAL's exact kernel (libcgal-dev, which
# tools/setup.sh installs); without CGAL, --2d reports that it was left out.
find_package(CGAL CONFIG QUIET)
if(CGAL_FOUND)
  target_sources(vkisect_accuracy PRIVATE accuracy/accuracy_2d.cpp)
  target_compile_definitions(vkisect_accuracy PRIVATE VKISECT_ACCURACY_2D)
  target_link_libraries(vkisect_accuracy PRIVATE CGAL::CGAL)
endif()

foreach(example hello_seg2d hello_segtri first_query engine)
  add_executable(${example} examples/${example}.cpp)
  set_target_properties(${example} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
  target_link_libraries(${example} PRIVATE vkisect::vkisect vkisect_build_flags)
  target_include_directories(${example} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/examples)
endforeach()

add_subdirectory(bench)
add_subdirectory(view)
