# Session processing. The 45-run sample session (sample_session_long_test.cpp) takes several
# seconds in the optimised build: processing_long_test, labelled `long`.
file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
file(GLOB _long_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_long_test.cpp")
list(REMOVE_ITEM _tests ${_long_tests})
soilbin_test(NAME processing_test SOURCES ${_tests} DEPS
             soilbin::processing soilbin::synth soilbin::archive soilbin::io soilbin::core)
soilbin_test(NAME processing_long_test SOURCES ${_long_tests} DEPS
             soilbin::processing soilbin::archive soilbin::io soilbin::core LABELS long)
