// soilbin-validate's command (validation/commands.h) as a library call, on two small tables whose
// relative errors are worked out by hand: RE = (simulated - measured) / measured (Eq. 2).
#include "soilbin/validation/commands.h"

#include <gtest/gtest.h>

#include <cmath>

#include "soilbin/core/file_util.h"
#include "test_util.h"

namespace soilbin::validation {
namespace {

namespace fs = std::filesystem;
using testing::ScratchDir;

constexpr char kExperiment[] =
    "speed_mm_s,depth_mm,draft_N_mean,draft_N_sd,draft_N_n\n"
    "350,150,100,4,3\n"
    "450,150,120,5,3\n";
constexpr char kSimulation[] =
    "speed_mm_s,depth_mm,draft_N\n"
    "350,150,110\n"
    "450,150,108\n"
    "550,150,130\n";  // No measurement at 550 mm/s.

class ValidateCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    SOILBIN_ASSERT_OK(WriteFileAtomically(dir_ / "exp.csv", kExperiment));
    SOILBIN_ASSERT_OK(WriteFileAtomically(dir_ / "sim.csv", kSimulation));
    flags_.experiment = (dir_ / "exp.csv").string();
    flags_.simulation = (dir_ / "sim.csv").string();
    flags_.spec.factors = {"speed_mm_s", "depth_mm"};
    flags_.spec.responses = {"draft_N"};
    flags_.out_dir = (dir_ / "out").string();
    flags_.formats = {TableFormat::kCsv};
  }
  ScratchDir dir_;
  ValidateFlags flags_;
};

TEST_F(ValidateCommandTest, WritesTheAskedFormatsWithTheRelativeErrors) {
  SOILBIN_ASSERT_OK(RunValidate(flags_, nullptr));
  EXPECT_TRUE(fs::exists(dir_ / "out/validation.csv"));
  EXPECT_TRUE(fs::exists(dir_ / "out/validation_summary.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "out/validation.md"));
  const auto summary = io::ReadCsvFile(dir_ / "out/validation_summary.csv");
  ASSERT_TRUE(summary.ok()) << summary.status().ToString();
  ASSERT_EQ(summary->num_rows(), 1u);
  const auto cell = [&](const char* column) {
    return summary->cell(0, *summary->ColumnIndex(column));
  };
  // RE = +10/100 and -12/120: |RE| 10 % twice, AARE 10 %, over the two matched conditions;
  // RMSE = sqrt((10² + 12²) / 2).
  EXPECT_EQ(cell("response"), "draft_N");
  EXPECT_EQ(cell("n"), "2");
  EXPECT_NEAR(std::stod(cell("aare_pct")), 10.0, 1e-9);
  EXPECT_NEAR(std::stod(cell("rmse")), std::sqrt((100.0 + 144.0) / 2.0), 1e-9);
}

TEST_F(ValidateCommandTest, ArchiveSideComesFromTheLoader) {
  flags_.experiment.clear();
  flags_.experiment_archive = "lab.sqlite";
  std::vector<std::string> asked;
  const auto loader = [&](const std::vector<std::string>& responses) -> Result<io::CsvTable> {
    asked = responses;
    return io::ParseCsv(kExperiment, "lab.sqlite (archive export)");
  };
  flags_.prefix = "from_archive";
  SOILBIN_ASSERT_OK(RunValidate(flags_, loader));
  EXPECT_EQ(asked, flags_.spec.responses);
  EXPECT_TRUE(fs::exists(dir_ / "out/from_archive.csv"));
  EXPECT_EQ(RunValidate(flags_, nullptr).code(), StatusCode::kInvalidArgument);
}

TEST_F(ValidateCommandTest, UsageAndDataErrors) {
  ValidateFlags both = flags_;
  both.experiment_archive = "lab.sqlite";
  EXPECT_EQ(RunValidate(both, nullptr).message(),
            "give exactly one of --experiment and --experiment-archive");
  ValidateFlags decimals = flags_;
  decimals.decimals = 11;
  EXPECT_EQ(RunValidate(decimals, nullptr).code(), StatusCode::kInvalidArgument);
  ValidateFlags strict = flags_;
  strict.require_all_matched = true;  // 550 mm/s is on one side only.
  const Status s = RunValidate(strict, nullptr);
  EXPECT_EQ(s.code(), StatusCode::kDataError);
  EXPECT_NE(s.message().find("1 condition(s) are on one side only"), std::string::npos);
  EXPECT_EQ(*TableFormatsFromList("md,json"),
            (std::vector<TableFormat>{TableFormat::kMarkdown, TableFormat::kJson}));
  EXPECT_FALSE(TableFormatsFromList("md,pdf").ok());
}

}  // namespace
}  // namespace soilbin::validation
