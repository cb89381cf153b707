file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
soilbin_test(NAME dem_scenario_test SOURCES ${_tests} DEPS soilbin::dem_scenario soilbin::dem)
