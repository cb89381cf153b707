# imaging is private: only session.cpp renders the profile-board photographs.
soilbin_library(NAME synth PUBLIC_DEPS soilbin::core
                PRIVATE_DEPS soilbin::io soilbin::imaging PkgConfig::MATIO
                nlohmann_json::nlohmann_json)
