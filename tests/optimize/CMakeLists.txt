file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
soilbin_test(NAME optimize_test SOURCES ${_tests}
             DEPS soilbin::optimize soilbin::stats soilbin::io nlohmann_json::nlohmann_json)
