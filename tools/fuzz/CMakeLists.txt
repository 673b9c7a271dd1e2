# vkisect's libFuzzer targets, a project of its own because it needs clang
# (-fsanitize=fuzzer) while vkisect itself builds with any C++20 compiler. It
# compiles only what it fuzzes: the CSV and OBJ readers and the CLI's CLI11
# app, not the Vulkan library. RELIABILITY.md has the runs and the commands;
# tools/fuzz/fuzz_tests.cmake builds it from vkisect's own build for the
# `fuzz` tests.
#
#   cmake -S tools/fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++
#   cmake --build build-fuzz -j2
cmake_minimum_required(VERSION 3.25)
project(vkisect_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "vkisect's fuzzers need clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
include(CheckCXXSourceCompiles)
set(CMAKE_REQUIRED_FLAGS "-fsanitize=fuzzer")
check_cxx_source_compiles("
  #include <cstddef>
  #include <cstdint>
  extern \"C\" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }" VKISECT_HAVE_LIBFUZZER)
unset(CMAKE_REQUIRED_FLAGS)
if(NOT VKISECT_HAVE_LIBFUZZER)
  message(FATAL_ERROR "${CMAKE_CXX_COMPILER} cannot link -fsanitize=fuzzer: install its runtime (Debian 12: libclang-rt-14-dev)")
endif()

find_package(CLI11 CONFIG REQUIRED)
find_path(FAST_FLOAT_INCLUDE_DIR fast_float/fast_float.h REQUIRED)

set(vkisect_root ${CMAKE_CURRENT_SOURCE_DIR}/../..)
# Every sanitizer report ends the run (-fno-sanitize-recover), so that
# libFuzzer counts it as a crash and keeps the input.
set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)

add_library(vkisect_fuzz_readers STATIC ${vkisect_root}/tools/common/csv_input.cpp ${vkisect_root}/tools/common/mesh_input.cpp)
target_include_directories(vkisect_fuzz_readers PUBLIC ${vkisect_root}/tools/common ${vkisect_root}/host/include
                                                PRIVATE ${FAST_FLOAT_INCLUDE_DIR})
target_compile_options(vkisect_fuzz_readers PUBLIC ${sanitizers} -Wall -Wextra PRIVATE -fsanitize=fuzzer-no-link)
target_link_options(vkisect_fuzz_readers PUBLIC -fsanitize=address,undefined)

foreach(target fuzz_csv fuzz_obj fuzz_cli)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_csv PRIVATE vkisect_fuzz_readers)
target_link_libraries(fuzz_obj PRIVATE vkisect_fuzz_readers)
target_include_directories(fuzz_cli PRIVATE ${vkisect_root}/tools/cli ${vkisect_root}/tools/common)
target_compile_options(fuzz_cli PRIVATE ${sanitizers} -Wall -Wextra)
target_link_options(fuzz_cli PRIVATE -fsanitize=address,undefined)
target_link_libraries(fuzz_cli PRIVATE CLI11::CLI11)
