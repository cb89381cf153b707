# calib: synthetic calibrations with known truth (fast), the calibration file and the soil-model
# mapping; the end-to-end DEM calibration runs the tool and is labelled long.
soilbin_test(NAME calib_test
             SOURCES synthetic_calibration_test.cpp problem_test.cpp surrogate_test.cpp
             DEPS soilbin::calib soilbin::dem_scenario)
