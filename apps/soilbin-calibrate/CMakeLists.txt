# soilbin-calibrate: DEM calibration against the lab tests (docs/soilbin-calibrate.md). The DEM
# adapter needs the virtual tests and the sweep runner; without them the tool still runs the
# synthetic model.
set(_deps soilbin::calib soilbin::stats soilbin::figure soilbin::dem_scenario soilbin::dem
    soilbin::cli soilbin::core Boost::program_options nlohmann_json::nlohmann_json)
if(TARGET soilbin::calibration_tests AND TARGET soilbin::sweep)
  list(APPEND _deps soilbin::calibration_tests soilbin::sweep)
  set(_dem 1)
else()
  set(_dem 0)
endif()
soilbin_app(NAME soilbin-calibrate SOURCES main.cpp dem_model.cpp DEPS ${_deps})
target_compile_definitions(soilbin-calibrate PRIVATE SOILBIN_CALIBRATE_WITH_DEM=${_dem})
