# calib: synthetic calibrations with known truth (fast), the calibration file and the soil-model
# mapping; the end-to-end DEM calibration runs the tool and is labelled long.
soilbin_test(NAME calib_test
             SOURCES synthetic_calibration_test.cpp problem_test.cpp surrogate_test.cpp
                     regression_test.cpp quadratic_identify_test.cpp
             DEPS soilbin::calib soilbin::dem_scenario)
if(TARGET soilbin::calibration_tests AND TARGET soilbin::sweep)
  soilbin_test(NAME calib_dem_test SOURCES dem_calibration_test.cpp
               DEPS soilbin::dem_scenario soilbin::core fmt::fmt LABELS long)
  if(TARGET calib_dem_test)
    add_dependencies(calib_dem_test soilbin-calibrate)
  endif()
  # Known truth on the reduced repose test (tests/data/calib): ~10 DEM runs.
  soilbin_test(NAME calib_dem_truth_test SOURCES dem_known_truth_test.cpp
               DEPS soilbin::core fmt::fmt nlohmann_json::nlohmann_json LABELS long)
  if(TARGET calib_dem_truth_test)
    add_dependencies(calib_dem_truth_test soilbin-calibrate)
  endif()
endif()
