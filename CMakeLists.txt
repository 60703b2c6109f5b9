# footfollow: deterministic person-following firmware for a Pioneer 3-DX.
#
# Targets
#   footfollow::firmware   pure core (no OS, no OpenCV); installs with find_package(footfollow)
#   footfollow::hal        device interfaces, wire codecs, Linux backends, fakes and the sim world
#   footfollow             the firmware program (real or simulated devices)
#   footfollow-tool        host tools (OpenCV): offline tracking, overlays, dumps
cmake_minimum_required(VERSION 3.25)
project(footfollow VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(FF_BUILD_TESTS      "Build the gtest suites"                         ON)
option(FF_BUILD_PLATFORM   "Build platform services and the programs"       ON)
option(FF_BUILD_TOOLS      "Build footfollow-tool (needs OpenCV)"           ON)
option(FF_BUILD_BENCHMARKS "Build the benchmark programs (needs OpenCV)"    ON)

include(cmake/FootfollowFlags.cmake)
include(GNUInstallDirs)
include(cmake/FootfollowFirmware.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(hwy REQUIRED)

add_subdirectory(firmware)
add_subdirectory(hal)
if(FF_BUILD_PLATFORM)
  add_subdirectory(platform)
endif()

if(FF_BUILD_TESTS)
  enable_testing()
  include(cmake/FootfollowTesting.cmake)
  add_subdirectory(tests)
endif()

include(cmake/FootfollowInstall.cmake)
