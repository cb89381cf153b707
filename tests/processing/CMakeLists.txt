file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
soilbin_test(NAME processing_test SOURCES ${_tests}
             DEPS soilbin::processing soilbin::synth soilbin::archive soilbin::io soilbin::core)
