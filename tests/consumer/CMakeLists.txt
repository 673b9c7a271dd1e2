# A project that uses vkisect the two ways a consumer can:
#   -DVKISECT_CONSUMER_MODE=package       find_package(vkisect CONFIG) from an
#                                         installed prefix (CMAKE_PREFIX_PATH)
#   -DVKISECT_CONSUMER_MODE=subdirectory  add_subdirectory of the source tree
#                                         (-DVKISECT_SOURCE_DIR=<vkisect>)
# Run by tests/consumer/run_consumer.cmake (ctest: consumer_*).
cmake_minimum_required(VERSION 3.25)
project(vkisect_consumer CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

set(VKISECT_CONSUMER_MODE package CACHE STRING "How to get vkisect: package or subdirectory")
set_property(CACHE VKISECT_CONSUMER_MODE PROPERTY STRINGS package subdirectory)

if(VKISECT_CONSUMER_MODE STREQUAL "package")
  find_package(vkisect CONFIG REQUIRED)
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
