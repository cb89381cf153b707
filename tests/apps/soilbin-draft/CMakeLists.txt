file(GLOB _tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
soilbin_test(NAME draft_tool_test SOURCES ${_tests}
             DEPS soilbin::io soilbin::synth soilbin::core fmt::fmt nlohmann_json::nlohmann_json)
# The tests run the tools: build them first.
if(TARGET draft_tool_test)
  add_dependencies(draft_tool_test soilbin-draft soilbin-synth)
endif()
