# calibration_tests: the article's calibration virtual tests (cone penetrometer, confined
# compression, angle of repose) on the DEM core, results in the form of the lab measurements, and
# soilbin-labtests' commands (commands.h: the soil model file read by dem_scenario, the result
# table gathered with io).
soilbin_library(NAME calibration_tests PUBLIC_DEPS soilbin::core soilbin::dem Eigen3::Eigen
                PRIVATE_DEPS soilbin::dem_scenario soilbin::io soilbin::figure fmt::fmt)
