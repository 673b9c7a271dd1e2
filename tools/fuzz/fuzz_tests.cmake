# The `fuzz` tests, included by tests/CMakeLists.txt: a short libFuzzer run of
# each target of tools/fuzz (the CSV reader, the OBJ reader, the CLI's
# argument parsing), which builds as a project of its own with clang.
# VKISECT_BUILD_FUZZERS is OFF by default; tools/setup.sh, which installs
# clang and its libFuzzer runtime, turns it on. RELIABILITY.md has the long
# runs and their commands.
option(VKISECT_BUILD_FUZZERS "Build the libFuzzer targets of tools/fuzz with clang and test each briefly (label fuzz)" OFF)
set(VKISECT_FUZZ_SECONDS 15 CACHE STRING "How long each fuzz test runs its target, in seconds")

if(VKISECT_BUILD_FUZZERS)
  find_program(VKISECT_FUZZ_CXX NAMES clang++ clang++-14 clang++-15 clang++-16 REQUIRED
               DOC "clang++ for the fuzzers (VKISECT_BUILD_FUZZERS)")
  include(ExternalProject)
  set(vkisect_fuzz_dir ${PROJECT_BINARY_DIR}/fuzz)
  ExternalProject_Add(vkisect_fuzzers
    SOURCE_DIR ${PROJECT_SOURCE_DIR}/tools/fuzz
    BINARY_DIR ${vkisect_fuzz_dir}
    CMAKE_ARGS -DCMAKE_CXX_COMPILER=${VKISECT_FUZZ_CXX} -DCMAKE_BUILD_TYPE=RelWithDebInfo
    BUILD_ALWAYS ON # its sources are vkisect's: let its own build decide what is out of date
    INSTALL_COMMAND "")

  # Each test starts from the seed corpus in the repository and writes what it
  # adds to a corpus in the build tree (and a failing input, if any, next to
  # it); a sanitizer report, a crash or a timeout fails the test.
  # Inputs are bounded as in RELIABILITY.md's runs: 1024 bytes for a file,
  # 256 for an argv.
  set(vkisect_fuzz_max_len_csv 1024)
  set(vkisect_fuzz_max_len_obj 1024)
  set(vkisect_fuzz_max_len_cli 256)
  foreach(target csv obj cli)
    file(MAKE_DIRECTORY ${vkisect_fuzz_dir}/corpus-${target})
    add_test(NAME fuzz_${target}
      COMMAND ${vkisect_fuzz_dir}/fuzz_${target} -max_total_time=${VKISECT_FUZZ_SECONDS}
              -max_len=${vkisect_fuzz_max_len_${target}} -timeout=10
              -print_final_stats=1 -dict=${PROJECT_SOURCE_DIR}/tools/fuzz/${target}.dict
              -artifact_prefix=${vkisect_fuzz_dir}/fuzz_${target}-
              ${vkisect_fuzz_dir}/corpus-${target} ${PROJECT_SOURCE_DIR}/tools/fuzz/corpus/${target})
    math(EXPR vkisect_fuzz_timeout "${VKISECT_FUZZ_SECONDS} + 120")
    set_tests_properties(fuzz_${target} PROPERTIES LABELS fuzz TIMEOUT ${vkisect_fuzz_timeout}
      ENVIRONMENT "ASAN_OPTIONS=quarantine_size_mb=16:malloc_context_size=5")
  endforeach()
endif()
