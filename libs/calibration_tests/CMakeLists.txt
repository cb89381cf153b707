# calibration_tests: the article's calibration virtual tests (cone penetrometer, confined
# compression, angle of repose) on the DEM core, results in the form of the lab measurements.
soilbin_library(NAME calibration_tests PUBLIC_DEPS soilbin::core soilbin::dem Eigen3::Eigen
                PRIVATE_DEPS soilbin::figure fmt::fmt)
