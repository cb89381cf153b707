// soilbin-doe end to end: the article's Table 3 from one command line, a fit written and read
// back, usage and data errors with their exit codes, and a flag of the other subcommand.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "soilbin/core/file_util.h"
#include "soilbin/io/csv_table.h"
#include "test_util.h"

namespace soilbin {
namespace {

using testing::BinaryPath;
using testing::ExpectClose;
using testing::RunCommand;
using testing::SampleDataPath;
using testing::ScratchDir;

std::string Doe() { return BinaryPath("soilbin-doe").string(); }
std::string Sample(const std::string& f) { return SampleDataPath("doe/" + f).string(); }

nlohmann::json ReadJson(const std::filesystem::path& p) {
  return nlohmann::json::parse(ReadFileToString(p).value());
}

TEST(DoeCliTest, HelpAndUsageErrors) {
  std::string out;
  EXPECT_EQ(RunCommand(Doe() + " --help", &out), 0);
  EXPECT_NE(out.find("design"), std::string::npos);
  EXPECT_EQ(RunCommand(Doe() + " design --help", &out), 0);
  EXPECT_NE(out.find("--generator"), std::string::npos);
  EXPECT_EQ(RunCommand(Doe() + " fit --help", &out), 0);
  EXPECT_NE(out.find("--backward"), std::string::npos);
  EXPECT_EQ(RunCommand(Doe(), &out), 2);
  EXPECT_EQ(RunCommand(Doe() + " brew", &out), 2);
  EXPECT_EQ(RunCommand(Doe() + " design --factor a:-:0:1", &out), 2) << out;  // No --out.
  ScratchDir dir;
  EXPECT_EQ(
      RunCommand(Doe() + " design --type cube --factor a:-:0:1 --out " + (dir / "x.csv").string(),
                 &out),
      2);
  EXPECT_NE(out.find("unknown design type 'cube'"), std::string::npos) << out;
  EXPECT_EQ(RunCommand(Doe() + " design --factor a:-:1:0 --factor b:-:0:1 --out " +
                           (dir / "x.csv").string(),
                       &out),
            2);
  EXPECT_NE(out.find("low (1) must be below high (0)"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.csv"));
}

TEST(DoeCliTest, OneLineReproducesTable3AsASet) {
  ScratchDir dir;
  std::string out;
  const std::string cmd = Doe() + " design --type ccd --factors " + Sample("table3_factors.csv") +
                          " --generator E=-ABCD --alpha face --centre 2 --randomise --seed 3" +
                          " --check-model quadratic --compare " + Sample("table3_ccd.csv") +
                          " --out " + (dir / "runs.csv").string() + " --summary " +
                          (dir / "design.json").string();
  ASSERT_EQ(RunCommand(cmd, &out), 0) << out;
  EXPECT_NE(out.find("the same 28 runs as a set"), std::string::npos) << out;
  const auto t = io::ReadCsvFile(dir / "runs.csv");
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  EXPECT_EQ(t->num_rows(), 28u);
  EXPECT_EQ(t->header()[3], "shear_modulus_pa");
  EXPECT_EQ(t->header().back(), "surface_energy_j_m2_coded");
  const auto j = ReadJson(dir / "design.json");
  EXPECT_EQ(j["comparison"]["equal_as_set"], true);
  EXPECT_EQ(j["resolution"], 5);
  EXPECT_EQ(j["defining_relation"][0], "I=-ABCDE");

  // The other half fraction is told apart, with exit code 1.
  EXPECT_EQ(RunCommand(Doe() + " design --factors " + Sample("table3_factors.csv") +
                           " --generator E=ABCD --centre 2 --compare " + Sample("table3_ccd.csv") +
                           " --out " + (dir / "other.csv").string(),
                       &out),
            1);
  EXPECT_NE(out.find("differs"), std::string::npos) << out;
}

TEST(DoeCliTest, CheckModelNamesAliasedTerms) {
  ScratchDir dir;
  std::string out;
  // 2^(3−1) with C = AB and 4 centre points cannot support the 2FI model.
  EXPECT_EQ(RunCommand(Doe() +
                           " design --type fractional --factor a:-:0:1 --factor b:-:0:1 "
                           "--factor c:-:0:1 --generator C=AB --centre 4 --check-model 2fi "
                           "--out " +
                           (dir / "f.csv").string(),
                       &out),
            1);
  EXPECT_NE(out.find("AB is aliased with C"), std::string::npos) << out;
}

TEST(DoeCliTest, FitWritesTablesThatMatchTheLibrary) {
  ScratchDir dir;
  std::string out;
  ASSERT_EQ(RunCommand(Doe() + " fit --data " +
                           testing::TestDataPath("rsm/ccd3_rotatable.data.csv").string() +
                           " --factor temp:C:10:20 --factor ratio:-:0.2:0.4 --factor "
                           "speed:rpm:100:300 --response y --model quadratic --grid 11 -o " +
                           dir.path().string(),
                       &out),
            0)
      << out;
  const auto j = ReadJson(dir / "y_fit.json");
  // R's values (tests/data/rsm/ccd3_rotatable.quadratic.golden.csv).
  ExpectClose(j["r_squared"].get<double>(), 0.95465827898222266, 0, 1e-10);
  ExpectClose(j["pred_r_squared"].get<double>(), 0.70064809943866335, 0, 1e-10);
  ExpectClose(j["coefficients"][1]["estimate"].get<double>(), 4.482001960602684, 0, 1e-10);
  const auto anova = io::ReadCsvFile(dir / "y_anova.csv");
  ASSERT_TRUE(anova.ok());
  bool lof = false;
  for (std::size_t r = 0; r < anova->num_rows(); ++r)
    if (anova->cell(r, 0) == "Lack of fit") {
      lof = true;
      ExpectClose(anova->Number(r, 4).value(), 4.3991487007626855, 0, 1e-10);
      ExpectClose(anova->Number(r, 5).value(), 0.064875043503319491, 0, 1e-10);
    }
  EXPECT_TRUE(lof);
  EXPECT_TRUE(std::filesystem::exists(dir / "y_report.txt"));
  const auto grid = io::ReadCsvFile(dir / "y_surface_grid.csv");
  ASSERT_TRUE(grid.ok());
  EXPECT_EQ(grid->num_rows(), 121u);
  EXPECT_EQ(grid->header()[0], "temp");
  // At the centre the surface equals the intercept (R: 50.408005907830471).
  ExpectClose(grid->Number(60, 2).value(), 50.408005907830471, 0, 1e-10);
  // A missing response column is a data error naming the columns present.
  EXPECT_EQ(
      RunCommand(Doe() + " fit --data " +
                     testing::TestDataPath("rsm/ccd3_rotatable.data.csv").string() +
                     " --factor-columns temp,ratio,speed --response z -o " + dir.path().string(),
                 &out),
      1);
  EXPECT_NE(out.find("temp"), std::string::npos) << out;
}

// Each subcommand has its own flags: one of the other subcommand's is a usage error (exit 2),
// named in the message, and nothing is written.
TEST(DoeCliTest, AFlagOfTheOtherSubcommandIsAUsageError) {
  ScratchDir dir;
  const std::string out_csv = (dir / "x.csv").string();
  std::string out;
  EXPECT_EQ(RunCommand(Doe() + " design --factor a:-:0:1 --out " + out_csv + " --data d.csv", &out),
            2)
      << out;
  EXPECT_NE(out.find("--data is not a flag of `soilbin-doe design` (it belongs to: fit)"),
            std::string::npos)
      << out;
  EXPECT_EQ(RunCommand(Doe() + " design --factor a:-:0:1 --out " + out_csv + " --backward", &out),
            2)
      << out;
  EXPECT_FALSE(std::filesystem::exists(out_csv));
  EXPECT_EQ(RunCommand(Doe() + " fit --data " + Sample("table6_draft.csv") +
                           " --response exp_mean_N --factor-columns speed_mm_s,depth_mm -o " +
                           (dir / "fit").string() + " --type ccd",
                       &out),
            2)
      << out;
  EXPECT_NE(out.find("type"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir / "fit"));
}

}  // namespace
}  // namespace soilbin
