cmake_minimum_required(VERSION 3.25)
project(soilbin VERSION 0.1.0 DESCRIPTION "Soil-tool interaction research toolkit" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(SOILBIN_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(SOILBIN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SOILBIN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SOILBIN_BUILD_BENCHMARKS "Build the google/benchmark programs" ON)
option(SOILBIN_PCH "Precompiled headers for the libraries and the tests (g++; on in the ci preset)" OFF)
option(SOILBIN_FUZZ "Build the libFuzzer harnesses, target fuzzers (clang; the fuzz preset)" OFF)
option(SOILBIN_UNITY "Unity build: each target's files compiled 16 at a time as one (the CI presets)" OFF)

# A unity build compiles up to 16 of a target's .cpp files as one translation unit, so the
# headers and the inline and template code they share (std, {fmt}, GoogleTest, json) are parsed
# and optimised once per batch instead of once per file: the asan preset's compile CPU fell to
# 0.73 of file by file on 29 targets (docs/reliability.md, "What CI costs"; ci not measured apart). The code is the same; what it asks of
# the sources is that two files of one target never define the same name in an anonymous
# namespace (shared constants live in soilbin/core/numbers.h). A file that must keep its own
# names (the DEM effect plug-ins, each with its Param and kParams) or its own flags (those with
# COMPILE_OPTIONS, which CMake never batches) stays a file of its own. The default and debug
# presets keep one file at a time: incremental rebuilds stay small and a missing #include shows.
if(SOILBIN_UNITY)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 16)
endif()

# ccache caches a compile that uses a precompiled header only with these sloppiness settings
# (it cannot see what the .gch defines, and the .gch is newer than the compile's start); without
# them every such compile is uncached. CI builds without ccache, developers with it.
if(SOILBIN_PCH AND CMAKE_CXX_COMPILER_LAUNCHER MATCHES "ccache")
  set(_sloppiness pch_defines,time_macros,include_file_mtime,include_file_ctime)
  if(DEFINED ENV{CCACHE_SLOPPINESS})
    string(APPEND _sloppiness ",$ENV{CCACHE_SLOPPINESS}")
  endif()
  set(CMAKE_CXX_COMPILER_LAUNCHER env "CCACHE_SLOPPINESS=${_sloppiness}"
      ${CMAKE_CXX_COMPILER_LAUNCHER})
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(SoilbinDependencies)
include(SoilbinHelpers)

# Every library, app, test and benchmark folder that has a CMakeLists.txt is part of the build.
# Libraries declare their own dependencies (see cmake/SoilbinHelpers.cmake), so the order in which
# the folders are added does not matter; the dependency rules are in docs/architecture.md.
foreach(area libs apps)
  file(GLOB _dirs LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/${area}/*")
  list(SORT _dirs)
  foreach(dir IN LISTS _dirs)
    if(EXISTS "${dir}/CMakeLists.txt")
      add_subdirectory("${dir}")
    endif()
  endforeach()
endforeach()

if(SOILBIN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SOILBIN_FUZZ AND NOT SOILBIN_BUILD_TESTS)  # With the tests, tests/ adds it.
  add_subdirectory(tests/fuzz)
endif()
if(SOILBIN_BUILD_BENCHMARKS AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/benchmarks/CMakeLists.txt")
  add_subdirectory(benchmarks)
endif()
# Every target is known now: each library and test gets its precompiled header (SOILBIN_PCH).
soilbin_apply_pch()
