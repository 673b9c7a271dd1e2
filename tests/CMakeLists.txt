find_package(GTest CONFIG REQUIRED)

# Every test runs with the validation layer on (the GPU suites also require it
# explicitly); VKISECT_DEVICE may select a device, lavapipe otherwise. The
# CLI's pipeline cache file stays off (nothing written under the user's
# ~/.cache; tests/test_cli.cpp sets its own).
set(VKISECT_TEST_ENV "VKISECT_VALIDATION=1" "VKISECT_PIPELINE_CACHE=off")

function(vkisect_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE vkisect::vkisect vkisect_tools_common GTest::gtest_main vkisect_build_flags)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/host/src ${VKISECT_SHADER_DIR})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${VKISECT_TEST_ENV}" ${ARGN})
endfunction()

# vkisect_exit_test(NAME TARGET STATUS REGEX [ARGS...]): the tool TARGET run
# with ARGS must exit with STATUS, its stdout and stderr matching REGEX
# (check_exit.cmake).
function(vkisect_exit_test name target status regex)
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:${target}> "-DARGS=${ARGN}" -DEXPECT_STATUS=${status}
            "-DEXPECT_OUTPUT=${regex}" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_exit.cmake)
endfunction()

vkisect_test(test_csv_input)
vkisect_test(test_mesh_input)
vkisect_test(test_seg2d_cpu)
vkisect_test(test_seg2d_gpu)
# Exact 2D precision against CGAL's exact kernel (libcgal-dev, which
# tools/setup.sh installs): required, so that CI cannot skip the oracle.
find_package(CGAL CONFIG REQUIRED)
vkisect_test(test_seg2d_exact)
target_link_libraries(test_seg2d_exact PRIVATE CGAL::CGAL)
target_include_directories(test_seg2d_exact PRIVATE ${PROJECT_SOURCE_DIR}/tools/examples)
vkisect_test(test_segtri_cpu)
# Exact 3D precision against the exact classifier on CGAL's rationals.
vkisect_test(test_segtri_exact)
target_link_libraries(test_segtri_exact PRIVATE CGAL::CGAL)
vkisect_test(test_segtri_gpu)
vkisect_test(test_segtri_bvh)
vkisect_test(test_seg2d_broad_phase)
vkisect_test(test_context)
target_include_directories(test_context PRIVATE ${PROJECT_SOURCE_DIR}/tools/examples)
vkisect_test(test_record)
# Injected device faults (out of memory, device lost) on every allocation,
# submit and wait of a few queries; a validation message printed as a
# context is destroyed fails the test too.
vkisect_test(test_faults FAIL_REGULAR_EXPRESSION "vkisect: validation (error|warning)")
# Several threads on one context (backends and scenes of their own, shared
# ones, recorders) and one context per thread, against the CPU reference.
vkisect_test(test_threads FAIL_REGULAR_EXPRESSION "vkisect: validation (error|warning)")
vkisect_test(test_version)
target_compile_definitions(test_version PRIVATE VKISECT_EXPECTED_VERSION="${PROJECT_VERSION}")
vkisect_test(test_seg2d_large LABELS large TIMEOUT 1200)
vkisect_test(test_segtri_large LABELS large TIMEOUT 2400)
vkisect_test(test_bench_peers)
target_link_libraries(test_bench_peers PRIVATE vkisect_bench_peers)
vkisect_test(test_cli)
target_compile_definitions(test_cli PRIVATE VKISECT_CLI="$<TARGET_FILE:vkisect_cli>")
add_dependencies(test_cli vkisect_cli)

