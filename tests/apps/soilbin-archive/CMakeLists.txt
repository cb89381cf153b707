file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
soilbin_test(NAME archive_cli_test SOURCES ${_tests}
             DEPS soilbin::core soilbin::io nlohmann_json::nlohmann_json)
if(TARGET archive_cli_test)
  add_dependencies(archive_cli_test soilbin-archive soilbin-validate)
endif()
