# Helpers that give every soilbin target the same shape.

# Warning and sanitizer flags shared by every target.
add_library(soilbin_build_flags INTERFACE)
target_compile_options(soilbin_build_flags INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${SOILBIN_WERROR}>:-Werror>)
if(SOILBIN_SANITIZE)
  # -Wno-maybe-uninitialized: with -fsanitize at -O1, g++ 12 warns inside libstdc++'s std::regex
  # and std::function (false positives the instrumentation causes; the optimised -Werror build
  # keeps the warning).
  target_compile_options(soilbin_build_flags INTERFACE -fsanitize=address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined
                         $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
  target_link_options(soilbin_build_flags INTERFACE -fsanitize=address,undefined)
endif()
# The fuzz preset (clang): every library instrumented for libFuzzer's coverage, with ASan+UBSan
# so that a memory error or undefined behaviour is a crash the fuzzer keeps.
if(SOILBIN_FUZZ)
  target_compile_options(soilbin_build_flags INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(soilbin_build_flags INTERFACE -fsanitize=address,undefined)
endif()

# Precompiled headers (SOILBIN_PCH, on in the ci preset): the libraries share one
# precompiled header of the standard library and {fmt}, the test binaries one that adds
# GoogleTest; each is compiled once and force-included into every source of the targets that
# reuse it (`REUSE_FROM`). A precompiled header is only valid in a compile with the same flags, so
# there is one per set of flags: -fPIC (libraries) or not (test executables), and with or
# without -fopenmp (what links soilbin::dem gets OpenMP's flags): soilbin_lib_pch,
# soilbin_lib_omp_pch, soilbin_test_pch, soilbin_test_omp_pch. Which one a target gets is decided
# at the end of the configure (soilbin_apply_pch, called by the top-level CMakeLists.txt), once
# every target's dependencies are known. Only headers that nearly every file already includes
# are in them (counted with `g++ -M`, docs/reliability.md): a header most files do not include
# (nlohmann/json, Eigen, OpenCV) would cost those files more to load than it saves the rest, and
# would let a library use a dependency it does not declare. The code is the same with and
# without: the headers are ones the sources include, compiled with the same flags; a
# precompiled header that does not match a compile's flags is an error (-Winvalid-pch with
# -Werror), never a silent fallback. The cost: a missing #include of one of these headers goes
# unseen in a PCH build; the default preset (no PCH) sees it.
set(SOILBIN_PCH_STD_HEADERS <algorithm> <array> <cmath> <filesystem> <functional> <iomanip>
    <limits> <map> <memory> <numbers> <optional> <sstream> <string> <string_view> <tuple>
    <unordered_map> <utility> <variant> <vector> <fmt/format.h>)
if(SOILBIN_PCH)
  set(_anchor "${CMAKE_BINARY_DIR}/soilbin_pch_anchor.cpp")
  file(CONFIGURE OUTPUT "${_anchor}" CONTENT "// The one source of a precompiled-header target.\n")
  set(_variants lib)
  if(SOILBIN_BUILD_TESTS)
    list(APPEND _variants test)
  endif()
  foreach(kind IN LISTS _variants)
    set(_omp "")
    if(OpenMP_CXX_FOUND)
      set(_omp _omp)
    endif()
    foreach(suffix "" ${_omp})
      set(_pch soilbin_${kind}${suffix}_pch)
      add_library(${_pch} STATIC "${_anchor}")
      target_link_libraries(${_pch} PRIVATE fmt::fmt soilbin_build_flags)
      if(suffix)
        target_link_libraries(${_pch} PRIVATE OpenMP::OpenMP_CXX)
      endif()
      if(kind STREQUAL "lib")
        set_target_properties(${_pch} PROPERTIES POSITION_INDEPENDENT_CODE ON)
        target_precompile_headers(${_pch} PRIVATE ${SOILBIN_PCH_STD_HEADERS})
      else()
        target_link_libraries(${_pch} PRIVATE GTest::gtest)
        target_precompile_headers(${_pch} PRIVATE ${SOILBIN_PCH_STD_HEADERS} <gtest/gtest.h>)
      endif()
    endforeach()
  endforeach()
endif()

# True in `out` when `target` is compiled with -fopenmp: its own link libraries (private ones
# included) and, from there, the public interface of each dependency, as CMake propagates
# compile options ($<LINK_ONLY:...> entries carry none).
function(_soilbin_compiles_with_openmp out target)
  set(${out} FALSE PARENT_SCOPE)
  get_target_property(_todo ${target} LINK_LIBRARIES)
  set(_seen "")
  while(_todo)
    list(POP_FRONT _todo _t)
    if(NOT _t OR _t MATCHES "^\\$<LINK_ONLY:" OR _t IN_LIST _seen OR NOT TARGET "${_t}")
      continue()
    endif()
    list(APPEND _seen "${_t}")
    get_target_property(_aliased ${_t} ALIASED_TARGET)
    if(_aliased)
      list(APPEND _todo ${_aliased})
      continue()
    endif()
    get_target_property(_opts ${_t} INTERFACE_COMPILE_OPTIONS)
    if(_opts MATCHES "-fopenmp")
      set(${out} TRUE PARENT_SCOPE)
      return()
    endif()
    get_target_property(_deps ${_t} INTERFACE_LINK_LIBRARIES)
    if(_deps)
      list(APPEND _todo ${_deps})
    endif()
  endwhile()
endfunction()

# Gives every library and test binary made by the helpers below its precompiled header (see
# SOILBIN_PCH above). Called once, at the end of the top-level CMakeLists.txt.
function(soilbin_apply_pch)
  if(NOT SOILBIN_PCH)
    return()
  endif()
  foreach(kind lib test)
    get_property(_targets GLOBAL PROPERTY SOILBIN_PCH_${kind}_TARGETS)
    foreach(t IN LISTS _targets)
      _soilbin_compiles_with_openmp(_omp ${t})
      if(_omp)
        target_precompile_headers(${t} REUSE_FROM soilbin_${kind}_omp_pch)
      else()
        target_precompile_headers(${t} REUSE_FROM soilbin_${kind}_pch)
      endif()
    endforeach()
  endforeach()
endfunction()

# A folder that is still being written (no sources yet, or a dependency that is not a target)
# is skipped with a warning instead of failing the whole configure, so that work in progress in
# one folder never blocks building the others. scripts/test fails when a configure reports one:
# a finished tree has none.
function(soilbin_skip_incomplete why)
  message(WARNING "soilbin-incomplete: ${why}; skipped")
endfunction()

# True in `out` when one of the dependencies given is switched off (SOILBIN_WITH_* options in
# cmake/SoilbinDependencies.cmake): a third-party target of a part that is off, or a soilbin::
# library that was not built for that reason. Dependencies are looked up when the dependent is
# added: libraries are added in the order of their folder names, apps and tests after them.
function(soilbin_switched_off out name)
  set(${out} FALSE PARENT_SCOPE)
  get_property(_reported GLOBAL PROPERTY SOILBIN_REPORTED_OFF)
  get_property(_off_targets GLOBAL PROPERTY SOILBIN_SWITCHED_OFF)
  foreach(dep IN LISTS ARGN)
    if(dep IN_LIST SOILBIN_OFF_DEPS OR dep IN_LIST _off_targets)
      if(NOT name IN_LIST _reported)
        message(STATUS "soilbin: ${name} not built: it needs ${dep}, which this build switches off")
        set_property(GLOBAL APPEND PROPERTY SOILBIN_REPORTED_OFF ${name})
      endif()
      set(${out} TRUE PARENT_SCOPE)
      return()
    endif()
  endforeach()
endfunction()

# True in `out` when every source exists and every soilbin:: dependency is a target.
function(soilbin_inputs_ready out name)
  set(${out} TRUE PARENT_SCOPE)
  soilbin_switched_off(_off ${name} ${ARGN})
  if(_off)
    set(${out} FALSE PARENT_SCOPE)
    return()
  endif()
  foreach(src IN LISTS ARGN)
    if(src MATCHES "^soilbin::")
      if(NOT TARGET ${src})
        soilbin_skip_incomplete("${name} needs ${src}, which is not built")
        set(${out} FALSE PARENT_SCOPE)
        return()
      endif()
    elseif(src MATCHES "\\.(cpp|cc|c)$" AND NOT IS_ABSOLUTE "${src}"
           AND NOT EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${src}")
      soilbin_skip_incomplete("${name}: ${src} does not exist yet")
      set(${out} FALSE PARENT_SCOPE)
      return()
    endif()
  endforeach()
  if(NOT ARGN)
    set(${out} FALSE PARENT_SCOPE)
  endif()
endfunction()

# soilbin_library(NAME <name> [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Builds libs/<name>/src/*.cpp into target soilbin_<name> with ALIAS soilbin::<name>; public
# headers live in libs/<name>/include/soilbin/<name>/. A macro, so that when the library is
# switched off (SOILBIN_WITH_* options) the rest of the folder's CMakeLists.txt is skipped too.
macro(soilbin_library)
  _soilbin_library(${ARGN})
  if(SOILBIN_FOLDER_SWITCHED_OFF)
    return()
  endif()
endmacro()
function(_soilbin_library)
  cmake_parse_arguments(ARG "" "NAME" "PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(SOILBIN_FOLDER_SWITCHED_OFF FALSE PARENT_SCOPE)
  soilbin_switched_off(_off soilbin::${ARG_NAME} ${ARG_PUBLIC_DEPS} ${ARG_PRIVATE_DEPS})
  if(_off OR ARG_NAME IN_LIST SOILBIN_OFF_LIBS)
    if(NOT _off)
      message(STATUS "soilbin: soilbin::${ARG_NAME} not built: this build switches its part off")
    endif()
    set_property(GLOBAL APPEND PROPERTY SOILBIN_SWITCHED_OFF soilbin::${ARG_NAME})
    set(SOILBIN_FOLDER_SWITCHED_OFF TRUE PARENT_SCOPE)
    return()
  endif()
  file(GLOB _srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
  if(NOT _srcs)
    soilbin_skip_incomplete("library ${ARG_NAME} has no src/*.cpp yet")
    return()
  endif()
  set(_target soilbin_${ARG_NAME})
  add_library(${_target} STATIC ${_srcs})
  add_library(soilbin::${ARG_NAME} ALIAS ${_target})
  target_include_directories(${_target} PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include"
                             PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
  target_link_libraries(${_target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS}
                        soilbin_build_flags)
  set_target_properties(${_target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  set_property(GLOBAL APPEND PROPERTY SOILBIN_PCH_lib_TARGETS ${_target})
endfunction()

# soilbin_app(NAME <program-name> SOURCES ... DEPS ...): a thin command-line main over libs/.
# A macro for the same reason as soilbin_library.
macro(soilbin_app)
  _soilbin_app(${ARGN})
  if(SOILBIN_FOLDER_SWITCHED_OFF)
    return()
  endif()
endmacro()
function(_soilbin_app)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS" ${ARGN})
  soilbin_switched_off(_off ${ARG_NAME} ${ARG_DEPS})
  set(SOILBIN_FOLDER_SWITCHED_OFF ${_off} PARENT_SCOPE)
  soilbin_inputs_ready(_ready ${ARG_NAME} ${ARG_SOURCES} ${ARG_DEPS})
  if(NOT ARG_SOURCES)
    soilbin_skip_incomplete("${ARG_NAME} has no sources yet")
    return()
  elseif(NOT _ready)
    return()
  endif()
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_DEPS} soilbin_build_flags)
  set_target_properties(${ARG_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
endfunction()

# soilbin_test(NAME <name> SOURCES ... DEPS ... [LABELS <label>]): one GoogleTest binary, each
# test a CTest case labelled `unit` or the one label given. The label `long` marks tests that run
# physics for more than a few seconds in an optimised build: the sanitizer preset (a Debug build,
# 10-30x slower) skips them, so CI stays inside its budget while the optimised pass runs them all.
function(soilbin_test)
  cmake_parse_arguments(ARG "" "NAME" "SOURCES;DEPS;LABELS" ${ARGN})
  soilbin_inputs_ready(_ready ${ARG_NAME} ${ARG_SOURCES} ${ARG_DEPS})
  if(NOT ARG_SOURCES)
    soilbin_skip_incomplete("${ARG_NAME} has no sources yet")
    return()
  elseif(NOT _ready)
    return()
  endif()
  # One label per test: gtest_discover_tests flattens a list-valued property, so "unit;long"
  # would not survive. `unit` unless the caller names another.
  set(_label unit)
  if(ARG_LABELS)
    list(LENGTH ARG_LABELS _n)
    if(_n GREATER 1)
      message(FATAL_ERROR "soilbin_test(${ARG_NAME}): one label only, got ${ARG_LABELS}")
    endif()
    set(_label ${ARG_LABELS})
  endif()
  # The sanitizer pass never runs `long` tests (CMakePresets.json), so it does not build them:
  # callers guard anything they add to such a target with if(TARGET ...).
  if(SOILBIN_SANITIZE AND _label STREQUAL "long")
    return()
  endif()
  add_executable(${ARG_NAME} ${ARG_SOURCES})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_DEPS} soilbin_test_util GTest::gtest
                        GTest::gtest_main soilbin_build_flags)
  set_target_properties(${ARG_NAME} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/tests")
  # Under the sanitizers the test files themselves compile at -O0 (the last -O wins): their own
  # work is setup and assertions, still instrumented by ASan and UBSan, while the code under
  # test, the libraries and the tools, keeps the preset's -O1. Measured: 0.49 of the compile CPU
  # on one test batch, 0.70 over all test files in a clean clone (docs/reliability.md).
  if(SOILBIN_SANITIZE)
    target_compile_options(${ARG_NAME} PRIVATE -O0)
  endif()
  set_property(GLOBAL APPEND PROPERTY SOILBIN_PCH_test_TARGETS ${ARG_NAME})
  gtest_discover_tests(${ARG_NAME} DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "SOILBIN_BIN_DIR=${CMAKE_BINARY_DIR}/bin"
                                  LABELS ${_label})
endfunction()

# soilbin_embed_schema(TARGET <target> SCHEMA <name> CONSTANT <kName>): embeds
# data_schema/<name>.schema.json into <target> as `inline constexpr std::string_view <kName>` in
# the generated header "schemas/<name>_schema.h" (namespace soilbin::schemas), for io's
# configuration loader (io/config_file.h). Reconfigures when the schema changes.
function(soilbin_embed_schema)
  cmake_parse_arguments(ARG "" "TARGET;SCHEMA;CONSTANT" "" ${ARGN})
  if(NOT TARGET ${ARG_TARGET})
    return()
  endif()
  set(_file "${PROJECT_SOURCE_DIR}/data_schema/${ARG_SCHEMA}.schema.json")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_file}")
  file(READ "${_file}" _text)
  set(_dir "${CMAKE_CURRENT_BINARY_DIR}/generated_schemas")
  string(TOUPPER "${ARG_SCHEMA}" _guard)
  file(CONFIGURE OUTPUT "${_dir}/schemas/${ARG_SCHEMA}_schema.h" CONTENT
"// Generated by soilbin_embed_schema from data_schema/${ARG_SCHEMA}.schema.json.
#ifndef SOILBIN_SCHEMAS_${_guard}_SCHEMA_H_
#define SOILBIN_SCHEMAS_${_guard}_SCHEMA_H_
#include <string_view>
namespace soilbin::schemas {
inline constexpr std::string_view ${ARG_CONSTANT} = R\"soilbin_schema(@_text@)soilbin_schema\";
}  // namespace soilbin::schemas
#endif  // SOILBIN_SCHEMAS_${_guard}_SCHEMA_H_
" @ONLY)
  target_include_directories(${ARG_TARGET} PRIVATE "${_dir}")
endfunction()
