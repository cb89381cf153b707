# calib: synthetic calibrations with known truth (fast), the calibration file and the soil-model
# mapping. The end-to-end DEM calibrations run the tool: tests/apps/soilbin-calibrate (long).
soilbin_test(NAME calib_test
             SOURCES synthetic_calibration_test.cpp problem_test.cpp surrogate_test.cpp
                     regression_test.cpp quadratic_identify_test.cpp
             DEPS soilbin::calib soilbin::dem_scenario)
