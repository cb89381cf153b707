file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
soilbin_test(NAME calibration_tests_test SOURCES ${_tests} DEPS soilbin::calibration_tests
             soilbin::dem LABELS long)