# vkisect-view (built when GLFW and stb are found, tools/view): off-screen
# screenshots of scenes with known hits checked pixel by pixel, bad input, no
# display; and, when xvfb-run is installed, the window presenting 30 frames
# under Xvfb (2D, 3D and visibility scenes).
# Under AddressSanitizer (the asan-ubsan preset) the viewer's tests run with
# leak detection off, ASan and UBSan on: lavapipe's graphics path leaves two
# 56-byte blocks pointing at each other that its own globals keep reachable
# until the loader unloads it at vkDestroyInstance; LeakSanitizer then
# reports them from "<unknown module>", which no suppression can name
# (tools/sanitizers/lsan.supp: preloading libvulkan_lvp.so, so that it stays
# mapped, makes the report vanish).
set(vkisect_view_test_env "${VKISECT_TEST_ENV}")
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
  list(APPEND vkisect_view_test_env "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()
if(TARGET vkisect_view)
  vkisect_test(test_view TIMEOUT 600)
  set_tests_properties(test_view PROPERTIES ENVIRONMENT "${vkisect_view_test_env}")
  target_link_libraries(test_view PRIVATE vkisect_view_geometry)
  target_include_directories(test_view PRIVATE ${STB_INCLUDE_DIR})
  target_compile_definitions(test_view PRIVATE VKISECT_VIEW="$<TARGET_FILE:vkisect_view>")
  add_dependencies(test_view vkisect_view)
  find_program(XVFB_RUN xvfb-run)
  if(XVFB_RUN)
    foreach(scene 2d 3d visibility)
      set(args "")
      if(scene STREQUAL "3d")
        set(args --3d)
      elseif(scene STREQUAL "visibility")
        set(args --visibility)
      endif()
      add_test(NAME view_window_xvfb_${scene}
        COMMAND ${CMAKE_COMMAND} -DXVFB_RUN=${XVFB_RUN} -DVIEWER=$<TARGET_FILE:vkisect_view> "-DARGS=${args}"
                -P ${CMAKE_CURRENT_SOURCE_DIR}/test_view_window.cmake)
      set_tests_properties(view_window_xvfb_${scene} PROPERTIES ENVIRONMENT "${vkisect_view_test_env}" TIMEOUT 600)
    endforeach()
  else()
    message(STATUS "vkisect-view: xvfb-run not found (Debian xvfb); the window tests view_window_xvfb_* are not registered")
  endif()
endif()

# The README's API example runs and prints what the README says it prints.
add_test(NAME hello_seg2d COMMAND hello_seg2d)
set_tests_properties(hello_seg2d PROPERTIES ENVIRONMENT "${VKISECT_TEST_ENV}"
  PASS_REGULAR_EXPRESSION "0 x 1: cross at \\(1, 1\\), t = 0.5, u = 0.5\n0 x 2: cross at \\(1, 1\\), t = 0.5, u = 0.5\n1 x 2: cross at \\(1, 1\\), t = 0.5, u = 0.5\nhits per A row against B: 1 1 1\n"
  FAIL_REGULAR_EXPRESSION "validation")
add_test(NAME hello_segtri COMMAND hello_segtri)
set_tests_properties(hello_segtri PROPERTIES ENVIRONMENT "${VKISECT_TEST_ENV}"
  PASS_REGULAR_EXPRESSION "segment 0 x triangle 0: edge 2 at \\(0.5, 0.5, 0\\), r = 0.5\nsegment 0 x triangle 1: edge 0 at \\(0.5, 0.5, 0\\), r = 0.5\nray 0: triangle 1, inside, r = 2, s = 0.25, t = 0.5\nscene of 2 triangles: segment 0 hits 2\n"
  FAIL_REGULAR_EXPRESSION "validation")

# The accuracy tool runs end to end on a small scene (its figures are in
# ACCURACY.md); it fails if the oracle finds an aimed segment missing the mesh.
add_test(NAME accuracy_smoke COMMAND vkisect_accuracy --cells 3 --segments 500)
set_tests_properties(accuracy_smoke PROPERTIES ENVIRONMENT "${VKISECT_TEST_ENV}")
# Exact precision on the same scenes: the tool exits 1 on any pair that differs
# from the integer oracle or any leak.
add_test(NAME accuracy_3d_exact COMMAND vkisect_accuracy --cells 3 --segments 500 --precision exact)
set_tests_properties(accuracy_3d_exact PROPERTIES ENVIRONMENT "${VKISECT_TEST_ENV}")
# --2d exits 1 if exact precision gets any pair wrong against CGAL's exact kernel.
add_test(NAME accuracy_2d COMMAND vkisect_accuracy --2d)
set_tests_properties(accuracy_2d PROPERTIES ENVIRONMENT "${VKISECT_TEST_ENV}")

# vkisect as a consumer gets it (tests/consumer): from this build installed
# into a fresh prefix with find_package(vkisect), and via add_subdirectory of
# the source tree (which builds the library again, in the test's folder).
# vkisect_consumer_test(NAME MODE [run_consumer.cmake -D arguments]): one such
# run, in a folder of its own; without -DCXX_STANDARD the consumer sets no C++
# standard and gets C++20 from vkisect::vkisect. The consumer is built with
# this build's compiler and linker flags, so that a sanitizer build's
# consumer links the sanitizers' runtime its instrumented library needs.
string(REPLACE ";" "|" vkisect_consumer_prefix_path "${CMAKE_PREFIX_PATH}")
function(vkisect_consumer_test name mode)
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DVKISECT_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DVKISECT_BINARY_DIR=${PROJECT_BINARY_DIR}
            -DCONFIG=$<CONFIG> -DGENERATOR=${CMAKE_GENERATOR} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
            -DEXTRA_PREFIX_PATH=${vkisect_consumer_prefix_path} "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
            "-DEXE_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}" ${ARGN}
            -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/${name} -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${VKISECT_TEST_ENV}" TIMEOUT 900)
endfunction()
if(VKISECT_INSTALL)
  vkisect_consumer_test(consumer_find_package package -DCXX_STANDARD=20)
  # The version file accepts this version's MAJOR.MINOR (0.1) and refuses the
  # next major version (1.0).
  vkisect_consumer_test(consumer_find_package_no_cxx_standard package -DFIND_VERSION=${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  math(EXPR vkisect_next_major "${PROJECT_VERSION_MAJOR} + 1")
  vkisect_consumer_test(consumer_find_package_version_refused package -DFIND_VERSION=${vkisect_next_major}.0
                        -DEXPECT_VERSION_REFUSED=ON)
endif()
vkisect_consumer_test(consumer_add_subdirectory subdirectory)

# The first-query latency probe runs and gets its results (no timing is asserted).
add_test(NAME first_query COMMAND first_query)
set_tests_properties(first_query PROPERTIES ENVIRONMENT "${VKISECT_TEST_ENV}" FAIL_REGULAR_EXPRESSION "validation")

# The example engine: its own instance, device, buffers and command buffer,
# a vkisect query recorded between two passes of its own, checked against the
# C++ reference; the validation layer must stay silent.
add_test(NAME engine_example COMMAND engine)
set_tests_properties(engine_example PROPERTIES ENVIRONMENT "${VKISECT_TEST_ENV}"
  PASS_REGULAR_EXPRESSION "equal to the CPU reference.*moving mesh, refit: every frame equal to the CPU reference.*moving mesh, rebuilt: every frame equal to the CPU reference" FAIL_REGULAR_EXPRESSION "validation|DIFFERENT")

# vkisect-bench end to end on a small size: every vkisect result must equal
# the CPU reference and the validation layer stay silent (no timing is
# asserted); then its Google Benchmark JSON must parse with the fields
# compare.py reads, and give this project's version.
add_test(NAME bench_smoke COMMAND vkisect_bench --sizes 256 --repeat 2 --json ${CMAKE_CURRENT_BINARY_DIR}/bench_smoke.json)
set_tests_properties(bench_smoke PROPERTIES ENVIRONMENT "${VKISECT_TEST_ENV}" FAIL_REGULAR_EXPRESSION "FAILED|validation"
  FIXTURES_SETUP bench_json)
add_test(NAME bench_smoke_json
  COMMAND ${CMAKE_COMMAND} -DJSON=${CMAKE_CURRENT_BINARY_DIR}/bench_smoke.json -DVERSION=${PROJECT_VERSION}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_bench_json.cmake)
set_tests_properties(bench_smoke_json PROPERTIES FIXTURES_REQUIRED bench_json)

# No kernel fuses a product of computed values into an Fma (spirv-opt may,
# where the shaders do not say `precise`); the C++ reference never does.
find_program(VKISECT_SPIRV_DIS spirv-dis HINTS ${_vkisect_spirv_hints} REQUIRED)
add_test(NAME kernels_no_fused_products
  COMMAND ${CMAKE_COMMAND} -DSPIRV_DIS=${VKISECT_SPIRV_DIS} -DSHADER_DIR=${PROJECT_BINARY_DIR}/host/generated/shaders
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_fused_products.cmake)

# The same at the 512-bit SIMD width lavapipe compiles for with
# --lavapipe-bits 512 (the configuration BENCHMARKS.md reports beside the
# default): the device must say so, and every result equal the reference.
add_test(NAME bench_smoke_lavapipe_512
  COMMAND vkisect_bench --sizes 256 --repeat 1 --filter /gpu/ --lavapipe-bits 512 --device llvmpipe)
set_tests_properties(bench_smoke_lavapipe_512 PROPERTIES ENVIRONMENT "${VKISECT_TEST_ENV}"
  FAIL_REGULAR_EXPRESSION "FAILED|validation|128 bits|256 bits")
# A width lavapipe has no code for is refused with the accepted values and exit status 2.
vkisect_exit_test(bench_bad_lavapipe_bits vkisect_bench 2 "--lavapipe-bits: 300 not in \\{128,256,512\\}"
  --lavapipe-bits 300)

# The GPU suites again with lavapipe compiling for 512-bit vectors: the
# kernels' code differs with the width (a shader cache of its own, since
# Mesa 22.3's does not tell widths apart).
foreach(suite test_seg2d_gpu test_seg2d_exact test_seg2d_broad_phase test_segtri_gpu test_segtri_exact test_segtri_bvh test_record)
  add_test(NAME ${suite}_lavapipe_512 COMMAND ${suite})
  set_tests_properties(${suite}_lavapipe_512 PROPERTIES ENVIRONMENT
    "${VKISECT_TEST_ENV};VKISECT_DEVICE=llvmpipe;LP_NATIVE_VECTOR_WIDTH=512;MESA_SHADER_CACHE_DIR=${CMAKE_CURRENT_BINARY_DIR}/mesa-cache-512-bits")
endforeach()

# Bad usage exits 2 in every tool and subcommand, CLI11's message on stderr
# (tools/common/command_line.hpp); the files named need not exist, as the
# command line is refused before any is read. vkisect-bench, vkisect-view and
# vkisect-accuracy run their defaults without arguments, so only vkisect has
# a "no arguments" case.
vkisect_exit_test(usage_cli_no_arguments vkisect_cli 2 "A subcommand is required")
vkisect_exit_test(usage_cli_unknown_subcommand vkisect_cli 2 "A subcommand is required" frob)
vkisect_exit_test(usage_cli_unknown_option vkisect_cli 2 "A subcommand is required" --bogus)
vkisect_exit_test(usage_cli_seg2d_no_file vkisect_cli 2 "A is required" seg2d)
vkisect_exit_test(usage_cli_seg2d_extra_argument vkisect_cli 2 "not expected: c.csv" seg2d a.csv b.csv c.csv)
vkisect_exit_test(usage_cli_seg2d_bad_mode vkisect_cli 2 "--mode: any not in" seg2d a.csv --mode any)
vkisect_exit_test(usage_cli_seg2d_bad_accel vkisect_cli 2 "--accel: sometimes not in" seg2d a.csv --accel sometimes)
vkisect_exit_test(usage_cli_seg2d_bad_backend vkisect_cli 2 "--backend: both not in" seg2d a.csv --backend both)
vkisect_exit_test(usage_cli_seg2d_bad_precision vkisect_cli 2 "--precision: half not in" seg2d a.csv --precision half)
vkisect_exit_test(usage_cli_seg2d_unknown_option vkisect_cli 2 "not expected: --bogus" seg2d a.csv --bogus)
vkisect_exit_test(usage_cli_segtri_no_file vkisect_cli 2 "SEGS is required" segtri)
vkisect_exit_test(usage_cli_segtri_no_mesh vkisect_cli 2 "MESH is required" segtri segs.csv)
vkisect_exit_test(usage_cli_segtri_bad_mode vkisect_cli 2 "--mode: bogus not in" segtri segs.csv mesh.obj --mode bogus)
vkisect_exit_test(usage_cli_segtri_bad_accel vkisect_cli 2 "--accel: sometimes not in" segtri segs.csv mesh.obj --accel sometimes)
vkisect_exit_test(usage_cli_segtri_unknown_option vkisect_cli 2 "not expected: --bogus" segtri segs.csv mesh.obj --bogus)
vkisect_exit_test(usage_cli_demo_bad_mode vkisect_cli 2 "--mode: bogus not in" demo --mode bogus)
vkisect_exit_test(usage_cli_demo_bad_uniform vkisect_cli 2 "Could not convert: --uniform" demo --uniform many)
vkisect_exit_test(usage_cli_demo_unknown_option vkisect_cli 2 "not expected: --bogus" demo --bogus)
vkisect_exit_test(usage_cli_info_extra_argument vkisect_cli 2 "not expected: extra" info extra)
vkisect_exit_test(usage_cli_info_unknown_option vkisect_cli 2 "not expected: --bogus" info --bogus)
vkisect_exit_test(usage_cli_help vkisect_cli 0 "seg2d.*segtri.*demo.*info" --help)

# The version, CMake's project(vkisect VERSION ...), as --version and info give it.
string(REPLACE "." "\\." vkisect_version_regex "${PROJECT_VERSION}")
vkisect_exit_test(cli_version vkisect_cli 0 "^vkisect ${vkisect_version_regex}\n$" --version)
add_test(NAME cli_info_version COMMAND vkisect_cli info)
set_tests_properties(cli_info_version PROPERTIES ENVIRONMENT "${VKISECT_TEST_ENV}"
  PASS_REGULAR_EXPRESSION "^vkisect ${vkisect_version_regex}\nVulkan devices")

vkisect_exit_test(usage_bench_unknown_argument vkisect_bench 2 "not expected: frob" frob)
vkisect_exit_test(usage_bench_unknown_option vkisect_bench 2 "not expected: --bogus" --bogus)
vkisect_exit_test(usage_bench_missing_value vkisect_bench 2 "--sizes: 1 required" --sizes)
vkisect_exit_test(usage_bench_bad_sizes vkisect_bench 2 "--sizes: Value 0 not in range" --sizes 0)
vkisect_exit_test(usage_bench_bad_repeat vkisect_bench 2 "--repeat: Value x not in range" --repeat x)
vkisect_exit_test(usage_bench_bad_filter vkisect_bench 2 "--filter '\\(' is not a regular expression" --filter "(")

vkisect_exit_test(usage_accuracy_unknown_argument vkisect_accuracy 2 "not expected: frob" frob)
vkisect_exit_test(usage_accuracy_unknown_option vkisect_accuracy 2 "not expected: --bogus" --bogus)
vkisect_exit_test(usage_accuracy_bad_backend vkisect_accuracy 2 "--backend: bogus not in" --backend bogus)
vkisect_exit_test(usage_accuracy_2d_bad_backend vkisect_accuracy 2 "--backend: bogus not in" --2d --backend bogus)
vkisect_exit_test(usage_accuracy_bad_cells vkisect_accuracy 2 "--cells: Value 0 not in range" --cells 0)

if(TARGET vkisect_view)
  vkisect_exit_test(usage_view_unknown_subcommand vkisect_view 2 "not expected: frob" frob)
  vkisect_exit_test(usage_view_unknown_option vkisect_view 2 "not expected: --bogus" --bogus)
  vkisect_exit_test(usage_view_bad_frames vkisect_view 2 "Could not convert: --frames" --frames many)
  vkisect_exit_test(usage_view_bad_size vkisect_view 2 "vkisect-view: " --size 640)
  vkisect_exit_test(usage_view_seg2d_no_file vkisect_view 2 "A is required" seg2d)
  vkisect_exit_test(usage_view_seg2d_extra_argument vkisect_view 2 "not expected: c.csv" seg2d a.csv b.csv c.csv)
  vkisect_exit_test(usage_view_seg2d_unknown_option vkisect_view 2 "not expected: --bogus" seg2d a.csv --bogus)
  vkisect_exit_test(usage_view_segtri_no_mesh vkisect_view 2 "MESH is required" segtri segs.csv)
  vkisect_exit_test(usage_view_segtri_unknown_option vkisect_view 2 "not expected: --bogus" segtri segs.csv mesh.obj --bogus)
  vkisect_exit_test(usage_view_3d_with_files vkisect_view 2 "--3d picks the built-in 3D scene" --3d seg2d a.csv)
endif()

# libFuzzer runs of the readers and the CLI's parsing (label fuzz), with
# -DVKISECT_BUILD_FUZZERS=ON (tools/setup.sh sets it).
include(${PROJECT_SOURCE_DIR}/tools/fuzz/fuzz_tests.cmake)
