# sweep: runs a list of independent units of work (one condition each: a DEM run, a calibration
# test) in parallel, resumable, with results stored per unit on disk (docs/sweep.md).
soilbin_library(NAME sweep PUBLIC_DEPS soilbin::core PRIVATE_DEPS nlohmann_json::nlohmann_json)
find_package(Threads REQUIRED)
target_link_libraries(soilbin_sweep PUBLIC Threads::Threads)
