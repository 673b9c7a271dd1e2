# A project that uses vkisect the two ways a consumer can:
#   -DVKISECT_CONSUMER_MODE=package       find_package(vkisect CONFIG) from an
#                                         installed prefix (CMAKE_PREFIX_PATH)
#   -DVKISECT_CONSUMER_MODE=subdirectory  add_subdirectory of the source tree
#                                         (-DVKISECT_SOURCE_DIR=<vkisect>)
# and, optionally:
#   -DVKISECT_CONSUMER_CXX_STANDARD=20    the C++ standard the consumer sets
#                                         (empty: none, the compiler's default;
#                                         vkisect::vkisect must bring C++20)
#   -DVKISECT_CONSUMER_FIND_VERSION=0.1   package mode: find_package(vkisect 0.1),
#                                         which the package's version file judges
# Run by tests/consumer/run_consumer.cmake (ctest: consumer_*).
cmake_minimum_required(VERSION 3.25)
project(vkisect_consumer CXX)

set(VKISECT_CONSUMER_CXX_STANDARD "" CACHE STRING "C++ standard the consumer sets (empty: none)")
if(VKISECT_CONSUMER_CXX_STANDARD)
  set(CMAKE_CXX_STANDARD ${VKISECT_CONSUMER_CXX_STANDARD})
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
endif()

set(VKISECT_CONSUMER_MODE package CACHE STRING "How to get vkisect: package or subdirectory")
set_property(CACHE VKISECT_CONSUMER_MODE PROPERTY STRINGS package subdirectory)
set(VKISECT_CONSUMER_FIND_VERSION "" CACHE STRING "package mode: the version find_package asks for (empty: any)")

if(VKISECT_CONSUMER_MODE STREQUAL "package")
  find_package(vkisect ${VKISECT_CONSUMER_FIND_VERSION} CONFIG REQUIRED)
  message(STATUS "vkisect ${vkisect_VERSION} from ${vkisect_DIR}")
elseif(VKISECT_CONSUMER_MODE STREQUAL "subdirectory")
  if(NOT VKISECT_SOURCE_DIR)
    message(FATAL_ERROR "VKISECT_CONSUMER_MODE=subdirectory needs -DVKISECT_SOURCE_DIR=<vkisect source tree>")
  endif()
  add_subdirectory(${VKISECT_SOURCE_DIR} vkisect)
else()
  message(FATAL_ERROR "VKISECT_CONSUMER_MODE must be package or subdirectory, not '${VKISECT_CONSUMER_MODE}'")
endif()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE vkisect::vkisect)
