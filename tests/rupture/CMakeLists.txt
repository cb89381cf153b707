# Tests of soilbin-rupture: the tool (they run the built binary) and its settings file.
file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
soilbin_test(NAME rupture_tool_test SOURCES ${_tests} DEPS soilbin::rupture soilbin::core soilbin::io
             nlohmann_json::nlohmann_json)
add_dependencies(rupture_tool_test soilbin-rupture)
