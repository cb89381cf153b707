// calib::MakeDemModel (soilbin-calibrate --model dem): the DEM virtual tests behind
// ResponseModel, on a confined-compression column of about a hundred 5 mm spheres (a few seconds
// a run). Checked: the outputs obey the compression test's own bound (W <= F_max x travel), a
// repeated point is a replicate on another packing, a finished run is reused from the state
// folder and returned to its own point, and the errors before any run. (A stiffer soil's larger
// stress is not checked: on a column this small the packing scatter, 1.6x between replicates,
// exceeds the effect of a 10x shear modulus.)
#include "soilbin/calib/dem_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "soilbin/calib/calibration_file.h"
#include "soilbin/core/file_util.h"
#include "test_util.h"

namespace soilbin::calib {
namespace {

namespace fs = std::filesystem;

constexpr double kContainerDiameter = 0.03;  // m
constexpr double kTravel = 0.004;            // m

constexpr char kSoilModel[] = R"(name: dem_model_test_soil
seed: 1
duration: 0.001
damping: edem
domain: {min: [-0.05, -0.05, -0.01], max: [0.05, 0.05, 0.2]}
materials:
  - {name: soil, density: 2177, shear_modulus: 5.0e6, poisson_ratio: 0.32}
  - {name: steel, density: 7800, shear_modulus: 1.0e6, poisson_ratio: 0.30}
pairs:
  - {materials: [soil, soil], restitution: 0.01, friction: 0.3, rolling_friction: 0.1}
  - {materials: [soil, steel], restitution: 0.01, friction: 0.31, rolling_friction: 0.13}
  - {materials: [steel, steel], restitution: 0.5, friction: 0.3}
particles:
  - lattice: {min: [0, 0, 0], max: [0.02, 0.02, 0.02], count: 8, material: soil,
              diameter: {distribution: uniform, min: 0.0038, max: 0.0042}}
)";

// Two free parameters on a small compression column; both targets read the compression test.
std::string CalibrationYaml(bool with_soil_model, const std::string& test = "compression") {
  return std::string("name: dem_model_test\n") +
         (with_soil_model ? "soil_model: soil.yaml\n" : "") +
         "max_parallel: 1\n"
         "parameters:\n"
         "  - {name: shear_modulus, unit: Pa, low: 1.0e6, high: 2.0e7,\n"
         "     maps_to: {kind: material_shear_modulus, material: soil}}\n"
         "  - {name: static_friction, unit: \"-\", low: 0.1, high: 0.6,\n"
         "     maps_to: {kind: pair_friction, pair: [soil, soil]}}\n"
         "tests:\n"
         "  - {name: compression, options: {particle_diameter: 0.005, container_diameter: " +
         std::to_string(kContainerDiameter) +
         ", bed_height: 0.02, travel: " + std::to_string(kTravel) +
         ", speed_up: 40, threads: 1}}\n" +
         (test == "compression" ? "" : "  - {name: " + test + "}\n") +
         "targets:\n"
         "  - {name: compaction_energy_J, unit: J, test: " +
         test + ", measured: 0.01}\n" +
         "  - {name: max_stress_kPa, unit: kPa, test: compression, measured: 50}\n";
}

Result<CalibrationFile> WriteAndLoad(const fs::path& dir, const std::string& yaml) {
  fs::create_directories(dir);
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(dir / "soil.yaml", kSoilModel));
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(dir / "calibration.yaml", yaml));
  return LoadCalibrationFile(dir / "calibration.yaml");
}

DemModelOptions Options(const fs::path& dir) {
  DemModelOptions o;
  o.state_directory = dir / "runs";
  o.max_parallel = 1;
  o.progress = false;
  return o;
}

TEST(DemModelTest, RunsTheCompressionTestThroughTheSweepAndReusesFinishedRuns) {
  const testing::ScratchDir scratch;
  const fs::path dir = scratch.path();
  auto file = WriteAndLoad(dir, CalibrationYaml(true));
  ASSERT_TRUE(file.ok()) << file.status().ToString();
  auto model = MakeDemModel(*file, Options(dir));
  ASSERT_TRUE(model.ok()) << model.status().ToString();
  EXPECT_NE((*model)->Describe().find("DEM"), std::string::npos);

  // Two soils, and the first again (a replicate).
  const std::vector<double> soft = {2.0e6, 0.3}, stiff = {2.0e7, 0.3};
  auto y = (*model)->EvaluateBatch({soft, stiff, soft});
  ASSERT_TRUE(y.ok()) << y.status().ToString();
  ASSERT_EQ(y->size(), 3u);
  const double area = std::numbers::pi * kContainerDiameter * kContainerDiameter / 4;
  for (const auto& r : *y) {
    ASSERT_EQ(r.size(), 2u);
    EXPECT_GT(r[0], 0.0);  // The plunger does work on the bed.
    EXPECT_GT(r[1], 0.0);
    // The work over the travel is at most the largest force times the travel (the test's bound,
    // with F_max = sigma_max x A): each target read its own output, not the test's main one.
    EXPECT_LE(r[0], 1e3 * r[1] * area * kTravel * (1 + 1e-9));
  }
  // The replicate is the same parameters on another packing (another seed): not a copy.
  EXPECT_NE((*y)[2][0], (*y)[0][0]);

  // A later command over the same state folder reuses the finished run (its result file is not
  // rewritten) and returns the same numbers.
  std::vector<fs::path> results;
  for (const auto& e : fs::recursive_directory_iterator(dir / "runs"))
    if (e.path().filename() == "result.json") results.push_back(e.path());
  ASSERT_EQ(results.size(), 3u);
  std::vector<fs::file_time_type> written;
  for (const auto& p : results) written.push_back(fs::last_write_time(p));
  auto again = MakeDemModel(*file, Options(dir));
  ASSERT_TRUE(again.ok()) << again.status().ToString();
  // In another order: each point gets its own stored run back.
  auto y2 = (*again)->EvaluateBatch({stiff, soft});
  ASSERT_TRUE(y2.ok()) << y2.status().ToString();
  ASSERT_EQ(y2->size(), 2u);
  EXPECT_EQ((*y2)[0], (*y)[1]);
  EXPECT_EQ((*y2)[1], (*y)[0]);
  for (std::size_t i = 0; i < results.size(); ++i)
    EXPECT_EQ(fs::last_write_time(results[i]), written[i]) << results[i];
}

TEST(DemModelTest, RefusesAFileWithoutSoilModelOrWithAnUnknownTestBeforeAnyRun) {
  const testing::ScratchDir scratch;
  const fs::path dir = scratch.path();
  auto no_soil = WriteAndLoad(dir / "a", CalibrationYaml(false));
  ASSERT_TRUE(no_soil.ok()) << no_soil.status().ToString();
  auto m = MakeDemModel(*no_soil, Options(dir / "a"));
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(m.status().message().find("soil_model"), std::string::npos) << m.status().ToString();

  auto unknown = WriteAndLoad(dir / "b", CalibrationYaml(true, "triaxial"));
  ASSERT_TRUE(unknown.ok()) << unknown.status().ToString();
  auto u = MakeDemModel(*unknown, Options(dir / "b"));
  ASSERT_FALSE(u.ok());
  EXPECT_EQ(u.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(u.status().message().find("triaxial"), std::string::npos) << u.status().ToString();
  EXPECT_NE(u.status().message().find(AvailableDemTests()), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "b" / "runs"));
}

}  // namespace
}  // namespace soilbin::calib
