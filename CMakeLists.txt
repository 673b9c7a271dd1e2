cmake_minimum_required(VERSION 3.25)
project(vkisect VERSION 0.1.0 DESCRIPTION "Segment and ray intersections on Vulkan compute" LANGUAGES CXX)

option(VKISECT_BUILD_TESTS "Build the vkisect test suite" ${PROJECT_IS_TOP_LEVEL})
option(VKISECT_BUILD_TOOLS "Build the vkisect command-line tools" ${PROJECT_IS_TOP_LEVEL})
option(VKISECT_INSTALL "Generate vkisect's install rules (library, headers, CMake package)" ${PROJECT_IS_TOP_LEVEL})

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Vulkan REQUIRED COMPONENTS glslangValidator)
find_package(glm CONFIG REQUIRED)
find_package(Threads REQUIRED)

include(GNUInstallDirs)
include(cmake/VkisectShaders.cmake)

# Warnings for everything vkisect compiles; -ffp-contract=off keeps the C++
# reference from fusing a*b+c, as the `precise` values in the shaders do.
add_library(vkisect_build_flags INTERFACE)
target_compile_options(vkisect_build_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow -ffp-contract=off)

add_subdirectory(host)
if(VKISECT_INSTALL)
  # find_package(vkisect CONFIG) from <prefix>/lib/cmake/vkisect: the library,
  # the public headers and vkisect::vkisect (the shaders are embedded in the
  # library; their generated headers stay in the build tree).
  include(CMakePackageConfigHelpers)
  set(VKISECT_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/vkisect)
  install(TARGETS vkisect EXPORT vkisectTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY host/include/vkisect DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
  install(EXPORT vkisectTargets NAMESPACE vkisect:: DESTINATION ${VKISECT_CMAKE_DIR})
  configure_package_config_file(cmake/vkisectConfig.cmake.in ${PROJECT_BINARY_DIR}/vkisectConfig.cmake
    INSTALL_DESTINATION ${VKISECT_CMAKE_DIR})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/vkisectConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/vkisectConfig.cmake ${PROJECT_BINARY_DIR}/vkisectConfigVersion.cmake
    DESTINATION ${VKISECT_CMAKE_DIR})
  install(FILES LICENSE CHANGELOG.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
endif()
if(VKISECT_BUILD_TOOLS)
  add_subdirectory(tools)
endif()
if(VKISECT_BUILD_TESTS)
  if(NOT VKISECT_BUILD_TOOLS)
    message(FATAL_ERROR "VKISECT_BUILD_TESTS needs VKISECT_BUILD_TOOLS=ON (the tests run the CLI and use its scene generators)")
  endif()
  enable_testing()
  add_subdirectory(tests)
endif()
