# io: reading and writing the project's files (CSV tables, Dewesoft exports, JSON, YAML).
soilbin_library(NAME io PUBLIC_DEPS soilbin::core
                PRIVATE_DEPS PkgConfig::MATIO nlohmann_json::nlohmann_json yaml-cpp)
