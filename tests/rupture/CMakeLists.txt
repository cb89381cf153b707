# libs/rupture: soilbin-rupture's settings file (the tool's own tests: tests/apps/soilbin-rupture).
file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
soilbin_test(NAME rupture_test SOURCES ${_tests} DEPS soilbin::rupture soilbin::core soilbin::io
             nlohmann_json::nlohmann_json)
