# diagnose: where the model fails, which physical effect is missing, and how far adding it cuts
# the error. Works on tables (experiment, baseline, fingerprints); never runs the DEM itself.
soilbin_library(NAME diagnose PUBLIC_DEPS soilbin::core soilbin::io soilbin::stats
                soilbin::validation soilbin::figure soilbin::report
                PRIVATE_DEPS nlohmann_json::nlohmann_json)
soilbin_embed_schema(TARGET soilbin_diagnose SCHEMA diagnose_manifest
                     CONSTANT kDiagnoseManifestSchema)
