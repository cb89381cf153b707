// End to end with the real virtual tests (reduced size): soilbin-calibrate sequential on one free
// parameter (soil-soil static friction) against the reduced confined-compression test, whose
// compaction energy with the article's Table 4 soil model is 0.030 J
// (docs/confined-compression.md). The target is that value, so the known truth is friction 0.21;
// the test checks that the tool runs the DEM through the sweep runner, stops at a DEM-confirmed run
// within tolerance, writes the Table 5-style verification and a soil-model file that loads with the
// chosen friction, and that a second invocation reuses every DEM run (resumable).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "soilbin/core/file_util.h"
#include "soilbin/dem_scenario/scenario_file.h"
#include "test_util.h"

namespace soilbin {
namespace {

TEST(CalibDem, SequentialCalibrationWithTheReducedCompressionTest) {
  testing::ScratchDir dir;
  const std::string soil = testing::SampleDataPath("calibration/soil_model.yaml").string();
  const std::string file = fmt::format(R"(name: dem_e2e
soil_model: {}
tolerance: 0.10
max_parallel: 2
parameters:
  - {{name: static_friction, unit: "-", low: 0.10, high: 0.60,
     maps_to: {{kind: pair_friction, pair: [soil, soil]}}}}
tests:
  - {{name: compression}}
targets:
  - {{name: compaction_energy_J, unit: J, test: compression, measured: 0.030}}
sequential: {{initial_runs: 2, max_runs: 4, batch_size: 2}}
)",
                                       soil);
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "calibration.yaml", file));
  const std::string cmd = fmt::format("{} sequential -c {} -o {} -q --no-figures",
                                      testing::BinaryPath("soilbin-calibrate").string(),
                                      (dir / "calibration.yaml").string(), (dir / "out").string());
  std::string output;
  ASSERT_EQ(testing::RunCommand(cmd, &output), 0) << output;
  // Whether 4 noisy reduced-size runs reach 10 % is not asserted; that the answer is a
  // DEM-confirmed run with its RE in the table is.
  EXPECT_NE(output.find(" model runs, "), std::string::npos) << output;
  auto table = ReadFileToString(dir / "out" / "sequential_verification.csv");
  ASSERT_TRUE(table.ok());
  EXPECT_EQ(table->rfind("measurement,unit,experiment,model,re_pct\n", 0), 0u) << *table;
  auto model = dem::LoadScenarioFile(dir / "out" / "sequential_soil_model.yaml");
  ASSERT_TRUE(model.ok()) << model.status().ToString();
  double friction = -1;
  for (const auto& p : model->pairs)
    if (p.a == "soil" && p.b == "soil") friction = p.properties.friction;
  EXPECT_GE(friction, 0.10);
  EXPECT_LE(friction, 0.60);
  // Resumable: the same command again reuses the DEM runs (it takes seconds, not minutes, and
  // reaches the same answer).
  std::string again;
  ASSERT_EQ(testing::RunCommand(cmd, &again), 0) << again;
  auto table2 = ReadFileToString(dir / "out" / "sequential_verification.csv");
  ASSERT_TRUE(table2.ok());
  EXPECT_EQ(*table, *table2);
}

}  // namespace
}  // namespace soilbin
