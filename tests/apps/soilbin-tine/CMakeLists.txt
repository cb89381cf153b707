# soilbin-tine end to end (runs the built program, and soilbin-validate and soilbin-diagnose on its
# tables; its commands' unit tests are in tests/tine).
file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
soilbin_test(NAME tine_cli_test SOURCES ${_tests} DEPS soilbin::core soilbin::io)
if(TARGET tine_cli_test)
  add_dependencies(tine_cli_test soilbin-tine)
endif()
if(TARGET tine_cli_test AND TARGET soilbin-validate AND TARGET soilbin-diagnose)
  add_dependencies(tine_cli_test soilbin-validate soilbin-diagnose)
endif()
