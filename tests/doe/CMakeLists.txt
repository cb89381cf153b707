# Tool-level tests of soilbin-doe and soilbin-optimize (they run the built programs).
soilbin_test(NAME doe_cli_test SOURCES doe_cli_test.cpp
             DEPS soilbin::core soilbin::io nlohmann_json::nlohmann_json)
add_dependencies(doe_cli_test soilbin-doe soilbin-optimize)
