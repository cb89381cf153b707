# The soil bin's tests. Files ending in _long_test.cpp run DEM for seconds to minutes (the tiny
# bin's physics, LIGGGHTS over MPI against the bundled engine, the mirror plane with the active
# zone through soilbin-dem): they form soil_bin_long_test, labelled `long` (the sanitizer build
# skips them); the rest is soil_bin_test.
file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
file(GLOB _long_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_long_test.cpp")
list(REMOVE_ITEM _tests ${_long_tests})
soilbin_test(NAME soil_bin_test SOURCES ${_tests}
             DEPS soilbin::soil_bin soilbin::sweep soilbin::dem soilbin::core)
soilbin_test(NAME soil_bin_long_test SOURCES ${_long_tests}
             DEPS soilbin::soil_bin soilbin::sweep soilbin::signal soilbin::core LABELS long)
if(TARGET soil_bin_long_test)
  add_dependencies(soil_bin_long_test soilbin-dem)
endif()
