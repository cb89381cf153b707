# calib: synthetic calibrations with known truth (fast), the calibration file and the soil-model
# mapping, and the DEM model on a column of about a hundred particles (seconds). The end-to-end
# DEM calibrations run the tool: tests/apps/soilbin-calibrate (long).
file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
soilbin_test(NAME calib_test SOURCES ${_tests} DEPS soilbin::calib soilbin::dem_scenario)
