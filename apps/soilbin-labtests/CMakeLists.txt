# soilbin-labtests: the calibration virtual tests (cone, compression, repose) on a soil model file.
soilbin_app(NAME soilbin-labtests SOURCES main.cpp
            DEPS soilbin::calibration_tests soilbin::dem_scenario soilbin::dem soilbin::io
                 soilbin::cli soilbin::core Boost::program_options)
