# vkisect-bench: the baselines it measures vkisect against (peers.hpp).
include(CheckCXXCompilerFlag)
find_package(OpenMP REQUIRED)

add_library(vkisect_bench_peers STATIC peers_loop.cpp peers_embree.cpp peers_geos.cpp)
target_include_directories(vkisect_bench_peers PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vkisect_bench_peers PUBLIC vkisect::vkisect PRIVATE OpenMP::OpenMP_CXX vkisect_build_flags)

# The CGAL peer compiles on its own: CGAL::CGAL brings compile options
# (-frounding-math for its interval arithmetic) that are for its code only.
add_library(vkisect_bench_peers_cgal STATIC peers_cgal.cpp)
target_link_libraries(vkisect_bench_peers_cgal PUBLIC vkisect::vkisect PRIVATE OpenMP::OpenMP_CXX vkisect_build_flags)
target_link_libraries(vkisect_bench_peers PUBLIC vkisect_bench_peers_cgal)

# The plain loops are the machine's practical CPU limit: full optimisation for
# this CPU, no contraction into FMA (vkisect's `precise` rounding).
check_cxx_compiler_flag(-march=native VKISECT_BENCH_HAVE_MARCH_NATIVE)
set(vkisect_bench_loop_flags -O3 -ffp-contract=off)
if(VKISECT_BENCH_HAVE_MARCH_NATIVE)
  list(APPEND vkisect_bench_loop_flags -march=native)
endif()
set_source_files_properties(peers_loop.cpp PROPERTIES COMPILE_OPTIONS "${vkisect_bench_loop_flags}")

# Optional peers: compiled in when the package is found; otherwise the bench
# reports them as skipped (have_cgal(), have_embree(), have_geos() are false).
find_package(CGAL CONFIG QUIET)
if(CGAL_FOUND)
  # CGAL 5 is header-only (it brings GMP and MPFR). An imported target's
  # include directories are SYSTEM, so its headers' warnings stay silent while
  # the project's warnings apply to peers_cgal.cpp itself.
  target_link_libraries(vkisect_bench_peers_cgal PRIVATE CGAL::CGAL)
  target_compile_definitions(vkisect_bench_peers_cgal PUBLIC VKISECT_BENCH_HAVE_CGAL)
  message(STATUS "vkisect-bench: CGAL ${CGAL_VERSION} found, its baseline is built")
else()
  message(STATUS "vkisect-bench: CGAL not found, its baseline is skipped")
endif()

find_package(embree 3 CONFIG QUIET)
if(embree_FOUND)
  target_link_libraries(vkisect_bench_peers PRIVATE embree)
  target_compile_definitions(vkisect_bench_peers PUBLIC VKISECT_BENCH_HAVE_EMBREE)
  message(STATUS "vkisect-bench: Embree ${embree_VERSION} found, its baseline is built")
else()
  message(STATUS "vkisect-bench: Embree 3 not found, its baseline is skipped")
endif()

# GEOS's C API (libgeos-dev): the 2D scene benchmarks' noder.
find_package(GEOS CONFIG QUIET)
if(GEOS_FOUND)
  target_link_libraries(vkisect_bench_peers PRIVATE GEOS::geos_c)
  target_compile_definitions(vkisect_bench_peers PUBLIC VKISECT_BENCH_HAVE_GEOS)
  message(STATUS "vkisect-bench: GEOS ${GEOS_VERSION} found, its baseline is built")
else()
  message(STATUS "vkisect-bench: GEOS not found, its baseline is skipped")
endif()

# vkisect-bench itself (main.cpp): the suite, its verification and its reports.
add_executable(vkisect_bench main.cpp benchmark_suite.cpp benchmark_record.cpp measurement.cpp verification.cpp
  report_table.cpp gbench_json.cpp throughput_plot.cpp machine_info.cpp first_query_latency.cpp
  lavapipe_vector_width.cpp scene_benchmarks.cpp scene2d_benchmarks.cpp)
set_target_properties(vkisect_bench PROPERTIES OUTPUT_NAME vkisect-bench RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(vkisect_bench PRIVATE vkisect_bench_peers vkisect_tools_common CLI11::CLI11 vkisect_build_flags)
