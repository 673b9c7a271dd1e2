find_package(GTest CONFIG REQUIRED)

# Every test runs with the validation layer on (the GPU suites also require it
# explicitly); VKISECT_DEVICE may select a device, lavapipe otherwise.
set(VKISECT_TEST_ENV "VKISECT_VALIDATION=1")

function(vkisect_test name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE vkisect::vkisect vkisect_tools_common GTest::gtest_main vkisect_build_flags)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/host/src ${VKISECT_SHADER_DIR})
  target_compile_definitions(${name} PRIVATE VK_NO_PROTOTYPES)
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${VKISECT_TEST_ENV}" ${ARGN})
endfunction()

vkisect_test(test_csv_input)
vkisect_test(test_mesh_input)
vkisect_test(test_seg2d_cpu)
vkisect_test(test_seg2d_gpu)
vkisect_test(test_segtri_cpu)
vkisect_test(test_segtri_gpu)
vkisect_test(test_context)
vkisect_test(test_seg2d_large LABELS large TIMEOUT 1200)
vkisect_test(test_segtri_large LABELS large TIMEOUT 2400)
vkisect_test(test_cli)
target_compile_definitions(test_cli PRIVATE VKISECT_CLI="$<TARGET_FILE:vkisect_cli>")
add_dependencies(test_cli vkisect_cli)

# The README's API example runs and prints what the README says it prints.
add_test(NAME hello_seg2d COMMAND hello_seg2d)
set_tests_properties(hello_seg2d PROPERTIES ENVIRONMENT "${VKISECT_TEST_ENV}"
  PASS_REGULAR_EXPRESSION "0 x 1: cross at \\(1, 1\\), t = 0.5, u = 0.5\n0 x 2: cross at \\(1, 1\\), t = 0.5, u = 0.5\n1 x 2: cross at \\(1, 1\\), t = 0.5, u = 0.5\nhits per A row against B: 1 1 1\n"
  FAIL_REGULAR_EXPRESSION "validation")
add_test(NAME hello_segtri COMMAND hello_segtri)
set_tests_properties(hello_segtri PROPERTIES ENVIRONMENT "${VKISECT_TEST_ENV}"
  PASS_REGULAR_EXPRESSION "segment 0 x triangle 0: edge 2 at \\(0.5, 0.5, 0\\), r = 0.5\nsegment 0 x triangle 1: edge 0 at \\(0.5, 0.5, 0\\), r = 0.5\nray 0: triangle 1, inside, r = 2, s = 0.25, t = 0.5\n"
  FAIL_REGULAR_EXPRESSION "validation")

# The accuracy tool runs end to end on a small scene (its figures are in
# ACCURACY.md); it fails if the oracle finds an aimed segment missing the mesh.
add_test(NAME accuracy_smoke COMMAND vkisect_accuracy --cells 3 --segments 500)
set_tests_properties(accuracy_smoke PROPERTIES ENVIRONMENT "${VKISECT_TEST_ENV}")
