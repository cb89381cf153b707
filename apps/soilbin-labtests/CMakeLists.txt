# soilbin-labtests: the calibration virtual tests (cone, compression, repose) on a soil model file;
# the commands are libs/calibration_tests (commands.h).
soilbin_app(NAME soilbin-labtests SOURCES main.cpp
            DEPS soilbin::calibration_tests soilbin::cli soilbin::core Boost::program_options)
