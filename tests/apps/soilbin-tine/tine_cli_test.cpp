// soilbin-tine on small inputs: usage errors, predict, a grid table and the article's conditions
// read by soilbin-validate, the fingerprint set analysed by soilbin-diagnose, and the strength
// bounds from a direct shear file.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "soilbin/io/csv_table.h"
#include "test_util.h"

namespace soilbin {
namespace {

using testing::BinaryPath;
using testing::RunCommand;
using testing::SampleDataPath;

std::string Tool() { return BinaryPath("soilbin-tine").string(); }

TEST(TineCli, HelpAndUsageErrors) {
  std::string out;
  EXPECT_EQ(RunCommand(Tool() + " --help", &out), 0);
  EXPECT_NE(out.find("fingerprints"), std::string::npos);
  EXPECT_EQ(RunCommand(Tool() + " table --help", &out), 0);
  EXPECT_NE(out.find("--conditions"), std::string::npos);
  EXPECT_EQ(RunCommand(Tool() + " frobnicate", &out), 2) << out;
  EXPECT_EQ(RunCommand(Tool() + " table --speeds 400", &out), 2) << out;  // --out is required.
  EXPECT_EQ(RunCommand(Tool() + " table --speeds 400 -o /dev/null", &out), 2) << out;
  EXPECT_EQ(RunCommand(Tool() + " predict --model hettiaratchi", &out), 2) << out;
  EXPECT_EQ(RunCommand(Tool() + " predict --rake-deg 120", &out), 2) << out;
  EXPECT_NE(out.find("rake angle"), std::string::npos) << out;
  EXPECT_EQ(RunCommand(Tool() + " table --conditions /nonexistent.csv -o /dev/null", &out), 1)
      << out;
}

TEST(TineCli, PredictPrintsTheDraftAndItsTerms) {
  std::string out;
  ASSERT_EQ(RunCommand(Tool() + " predict --speed 400 --depth 150 --cohesion-kpa 1", &out), 0)
      << out;
  EXPECT_NE(out.find("draft_N "), std::string::npos);
  EXPECT_NE(out.find("draft_cohesion_N "), std::string::npos);
  EXPECT_NE(out.find("critical_depth_mm "), std::string::npos);
}

TEST(TineCli, TableIsReadBySoilbinValidate) {
  testing::ScratchDir dir;
  std::string out;
  const std::string table = (dir / "tine.csv").string();
  ASSERT_EQ(
      RunCommand(Tool() + " table --speeds 350,450 --depths 100,150,250 -q -o " + table, &out), 0)
      << out;
  auto t = io::ReadCsvFile(table);
  ASSERT_TRUE(t.ok());
  EXPECT_EQ(t->num_rows(), 6u);
  const std::string article = (dir / "article.csv").string();
  const std::string exp = SampleDataPath("article/experiment_conditions.csv").string();
  ASSERT_EQ(
      RunCommand(Tool() + " table --model godwin-spoor -q --conditions " + exp + " -o " + article,
                 &out),
      0)
      << out;
  const std::string validate = BinaryPath("soilbin-validate").string();
  ASSERT_EQ(RunCommand(validate + " --experiment " + exp + " --simulation " + article +
                           " --factors speed_mm_s,depth_mm --responses draft_N,rupture_mm2"
                           " --simulated-label 'Godwin-Spoor' --formats csv -q --out-dir " +
                           (dir / "val").string(),
                       &out),
            0)
      << out;
  auto rows = io::ReadCsvFile(dir / "val" / "validation.csv");
  ASSERT_TRUE(rows.ok()) << rows.status().ToString();
  EXPECT_EQ(rows->num_rows(), 24u);  // 12 conditions x 2 responses, all matched.
}

TEST(TineCli, FingerprintsAreAnalysedBySoilbinDiagnose) {
  testing::ScratchDir dir;
  std::string out;
  const std::string exp = SampleDataPath("article/experiment_conditions.csv").string();
  ASSERT_EQ(RunCommand(Tool() + " fingerprints -q --conditions " + exp + " --experiment " + exp +
                           " --reference-cohesion-kpa 0.5 -o " + (dir / "fp").string(),
                       &out),
            0)
      << out;
  for (const char* f : {"manifest.json", "baseline.csv", "fp_cohesion.csv", "fp_adhesion.csv",
                        "fp_inertia.csv", "fp_lateral_failure.csv"})
    EXPECT_TRUE(std::filesystem::exists(dir / "fp" / f)) << f;
  const std::string diagnose = BinaryPath("soilbin-diagnose").string();
  ASSERT_EQ(RunCommand(diagnose + " analyze --manifest " + (dir / "fp" / "manifest.json").string() +
                           " --no-report -q -o " + (dir / "dx").string(),
                       &out),
            0)
      << out;
  EXPECT_TRUE(std::filesystem::exists(dir / "dx" / "candidates.csv"));
}

TEST(TineCli, StrengthFromDirectShearAndBounds) {
  testing::ScratchDir dir;
  {
    std::ofstream f(dir / "shear.csv");
    f << "normal_stress_kPa,shear_stress_kPa\n25,36.86\n50,53.73\n100,87.45\n";
  }
  std::string out;
  ASSERT_EQ(RunCommand(Tool() + " strength --direct-shear " + (dir / "shear.csv").string() +
                           " --cone-index-kpa 845.3 --compression-energy-j 5.2 --repose-deg 34.4",
                       &out),
            0)
      << out;
  EXPECT_NE(out.find("c = 20.00 kPa"), std::string::npos) << out;
  EXPECT_NE(out.find("phi = 34.00 deg"), std::string::npos) << out;
  EXPECT_NE(out.find("cone index 845.3 kPa"), std::string::npos) << out;
  EXPECT_EQ(RunCommand(Tool() + " strength", &out), 2) << out;
}

// Each subcommand has its own flags: one of another subcommand's is a usage error (exit 2).
TEST(TineCli, AFlagOfAnotherSubcommandIsAUsageError) {
  std::string out;
  EXPECT_EQ(RunCommand(Tool() + " predict --out /dev/null", &out), 2) << out;
  EXPECT_NE(out.find("--out is not a flag of `soilbin-tine predict` (it belongs to: table)"),
            std::string::npos)
      << out;
  EXPECT_EQ(RunCommand(Tool() + " predict --conditions x.csv", &out), 2) << out;
  EXPECT_EQ(RunCommand(Tool() + " strength --repose-deg 38 --model godwin-spoor", &out), 2) << out;
  EXPECT_EQ(
      RunCommand(Tool() + " table --speeds 400 --depths 150 -o /dev/null --candidates x", &out), 2)
      << out;
  EXPECT_EQ(
      RunCommand(Tool() + " fingerprints --speeds 400 --depths 150 -o /tmp/x --speed 400", &out), 2)
      << out;
  // The same flags where they belong.
  EXPECT_EQ(RunCommand(Tool() + " strength --repose-deg 38", &out), 0) << out;
}

}  // namespace
}  // namespace soilbin
