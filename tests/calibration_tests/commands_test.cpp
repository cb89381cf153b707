// soilbin-labtests' commands as library calls, without physics: the result table gathers the
// four measurements from the result folders (missing files skipped, a file of two rows or a
// measurement found twice refused), and the tests refuse an unknown size and a bad scenario
// before any DEM runs.
#include "soilbin/calibration_tests/commands.h"

#include <gtest/gtest.h>

#include <fstream>

#include "soilbin/io/csv_table.h"
#include "test_util.h"

namespace soilbin::calibration_tests {
namespace {

namespace fs = std::filesystem;
using testing::SampleDataPath;
using testing::ScratchDir;

TEST(LabtestsCommandsTest, ResultTableGathersTheMeasurements) {
  ScratchDir dir;
  fs::create_directories(dir / "a");
  fs::create_directories(dir / "b");
  std::ofstream(dir / "a" / "compression_result.csv")
      << "compaction_energy_J,max_stress_kPa,travel_m\n5.25,120.5,0.01\n";
  std::ofstream(dir / "b" / "cone_result.csv") << "depth_m,max_cone_index_kPa\n0.15,845.3\n";
  TableFlags f;
  f.results = (dir / "a").string() + "," + (dir / "b").string();
  f.output = (dir / "dem.csv").string();
  SOILBIN_ASSERT_OK(RunResultTable(f));
  auto t = io::ReadCsvFile(f.output);
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  ASSERT_EQ(t->num_rows(), 3u);  // No repose result in either folder.
  EXPECT_EQ(t->cell(0, 0), "compaction_energy_J");
  EXPECT_EQ(t->cell(0, 1), "5.25");
  EXPECT_EQ(t->cell(1, 0), "max_stress_kPa");
  EXPECT_EQ(t->cell(2, 0), "max_cone_index_kPa");
  EXPECT_EQ(t->cell(2, 1), "845.3");

  // The same measurement from two folders.
  f.results += "," + (dir / "b").string();
  EXPECT_EQ(RunResultTable(f).code(), StatusCode::kDataError);
  // A result file of two rows.
  std::ofstream(dir / "b" / "repose_result.csv") << "repose_deg\n37\n38\n";
  f.results = (dir / "b").string();
  EXPECT_EQ(RunResultTable(f).code(), StatusCode::kDataError);
  // Nothing to gather.
  f.results = (dir / "none").string();
  EXPECT_EQ(RunResultTable(f).code(), StatusCode::kNotFound);
}

TEST(LabtestsCommandsTest, TestsRefuseAnUnknownSizeAndABadScenario) {
  ScratchDir dir;
  ConeFlags cone;
  cone.common.scenario = SampleDataPath("calibration/soil_model.yaml").string();
  cone.common.out_dir = (dir / "cone").string();
  cone.common.size = "huge";
  EXPECT_EQ(RunCone(cone).code(), StatusCode::kInvalidArgument);
  ReposeFlags repose;
  std::ofstream(dir / "bad.yaml") << "materials: [\n";
  repose.common.scenario = (dir / "bad.yaml").string();
  repose.common.out_dir = (dir / "repose").string();
  const Status s = RunRepose(repose);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("bad.yaml"), std::string::npos) << s.ToString();
  EXPECT_FALSE(fs::exists(dir / "repose"));
}

}  // namespace
}  // namespace soilbin::calibration_tests
