// soilbin-labtests: usage, errors and the verification table (no physics: fast, unit label only).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "soilbin/core/file_util.h"
#include "test_util.h"

namespace soilbin {
namespace {

using testing::BinaryPath;
using testing::RunCommand;
using testing::SampleDataPath;
using testing::ScratchDir;

std::string Tool() { return BinaryPath("soilbin-labtests").string(); }

TEST(LabtestsCliTest, HelpListsTheSubcommandsAndEachHasItsOwnHelp) {
  std::string out;
  EXPECT_EQ(RunCommand(Tool() + " --help", &out), 0);
  for (const char* s : {"cone", "compression", "repose", "table"})
    EXPECT_NE(out.find(s), std::string::npos) << s;
  EXPECT_EQ(RunCommand(Tool() + " cone --help", &out), 0);
  EXPECT_NE(out.find("--max-depth"), std::string::npos);
  EXPECT_EQ(RunCommand(Tool() + " repose --help", &out), 0);
  EXPECT_NE(out.find("--lift-speed"), std::string::npos);
}

TEST(LabtestsCliTest, UsageErrorsExitTwoAndABadScenarioNamesTheFile) {
  ScratchDir dir;
  std::string out;
  EXPECT_EQ(RunCommand(Tool() + " compression", &out), 2) << out;
  EXPECT_EQ(RunCommand(Tool() + " nonsense", &out), 2) << out;
  const std::string model = SampleDataPath("calibration/soil_model.yaml").string();
  EXPECT_EQ(
      RunCommand(Tool() + " cone " + model + " -o " + (dir / "o").string() + " --size huge", &out),
      2)
      << out;
  EXPECT_NE(out.find("--size"), std::string::npos) << out;
  ASSERT_TRUE(WriteFileAtomically(dir / "bad.yaml", "name: x\nmaterials: 3\n").ok());
  // A scenario that fails its schema is an invalid argument (exit 2), named with line and column.
  EXPECT_EQ(
      RunCommand(Tool() + " repose " + (dir / "bad.yaml").string() + " -o " + (dir / "o").string(),
                 &out),
      2)
      << out;
  EXPECT_NE(out.find("bad.yaml:2:"), std::string::npos) << out;
  EXPECT_EQ(RunCommand(Tool() + " repose " + (dir / "missing.yaml").string() + " -o " +
                           (dir / "o").string(),
                       &out),
            1)
      << out;
  EXPECT_NE(out.find("missing.yaml"), std::string::npos) << out;
}

TEST(LabtestsCliTest, TableGathersTheResultRowsInTheValidateLayout) {
  ScratchDir dir;
  std::filesystem::create_directories(dir / "c");
  std::filesystem::create_directories(dir / "r");
  ASSERT_TRUE(WriteFileAtomically(dir / "c" / "compression_result.csv",
                                  "test,compaction_energy_J,max_stress_kPa\n"
                                  "confined_compression,5.5,1234\n")
                  .ok());
  ASSERT_TRUE(WriteFileAtomically(dir / "r" / "repose_result.csv",
                                  "test,repose_deg,repose_se_deg\nangle_of_repose,33.25,0.5\n")
                  .ok());
  std::string out;
  const auto table = dir / "dem.csv";
  ASSERT_EQ(RunCommand(Tool() + " table --results " + (dir / "c").string() + "," +
                           (dir / "r").string() + " -o " + table.string(),
                       &out),
            0)
      << out;
  auto text = ReadFileToString(table);
  ASSERT_TRUE(text.ok());
  EXPECT_EQ(*text,
            "measurement,value\ncompaction_energy_J,5.5\nmax_stress_kPa,1234\nrepose_deg,33.25\n");
  // The same directory twice is a duplicate measurement.
  EXPECT_EQ(RunCommand(Tool() + " table --results " + (dir / "c").string() + "," +
                           (dir / "c").string() + " -o " + table.string(),
                       &out),
            1)
      << out;
  EXPECT_NE(out.find("twice"), std::string::npos) << out;
}

// Each subcommand has its own flags: one of another subcommand's is a usage error (exit 2), found
// before any DEM runs.
TEST(LabtestsCliTest, AFlagOfAnotherSubcommandIsAUsageError) {
  ScratchDir dir;
  const std::string model = SampleDataPath("calibration/soil_model.yaml").string();
  const std::string o = " -o " + (dir / "o").string();
  std::string out;
  EXPECT_EQ(
      RunCommand(Tool() + " table --results " + dir.path().string() + o + " --scenario " + model,
                 &out),
      2)
      << out;
  EXPECT_EQ(RunCommand(Tool() + " cone " + model + o + " --travel 0.01", &out), 2) << out;
  EXPECT_NE(
      out.find("--travel is not a flag of `soilbin-labtests cone` (it belongs to: compression)"),
      std::string::npos)
      << out;
  EXPECT_EQ(RunCommand(Tool() + " compression " + model + o + " --lift-speed 0.1", &out), 2) << out;
  EXPECT_EQ(RunCommand(Tool() + " repose " + model + o + " --report-depths 0.1", &out), 2) << out;
  EXPECT_EQ(RunCommand(Tool() + " repose " + model + o + " --fit-window area", &out), 2) << out;
  EXPECT_NE(out.find("fit window 'area': expected radius or height"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir / "o"));
}

}  // namespace
}  // namespace soilbin
