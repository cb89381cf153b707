soilbin_test(NAME validate_cli_test SOURCES validate_cli_test.cpp DEPS soilbin::core soilbin::io)
add_dependencies(validate_cli_test soilbin-validate soilbin-archive)
