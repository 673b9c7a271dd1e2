# Builds and runs tests/consumer against vkisect, in one of two modes:
#
#   MODE=package       installs VKISECT_BINARY_DIR (a built vkisect tree) into a
#                      fresh prefix under WORK_DIR, then configures the
#                      consumer with find_package(vkisect) from that prefix only
#   MODE=subdirectory  configures the consumer with add_subdirectory of
#                      VKISECT_SOURCE_DIR (vkisect builds again in WORK_DIR)
#
# cmake -DMODE=... -DVKISECT_SOURCE_DIR=... [-DVKISECT_BINARY_DIR=...]
#       -DWORK_DIR=... [-DCONFIG=Release] [-DGENERATOR=...] [-DCXX_COMPILER=...]
#       [-DEXTRA_PREFIX_PATH=a|b] [-DCXX_STANDARD=20] [-DFIND_VERSION=0.1]
#       [-DCXX_FLAGS=...] [-DEXE_LINKER_FLAGS=...]
#       [-DEXPECT_VERSION_REFUSED=ON] -P run_consumer.cmake
#
#   CXX_STANDARD            the standard the consumer sets; without it, none
#   CXX_FLAGS, EXE_LINKER_FLAGS  the consumer's CMAKE_CXX_FLAGS and
#                           CMAKE_EXE_LINKER_FLAGS (a sanitizer build's)
#   FIND_VERSION            package mode: the version find_package asks for
#   EXPECT_VERSION_REFUSED  package mode: the consumer's configure must fail,
#                           the package's version file refusing FIND_VERSION;
#                           nothing is built
# Any failing step fails the script with that step's output.
cmake_minimum_required(VERSION 3.25)

foreach(var MODE VKISECT_SOURCE_DIR WORK_DIR)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_consumer.cmake: -D${var}=... is required")
  endif()
endforeach()
if(NOT CONFIG)
  set(CONFIG Release)
endif()
# Two jobs unless the caller's environment says otherwise.
if(DEFINED ENV{CMAKE_BUILD_PARALLEL_LEVEL})
  set(parallel --parallel $ENV{CMAKE_BUILD_PARALLEL_LEVEL})
else()
  set(parallel --parallel 2)
endif()

function(run_step name)
  string(REPLACE ";" " " shown "${ARGN}")
  message(STATUS "consumer (${MODE}): ${name}: ${shown}")
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE output)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "consumer (${MODE}): ${name} failed (${result}):\n${output}")
  endif()
  message(STATUS "${output}")
  set(step_output "${output}" PARENT_SCOPE)
endfunction()

function(expect_absent file what)
  file(READ ${file} text)
  foreach(needle IN LISTS ARGN)
    string(FIND "${text}" "${needle}" at)
    if(NOT at EQUAL -1)
      message(FATAL_ERROR "consumer (${MODE}): ${what} (${file}) mentions ${needle}")
    endif()
  endforeach()
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
set(build ${WORK_DIR}/build)
set(configure_args -S ${VKISECT_SOURCE_DIR}/tests/consumer -B ${build}
  -DCMAKE_BUILD_TYPE=${CONFIG} -DCMAKE_EXPORT_COMPILE_COMMANDS=ON -DVKISECT_CONSUMER_MODE=${MODE})
if(GENERATOR)
  list(APPEND configure_args -G ${GENERATOR})
