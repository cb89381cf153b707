# soilbin-rupture end to end: synth, calibrate-camera and analyze run as the built program (its
# settings file's unit tests are in tests/rupture).
file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
soilbin_test(NAME rupture_tool_test SOURCES ${_tests} DEPS soilbin::rupture soilbin::core soilbin::io
             nlohmann_json::nlohmann_json)
if(TARGET rupture_tool_test)
  add_dependencies(rupture_tool_test soilbin-rupture)
endif()
