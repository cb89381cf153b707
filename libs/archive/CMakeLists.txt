# archive: the lab's experiment archive (SQLite) of processed sessions. The Table Schemas of the
# processed-session tables are embedded from data_schema/ at configure time.
set(_runs "${PROJECT_SOURCE_DIR}/data_schema/session_runs.schema.json")
set(_conditions "${PROJECT_SOURCE_DIR}/data_schema/session_conditions.schema.json")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_runs}" "${_conditions}")
file(READ "${_runs}" SOILBIN_RUNS_SCHEMA)
file(READ "${_conditions}" SOILBIN_CONDITIONS_SCHEMA)
configure_file("${CMAKE_CURRENT_SOURCE_DIR}/src/archive_schema_text.h.in"
               "${CMAKE_CURRENT_BINARY_DIR}/generated/archive_schema_text.h" @ONLY)
soilbin_library(NAME archive PUBLIC_DEPS soilbin::core soilbin::io soilbin::session
                PRIVATE_DEPS SQLite::SQLite3 nlohmann_json::nlohmann_json)
target_include_directories(soilbin_archive PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated")
