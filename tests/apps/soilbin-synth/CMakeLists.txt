# soilbin-synth end to end (runs the built program; its generators' unit tests are in tests/synth).
file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
soilbin_test(NAME synth_cli_test SOURCES ${_tests} DEPS soilbin::core)
if(TARGET synth_cli_test)
  add_dependencies(synth_cli_test soilbin-synth)
endif()