endif()
if(CXX_COMPILER)
  list(APPEND configure_args -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
endif()
if(CXX_FLAGS)
  list(APPEND configure_args "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}")
endif()
if(EXE_LINKER_FLAGS)
  list(APPEND configure_args "-DCMAKE_EXE_LINKER_FLAGS=${EXE_LINKER_FLAGS}")
endif()
if(CXX_STANDARD)
  list(APPEND configure_args -DVKISECT_CONSUMER_CXX_STANDARD=${CXX_STANDARD})
endif()
if((FIND_VERSION OR EXPECT_VERSION_REFUSED) AND NOT MODE STREQUAL "package")
  message(FATAL_ERROR "run_consumer.cmake: FIND_VERSION and EXPECT_VERSION_REFUSED are for MODE=package")
endif()
if(EXPECT_VERSION_REFUSED AND NOT FIND_VERSION)
  message(FATAL_ERROR "run_consumer.cmake: EXPECT_VERSION_REFUSED needs -DFIND_VERSION=<a version the package refuses>")
endif()
if(FIND_VERSION)
  list(APPEND configure_args -DVKISECT_CONSUMER_FIND_VERSION=${FIND_VERSION})
endif()
set(prefix_path)
if(EXTRA_PREFIX_PATH)
  string(REPLACE "|" ";" prefix_path "${EXTRA_PREFIX_PATH}")
endif()

if(MODE STREQUAL "package")
  if(NOT VKISECT_BINARY_DIR)
    message(FATAL_ERROR "run_consumer.cmake: MODE=package needs -DVKISECT_BINARY_DIR=<built vkisect tree>")
  endif()
  set(prefix ${WORK_DIR}/prefix)
  run_step(install ${CMAKE_COMMAND} --install ${VKISECT_BINARY_DIR} --prefix ${prefix} --config ${CONFIG})
  # The installed package must not point back into the trees it came from.
  file(GLOB package_files ${prefix}/lib*/cmake/vkisect/*.cmake)
  if(NOT package_files)
    message(FATAL_ERROR "consumer (${MODE}): no CMake package installed under ${prefix}")
  endif()
  foreach(f IN LISTS package_files)
    expect_absent(${f} "installed package file" ${VKISECT_SOURCE_DIR} ${VKISECT_BINARY_DIR})
  endforeach()
  foreach(doc LICENSE CHANGELOG.md)
    if(NOT EXISTS ${prefix}/share/doc/vkisect/${doc})
      message(FATAL_ERROR "consumer (${MODE}): ${doc} was not installed in ${prefix}/share/doc/vkisect")
    endif()
  endforeach()
  if(EXISTS ${prefix}/include/vkisect/generated OR EXISTS ${prefix}/include/shaders)
    message(FATAL_ERROR "consumer (${MODE}): generated shader headers were installed")
  endif()
  # Only the fresh prefix: no package registry, no vkisect_DIR from elsewhere.
  list(PREPEND prefix_path ${prefix})
  string(REPLACE ";" "\\;" prefix_arg "${prefix_path}")
  list(APPEND configure_args "-DCMAKE_PREFIX_PATH=${prefix_arg}"
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF)
  if(EXPECT_VERSION_REFUSED)
    # The package is there (installed above) but not of a compatible version:
    # find_package must say so, naming the version asked for.
    string(REPLACE ";" " " shown "${configure_args}")
    message(STATUS "consumer (${MODE}): configure, expecting version ${FIND_VERSION} refused: cmake ${shown}")
    execute_process(COMMAND ${CMAKE_COMMAND} ${configure_args} RESULT_VARIABLE result
                    OUTPUT_VARIABLE output ERROR_VARIABLE output)
    if(result EQUAL 0)
      message(FATAL_ERROR "consumer (${MODE}): find_package(vkisect ${FIND_VERSION}) was accepted:\n${output}")
    endif()
    string(FIND "${output}" "compatible with requested version \"${FIND_VERSION}\"" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "consumer (${MODE}): configure failed, but not by refusing version ${FIND_VERSION}:\n${output}")
    endif()
    message(STATUS "consumer (${MODE}): find_package(vkisect ${FIND_VERSION}) refused, as expected:\n${output}")
    return()
  endif()
  run_step(configure ${CMAKE_COMMAND} ${configure_args})
  file(STRINGS ${build}/CMakeCache.txt vkisect_dir REGEX "^vkisect_DIR:")
  string(REGEX REPLACE "^vkisect_DIR:[A-Z]+=" "" vkisect_dir "${vkisect_dir}")
  file(REAL_PATH ${vkisect_dir} vkisect_dir)
  file(REAL_PATH ${prefix} real_prefix)
  string(FIND "${vkisect_dir}/" "${real_prefix}/" at)
  if(NOT at EQUAL 0)
    message(FATAL_ERROR "consumer (${MODE}): found vkisect in ${vkisect_dir}, not in ${prefix}")
  endif()
elseif(MODE STREQUAL "subdirectory")
  if(prefix_path)
    string(REPLACE ";" "\\;" prefix_arg "${prefix_path}")
    list(APPEND configure_args "-DCMAKE_PREFIX_PATH=${prefix_arg}")
  endif()
  list(APPEND configure_args -DVKISECT_SOURCE_DIR=${VKISECT_SOURCE_DIR})
  run_step(configure ${CMAKE_COMMAND} ${configure_args})
  # As a subproject vkisect builds only its library: no tests, tools or install rules.
  file(STRINGS ${build}/CMakeCache.txt options REGEX "^VKISECT_(BUILD_TESTS|BUILD_TOOLS|INSTALL):BOOL=")
  foreach(option VKISECT_BUILD_TESTS VKISECT_BUILD_TOOLS VKISECT_INSTALL)
    if(NOT "${option}:BOOL=OFF" IN_LIST options)
      message(FATAL_ERROR "consumer (${MODE}): expected ${option}=OFF in the subproject, cache has: ${options}")
    endif()
  endforeach()
  foreach(dir tests tools)
    if(EXISTS ${build}/vkisect/${dir})
      message(FATAL_ERROR "consumer (${MODE}): the subproject configured vkisect's ${dir}")
    endif()
  endforeach()
  if(EXISTS ${build}/CTestTestfile.cmake OR EXISTS ${build}/vkisect/CTestTestfile.cmake)
    message(FATAL_ERROR "consumer (${MODE}): the subproject added tests")
  endif()
  expect_absent(${build}/vkisect/cmake_install.cmake "the subproject's install script" vkisectTargets include/vkisect)
else()
  message(FATAL_ERROR "run_consumer.cmake: MODE must be package or subdirectory, not '${MODE}'")
endif()

run_step(build ${CMAKE_COMMAND} --build ${build} --config ${CONFIG} ${parallel})

if(MODE STREQUAL "package")
  # The consumer compiled against the installed headers only.
  expect_absent(${build}/compile_commands.json "the consumer's compile commands"
    ${VKISECT_SOURCE_DIR}/host ${VKISECT_BINARY_DIR}/host generated/shaders)
endif()

set(exe)
foreach(candidate ${build}/consumer ${build}/${CONFIG}/consumer ${build}/consumer.exe ${build}/${CONFIG}/consumer.exe)
  if(NOT exe AND EXISTS ${candidate} AND NOT IS_DIRECTORY ${candidate})
    set(exe ${candidate})
  endif()
endforeach()
if(NOT exe)
  message(FATAL_ERROR "consumer (${MODE}): no consumer executable in ${build}")
endif()
run_step(run ${exe})
string(FIND "${step_output}" "consumer: ok" at)
if(at EQUAL -1)
  message(FATAL_ERROR "consumer (${MODE}): the consumer did not report ok:\n${step_output}")
endif()
