file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
soilbin_test(NAME synth_test SOURCES ${_tests}
             DEPS soilbin::synth soilbin::io soilbin::signal soilbin::session soilbin::imaging)
