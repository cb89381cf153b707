# dem: the compact DEM core (Hertz-Mindlin + effect catalogue, meshes, checkpoints).
# Depends on core, Eigen and OpenMP only (docs/architecture.md).
file(GLOB _effect_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/effects/*.cpp")
soilbin_library(NAME dem PUBLIC_DEPS soilbin::core Eigen3::Eigen)
target_sources(soilbin_dem PRIVATE ${_effect_srcs})
# Every plug-in names its parameters and state Param, kParams, State in its own anonymous
# namespace (the pattern of docs/dem-adding-an-effect.md), so a unity build (SOILBIN_UNITY)
# compiles each on its own.
set_source_files_properties(${_effect_srcs} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
# Each effect registers itself in its own file (SOILBIN_REGISTER_EFFECT(Class, order), see
# src/effects/builtin_effects.h); the catalogue's table is collected from those lines at build
# time, so adding an effect is its file, its test and its docs section.
set(_effect_list "${CMAKE_CURRENT_BINARY_DIR}/generated/effect_list.inc")
string(REPLACE ";" "|" _effect_srcs_bar "${_effect_srcs}")
add_custom_command(
  OUTPUT "${_effect_list}"
  COMMAND ${CMAKE_COMMAND} "-DSOURCES=${_effect_srcs_bar}" "-DOUTPUT=${_effect_list}" -P
          "${PROJECT_SOURCE_DIR}/cmake/GenerateEffectList.cmake"
  DEPENDS ${_effect_srcs} "${PROJECT_SOURCE_DIR}/cmake/GenerateEffectList.cmake"
  COMMENT "Collecting the registered DEM effects"
  VERBATIM)
target_sources(soilbin_dem PRIVATE "${_effect_list}")
target_include_directories(soilbin_dem PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
if(OpenMP_CXX_FOUND)
  target_link_libraries(soilbin_dem PUBLIC OpenMP::OpenMP_CXX)
endif()
# The inner loops take many square roots; without errno they compile to the bare instruction
# (same, correctly rounded result). Portable: no -march, no fast-math. The flag defines
# __NO_MATH_ERRNO__, so these files cannot use the library's precompiled header (SOILBIN_PCH).
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(
    src/simulation_impl.cpp src/neighbor_list.cpp src/wall_contacts.cpp src/pair_forces.cpp
    src/integrator.cpp src/active_zone.cpp src/energy_ledger.cpp src/pair_kernel.cpp PROPERTIES COMPILE_OPTIONS
    -fno-math-errno SKIP_PRECOMPILE_HEADERS ON)
  # The vectorised pair kernel (src/pair_kernel.h) selects between the two sides of each branch
  # of the contact law; GCC speculates the comparisons and divisions of a select only when
  # floating-point exceptions may not trap. Value-preserving (no reassociation, no reciprocal,
  # signed zeros and NaN kept): only the exception flags, which nothing reads, may differ.
  set_property(SOURCE src/pair_kernel.cpp APPEND PROPERTY COMPILE_OPTIONS -fno-trapping-math)
endif()
