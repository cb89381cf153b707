# calib: DEM calibration against lab tests. The DEM sits behind calib::ResponseModel (parameters ->
# target responses), so the workflow is testable on analytic models; Ceres only in src/. The DEM
# model (dem_model.h) runs the virtual tests of libs/calibration_tests through libs/sweep;
# calibrate_command.h is soilbin-calibrate's subcommands (their tables, summaries and figures).
soilbin_library(NAME calib PUBLIC_DEPS soilbin::core soilbin::stats soilbin::dem soilbin::sweep
                            Eigen3::Eigen
                PRIVATE_DEPS soilbin::dem_scenario soilbin::io soilbin::calibration_tests
                             soilbin::figure Ceres::ceres yaml-cpp nlohmann_json::nlohmann_json)
soilbin_embed_schema(TARGET soilbin_calib SCHEMA calibration CONSTANT kCalibrationSchema)
