# calib: DEM calibration against lab tests. The DEM sits behind calib::ResponseModel (parameters ->
# target responses), so the workflow is testable on analytic models; Ceres only in src/. The DEM
# model (dem_model.h) runs the virtual tests of libs/calibration_tests through libs/sweep;
# calibrate_command.h is soilbin-calibrate's subcommands (their tables, summaries and figures).
soilbin_library(NAME calib PUBLIC_DEPS soilbin::core soilbin::stats soilbin::dem soilbin::sweep
                            Eigen3::Eigen
                PRIVATE_DEPS soilbin::dem_scenario soilbin::io soilbin::calibration_tests
                             soilbin::figure Ceres::ceres yaml-cpp nlohmann_json::nlohmann_json)
file(READ "${PROJECT_SOURCE_DIR}/data_schema/calibration.schema.json" SOILBIN_CALIB_SCHEMA)
configure_file("${CMAKE_CURRENT_SOURCE_DIR}/src/schema_text.cpp.in"
               "${CMAKE_CURRENT_BINARY_DIR}/generated/schema_text.cpp" @ONLY)
target_sources(soilbin_calib PRIVATE "${CMAKE_CURRENT_BINARY_DIR}/generated/schema_text.cpp")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             "${PROJECT_SOURCE_DIR}/data_schema/calibration.schema.json")
