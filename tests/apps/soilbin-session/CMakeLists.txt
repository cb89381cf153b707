# soilbin-session end to end (runs the built program on synthetic sessions; the report in
# headless Chromium).
file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
soilbin_test(NAME session_cli_test SOURCES ${_tests}
             DEPS soilbin::synth soilbin::io soilbin::core)
# The tests run the tools: build them first.
if(TARGET session_cli_test)
  add_dependencies(session_cli_test soilbin-session soilbin-synth)
endif()
