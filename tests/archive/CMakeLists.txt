file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
soilbin_test(NAME archive_test SOURCES ${_tests}
             DEPS soilbin::archive soilbin::session soilbin::io soilbin::core SQLite::SQLite3
                  nlohmann_json::nlohmann_json)
