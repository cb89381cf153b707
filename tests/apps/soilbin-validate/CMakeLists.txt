file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
soilbin_test(NAME validate_cli_test SOURCES ${_tests} DEPS soilbin::core soilbin::io)
# The tests run the tools (the archive for the experiment side): build them first.
if(TARGET validate_cli_test)
  add_dependencies(validate_cli_test soilbin-validate soilbin-archive)
endif()
