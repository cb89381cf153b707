# io: reading and writing the project's files (CSV tables, Dewesoft exports, configuration files
# in YAML or JSON validated against their JSON Schema: config_file.h). nlohmann::json is public:
# it is the type of a loaded configuration. valijson is header-only (Debian's libvalijson-dev).
# Without matio (SOILBIN_WITH_MATIO=OFF) a .mat export is refused with a message saying so.
set(_matio "")
if(SOILBIN_WITH_MATIO)
  set(_matio PkgConfig::MATIO)
endif()
soilbin_library(NAME io PUBLIC_DEPS soilbin::core nlohmann_json::nlohmann_json
                PRIVATE_DEPS ${_matio} yaml-cpp)
target_compile_definitions(soilbin_io PRIVATE SOILBIN_WITH_MATIO=$<BOOL:${SOILBIN_WITH_MATIO}>)
# valijson aborts the process where it cannot go on (e.g. a "format" constraint on a map, found by
# fuzzing session manifests) unless it may throw: config_file.cpp catches and reports it.
target_compile_definitions(soilbin_io PRIVATE VALIJSON_USE_EXCEPTIONS=1)
