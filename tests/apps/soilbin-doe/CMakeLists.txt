# soilbin-doe end to end (runs the built program; its commands' unit tests are in tests/optimize).
file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
soilbin_test(NAME doe_cli_test SOURCES ${_tests}
             DEPS soilbin::core soilbin::io nlohmann_json::nlohmann_json)
if(TARGET doe_cli_test)
  add_dependencies(doe_cli_test soilbin-doe)
endif()
