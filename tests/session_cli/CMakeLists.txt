file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
soilbin_test(NAME session_cli_test SOURCES ${_tests}
             DEPS soilbin::synth soilbin::io soilbin::core)
# The tests run the tools: build them first.
add_dependencies(session_cli_test soilbin-session soilbin-synth)
