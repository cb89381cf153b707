# soilbin-diagnose end to end (runs the built program; its commands' unit tests are in
# tests/diagnose).
file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
soilbin_test(NAME diagnose_cli_test SOURCES ${_tests} DEPS soilbin::core soilbin::io)
if(TARGET diagnose_cli_test)
  add_dependencies(diagnose_cli_test soilbin-diagnose)
endif()
