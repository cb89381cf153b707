# soilbin-calibrate end to end on the DEM: the reduced article calibration and known truth on the
# reduced repose test (tests/data/calib), ~10 DEM runs each: labelled long.
file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
if(TARGET soilbin-calibrate)
  soilbin_test(NAME calibrate_cli_test SOURCES ${_tests}
               DEPS soilbin::dem_scenario soilbin::core fmt::fmt nlohmann_json::nlohmann_json
               LABELS long)
  if(TARGET calibrate_cli_test)
    add_dependencies(calibrate_cli_test soilbin-calibrate)
  endif()
endif()
