# dem: the compact DEM core (Hertz-Mindlin + effect catalogue, meshes, checkpoints).
# Depends on core, Eigen and OpenMP only (docs/architecture.md).
file(GLOB _effect_srcs CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/effects/*.cpp")
soilbin_library(NAME dem PUBLIC_DEPS soilbin::core Eigen3::Eigen)
target_sources(soilbin_dem PRIVATE ${_effect_srcs})
if(OpenMP_CXX_FOUND)
  target_link_libraries(soilbin_dem PUBLIC OpenMP::OpenMP_CXX)
endif()
# The inner loops take many square roots; without errno they compile to the bare instruction
# (same, correctly rounded result). Portable: no -march, no fast-math.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/simulation_impl.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
endif()
