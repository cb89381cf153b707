# soilbin-labtests' usage, errors and table (runs the built program; no physics: unit label).
file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
soilbin_test(NAME labtests_cli_test SOURCES ${_tests} DEPS soilbin::core)
if(TARGET labtests_cli_test)
  add_dependencies(labtests_cli_test soilbin-labtests)
endif()
