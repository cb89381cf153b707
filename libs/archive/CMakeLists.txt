# archive: the lab's experiment archive (SQLite) of processed sessions. The Table Schemas of the
# processed-session tables are embedded from data_schema/ (soilbin_embed_schema).
soilbin_library(NAME archive PUBLIC_DEPS soilbin::core soilbin::io soilbin::session
                PRIVATE_DEPS SQLite::SQLite3 nlohmann_json::nlohmann_json)
soilbin_embed_schema(TARGET soilbin_archive SCHEMA session_runs CONSTANT kSessionRunsSchema)
soilbin_embed_schema(TARGET soilbin_archive SCHEMA session_conditions
                     CONSTANT kSessionConditionsSchema)
