# The calibration virtual tests. Files ending in _long_test.cpp run DEM physics for seconds each
# (cone, compression, repose; the coarse-graining check of the compression curve and the angle of
# repose at two particle sizes): they form calibration_tests_long_test, labelled long (the
# sanitizer pass skips them). The others (soilbin-labtests' commands, no physics) are unit tests.
file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
file(GLOB _long_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_long_test.cpp")
list(REMOVE_ITEM _tests ${_long_tests})
soilbin_test(NAME calibration_tests_test SOURCES ${_tests}
             DEPS soilbin::calibration_tests soilbin::io)
soilbin_test(NAME calibration_tests_long_test SOURCES ${_long_tests}
             DEPS soilbin::calibration_tests soilbin::dem LABELS long)
