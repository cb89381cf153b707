file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
soilbin_test(NAME tine_test SOURCES ${_tests}
             DEPS soilbin::tine soilbin::diagnose soilbin::io nlohmann_json::nlohmann_json)
