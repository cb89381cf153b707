# rupture: soilbin-rupture's commands (analyze, profile, synth, calibrate-camera) and its settings
# file, over imaging (frames, on OpenCV) and profile (boundaries); no OpenCV of its own.
soilbin_library(NAME rupture PUBLIC_DEPS soilbin::core soilbin::profile soilbin::imaging
                nlohmann_json::nlohmann_json PRIVATE_DEPS soilbin::io fmt::fmt)
# The settings file is loaded by io's configuration loader against its schema.
soilbin_embed_schema(TARGET soilbin_rupture SCHEMA rupture_settings
                     CONSTANT kRuptureSettingsSchema)
