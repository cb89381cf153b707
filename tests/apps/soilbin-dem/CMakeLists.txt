# soilbin-dem end to end: *_test.cpp (flags, usage errors, a 300-step run and its restart; no
# soil-bin DEM) form soilbin_dem_cli_test; *_long_test.cpp (the diagnosis hand-over sweep and the
# resolution check on tiny bins: DEM runs of seconds to minutes) form soilbin_dem_cli_long_test,
# labelled long.
file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
file(GLOB _long CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_long_test.cpp")
list(REMOVE_ITEM _tests ${_long})
soilbin_test(NAME soilbin_dem_cli_test SOURCES ${_tests}
             DEPS soilbin::soil_bin soilbin::dem soilbin::core)
soilbin_test(NAME soilbin_dem_cli_long_test SOURCES ${_long}
             DEPS soilbin::soil_bin soilbin::io soilbin::core nlohmann_json::nlohmann_json
             LABELS long)
foreach(_t soilbin_dem_cli_test soilbin_dem_cli_long_test)
  if(TARGET ${_t})
    add_dependencies(${_t} soilbin-dem)
  endif()
endforeach()
