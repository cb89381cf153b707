// Calibration files: YAML, validated against data_schema/calibration.schema.json
// (docs/soilbin-calibrate.md has every key). Errors name the file, the key path and, for values
// read from the YAML, the line and column.
//
//   name: article_calibration
//   soil_model: ../dem/soil_model_small.yaml      # base scenario: the fixed parameters (Table 1)
//   tolerance: 0.02
//   parameters:
//     - {name: shear_modulus, unit: Pa, low: 1.0e6, high: 1.0e7,
//        maps_to: {kind: material_shear_modulus, material: soil}}
//     - {name: pull_off_force, unit: N, low: 0, high: 0.01,
//        maps_to: {kind: pair_effect, pair: [soil, soil], effect: eepa,
//                  parameter: constant_pull_off_force, scale: -1}}
//   tests:
//     - {name: repose, options: {particles: 400}}
//   targets:
//     - {name: repose_deg, unit: deg, test: repose, measured: 34.4, sd: 0.5}
//   design: {kind: ccd, axial: face, centre_points: 2, generators: ["E=-ABCD"]}
//   sequential: {initial_runs: 7, max_runs: 30, batch_size: 2}
#ifndef SOILBIN_CALIB_CALIBRATION_FILE_H_
#define SOILBIN_CALIB_CALIBRATION_FILE_H_

#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "soilbin/calib/design_calibration.h"
#include "soilbin/calib/problem.h"
#include "soilbin/calib/sequential.h"
#include "soilbin/core/status.h"

namespace soilbin::calib {

// One virtual test and its options (numbers, passed to the test as given).
struct VirtualTestSpec {
  std::string name;  // "repose", "compression", "cone"; or an analytic model's name.
  std::vector<std::pair<std::string, double>> options;
};

struct CalibrationFile {
  std::string name;
  std::filesystem::path source;
  std::filesystem::path soil_model;  // Absolute (resolved against the file); may be empty.
  CalibrationProblem problem;
  std::vector<VirtualTestSpec> tests;
  DesignCalibrationOptions design;
  SequentialOptions sequential;
  int max_parallel = 0;  // Sweep workers; 0 = the machine's cores.
};

const std::string& CalibrationSchemaText();

Result<CalibrationFile> LoadCalibrationFile(const std::filesystem::path& path);
Result<CalibrationFile> ParseCalibrationYaml(const std::string& yaml,
                                             const std::filesystem::path& source);

}  // namespace soilbin::calib

#endif  // SOILBIN_CALIB_CALIBRATION_FILE_H_
