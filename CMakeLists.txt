cmake_minimum_required(VERSION 3.22)
project(radiance VERSION 0.1.0 LANGUAGES CXX)

# ---------------------------------------------------------------------------------------------------------------------
# Radiance: a deterministic SDF raymarching benchmark.
#
# Determinism rules that every target honours (docs/ARCHITECTURE.md explains why):
#   * float32 arithmetic is never contracted into FMA (-ffp-contract=off) and never reassociated (no fast-math);
#   * no libm transcendental functions in simulation or shading code;
#   * the host is little-endian (checked at compile time where raw memory is hashed).
# ---------------------------------------------------------------------------------------------------------------------

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RADIANCE_WERROR "Treat warnings as errors" OFF)
option(RADIANCE_TESTS "Build the test suite" ON)
option(RADIANCE_BENCHMARKS "Build the micro-benchmarks (Google Benchmark)" ON)
option(RADIANCE_FUZZ "Build the libFuzzer targets (clang only)" OFF)
option(RADIANCE_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

# One interface target carries the flags every Radiance target must share.
add_library(radiance_flags INTERFACE)
target_compile_options(radiance_flags INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -ffp-contract=off -fno-fast-math -fno-unsafe-math-optimizations)
if(RADIANCE_WERROR)
  target_compile_options(radiance_flags INTERFACE -Werror)
endif()
if(RADIANCE_SANITIZE)
  target_compile_options(radiance_flags INTERFACE -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(radiance_flags INTERFACE -fsanitize=address,undefined)
endif()
# Recorded into every trace so a bug report says exactly which build produced it.
string(TOUPPER "${CMAKE_BUILD_TYPE}" _bt)
string(JOIN " " _build_flags ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${_bt}} -ffp-contract=off)
string(STRIP "${_build_flags}" _build_flags)  # no leading space where CMAKE_CXX_FLAGS is empty or starts with one
target_compile_definitions(radiance_flags INTERFACE
  RADIANCE_VERSION="${PROJECT_VERSION}"
  RADIANCE_BUILD_TYPE="${CMAKE_BUILD_TYPE}"
  RADIANCE_BUILD_FLAGS="${_build_flags}")

find_package(glm REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)

include(tools/components.cmake)
add_subdirectory(base)
add_subdirectory(shade)
add_subdirectory(sim)
add_subdirectory(replay)
add_subdirectory(frame)
add_subdirectory(render_cpu)
add_subdirectory(render_gpu)
add_subdirectory(tools)

if(RADIANCE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
