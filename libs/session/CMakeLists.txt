# session: the lab session manifest (YAML), loaded by io's configuration loader and validated
# against the JSON Schema in data_schema/, which is embedded in the library at configure time.
set(_schema "${PROJECT_SOURCE_DIR}/data_schema/session_manifest.schema.json")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_schema}")
file(READ "${_schema}" SOILBIN_SCHEMA_TEXT)
configure_file("${CMAKE_CURRENT_SOURCE_DIR}/src/manifest_schema_text.h.in"
               "${CMAKE_CURRENT_BINARY_DIR}/generated/manifest_schema_text.h" @ONLY)
soilbin_library(NAME session PUBLIC_DEPS soilbin::core soilbin::io soilbin::signal
                PRIVATE_DEPS nlohmann_json::nlohmann_json)
target_include_directories(soilbin_session PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
