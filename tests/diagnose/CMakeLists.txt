file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
soilbin_test(NAME diagnose_test SOURCES ${_tests}
             DEPS soilbin::diagnose nlohmann_json::nlohmann_json)
