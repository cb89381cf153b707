# session: the lab session manifest (YAML), loaded by io's configuration loader and validated
# against the JSON Schema in data_schema/, which is embedded in the library (soilbin_embed_schema).
soilbin_library(NAME session PUBLIC_DEPS soilbin::core soilbin::io soilbin::signal
                PRIVATE_DEPS nlohmann_json::nlohmann_json)
soilbin_embed_schema(TARGET soilbin_session SCHEMA session_manifest
                     CONSTANT kSessionManifestSchema)
