cmake_minimum_required(VERSION 3.25)
project(wingrock VERSION 0.1.0 LANGUAGES C CXX)

# wingrock: CFD -> reduced-order models -> bifurcation analysis of wing rock.
# Modules are library targets with one-way dependencies (docs/architecture.md):
#   rom -> dynamics -> identification <- datasets ; apps wires them together.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(WINGROCK_BUILD_TESTS "Build the ctest suite" ON)
option(WINGROCK_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(WingrockDependencies)
include(WingrockTargets)

add_subdirectory(rom)
add_subdirectory(dynamics)
add_subdirectory(datasets)
add_subdirectory(identification)
add_subdirectory(fullorder)
add_subdirectory(apps)

if(WINGROCK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(WINGROCK_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
