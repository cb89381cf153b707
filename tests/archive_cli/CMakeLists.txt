soilbin_test(NAME archive_cli_test SOURCES archive_cli_test.cpp
             DEPS soilbin::core soilbin::io nlohmann_json::nlohmann_json)
add_dependencies(archive_cli_test soilbin-archive soilbin-validate)
