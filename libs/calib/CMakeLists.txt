# calib: DEM calibration against lab tests. The DEM sits behind calib::ResponseModel (parameters ->
# target responses), so the workflow is testable on analytic models; Ceres only in src/.
soilbin_library(NAME calib PUBLIC_DEPS soilbin::core soilbin::stats soilbin::dem Eigen3::Eigen
                PRIVATE_DEPS soilbin::dem_scenario soilbin::io Ceres::ceres yaml-cpp
                             nlohmann_json::nlohmann_json)
soilbin_embed_schema(TARGET soilbin_calib SCHEMA calibration CONSTANT kCalibrationSchema)
