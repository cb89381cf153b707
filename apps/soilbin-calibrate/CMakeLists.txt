# soilbin-calibrate: DEM calibration against the lab tests (docs/soilbin-calibrate.md); the
# subcommands and the DEM model are libs/calib.
soilbin_app(NAME soilbin-calibrate SOURCES main.cpp
            DEPS soilbin::calib soilbin::cli soilbin::core Boost::program_options)
