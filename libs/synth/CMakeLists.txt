# synth: synthetic DEWESoft exports with a known truth (every export variant, bad inputs).
soilbin_library(NAME synth PUBLIC_DEPS soilbin::core
                PRIVATE_DEPS soilbin::io PkgConfig::MATIO nlohmann_json::nlohmann_json)
