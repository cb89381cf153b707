// End-to-end tests of the soilbin-validate program: flags, exit codes, outputs.
#include <gtest/gtest.h>

#include <fstream>

#include "soilbin/core/file_util.h"
#include "soilbin/io/csv_table.h"
#include "test_util.h"

namespace soilbin {
namespace {

using testing::BinaryPath;
using testing::RunCommand;
using testing::SampleDataPath;
using testing::ScratchDir;
using testing::SourcePath;

std::string Tool() { return BinaryPath("soilbin-validate").string(); }

std::string ArticleArgs() {
  return " --experiment " + SampleDataPath("article/experiment_conditions.csv").string() +
         " --simulation " + SampleDataPath("article/dem_results.csv").string() +
         " --factors speed_mm_s,depth_mm --responses draft_N,rupture_mm2";
}

TEST(ValidateCliTest, HelpListsEveryFlag) {
  std::string out;
  EXPECT_EQ(RunCommand(Tool() + " --help", &out), 0);
  for (const char* flag :
       {"--experiment", "--simulation", "--factors", "--responses", "--denominator",
        "--experiment-schema", "--out-dir", "--formats", "--require-all-matched", "--quiet"})
    EXPECT_NE(out.find(flag), std::string::npos) << flag;
}

TEST(ValidateCliTest, UsageErrorsExitTwo) {
  std::string out;
  EXPECT_EQ(RunCommand(Tool() + " --experiment x.csv", &out), 2) << out;
  EXPECT_EQ(RunCommand(Tool() + " --bogus", &out), 2) << out;
  ScratchDir dir;
  EXPECT_EQ(
      RunCommand(Tool() + ArticleArgs() + " --denominator dem -o " + dir.path().string(), &out), 2)
      << out;
  EXPECT_NE(out.find("expected 'measured' or 'simulated'"), std::string::npos) << out;
  EXPECT_EQ(
      RunCommand(Tool() + ArticleArgs() + " --formats md,pdf -o " + dir.path().string(), &out), 2);
}

TEST(ValidateCliTest, AnArchiveFilterWithACsvExperimentIsAUsageError) {
  std::string out;
  ScratchDir dir;
  for (const char* flag :
       {"--archive-soil loam", "--archive-session s1", "--archive-from 2026-01-01"}) {
    EXPECT_EQ(RunCommand(Tool() + ArticleArgs() + " -o " + dir.path().string() + " " + flag, &out),
              2)
        << flag;
    EXPECT_NE(out.find("need --experiment-archive"), std::string::npos) << out;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "validation.md"));
}

TEST(ValidateCliTest, AFlagOfAnotherToolIsAUsageErrorNamingIt) {
  std::string out;
  ScratchDir dir;
  // --replace is soilbin-archive's, --config soilbin-draft's: neither belongs here.
  for (const char* flag : {"--replace", "--config x.json"}) {
    EXPECT_EQ(RunCommand(Tool() + ArticleArgs() + " -o " + dir.path().string() + " " + flag, &out),
              2)
        << flag;
    EXPECT_NE(out.find("usage error"), std::string::npos) << out;
    EXPECT_NE(out.find(std::string(flag).substr(0, std::string(flag).find(' '))), std::string::npos)
        << out;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "validation.md"));  // Nothing was written.
}

TEST(ValidateCliTest, MissingInputExitsOneAndNamesIt) {
  ScratchDir dir;
  std::string out;
  EXPECT_EQ(RunCommand(Tool() +
                           " --experiment /no/such.csv --simulation /no/sim.csv --factors a "
                           "--responses b -o " +
                           dir.path().string(),
                       &out),
            1);
  EXPECT_NE(out.find("/no/such.csv"), std::string::npos) << out;
}

TEST(ValidateCliTest, WritesEveryFormatAndIsByteIdenticalOnRerun) {
  ScratchDir dir;
  std::string out;
  const std::string cmd = Tool() + ArticleArgs() + " -q -o " + dir.path().string();
  ASSERT_EQ(RunCommand(cmd, &out), 0) << out;
  EXPECT_TRUE(out.empty()) << "-q must silence stderr: " << out;
  for (const char* f : {"validation.md", "validation.csv", "validation_summary.csv",
                        "validation.tex", "validation.json"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  const std::string first = *ReadFileToString(dir / "validation.json");
  ASSERT_EQ(RunCommand(cmd, &out), 0);
  EXPECT_EQ(*ReadFileToString(dir / "validation.json"), first);
  const auto summary = io::ReadCsvFile(dir / "validation_summary.csv");
  ASSERT_TRUE(summary.ok());
  const std::size_t aare = *summary->ColumnIndex("aare_pct");
  testing::ExpectClose(*summary->Number(0, aare), 1.80, 0.005);
  testing::ExpectClose(*summary->Number(1, aare), 6.75, 0.005);
}

TEST(ValidateCliTest, SchemaViolationExitsOneWithLineAndColumn) {
  ScratchDir dir;
  SOILBIN_ASSERT_OK(WriteFileAtomically(
      dir / "exp.csv", "speed_mm_s,depth_mm,draft_N_mean,rupture_mm2_mean\n350,100,-,5\n"));
  std::string out;
  EXPECT_EQ(
      RunCommand(Tool() + " --experiment " + (dir / "exp.csv").string() + " --simulation " +
                     SampleDataPath("article/dem_results.csv").string() + " --experiment-schema " +
                     SourcePath("data_schema/experiment_conditions.schema.json").string() +
                     " --factors speed_mm_s,depth_mm --responses draft_N -o " + dir.path().string(),
                 &out),
      1);
  EXPECT_NE(out.find("exp.csv:2:3 'draft_N_mean': found '-', expected a number"), std::string::npos)
      << out;
}

TEST(ValidateCliTest, UnmatchedConditionsWarnAndCanFail) {
  ScratchDir dir;
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "sim.csv",
                                        "speed_mm_s,depth_mm,draft_N\n350,100,110\n350,200,120\n"));
  const std::string cmd =
      Tool() + " --experiment " + SampleDataPath("article/experiment_conditions.csv").string() +
      " --simulation " + (dir / "sim.csv").string() +
      " --factors speed_mm_s,depth_mm --responses draft_N -o " + dir.path().string();
  std::string out;
  EXPECT_EQ(RunCommand(cmd, &out), 0) << out;
  EXPECT_NE(out.find("unmatched condition (simulation only)"), std::string::npos) << out;
  EXPECT_EQ(RunCommand(cmd + " --require-all-matched", &out), 1);
}

// A DEM sweep whose run found no rupture in one condition writes an empty cell: that condition is
// left out of the rupture comparison (said on stderr and in the Markdown), the draft keeps all 12.
TEST(ValidateCliTest, EmptyCellIsLeftOutOfThatResponseAndSaid) {
  ScratchDir dir;
  auto sim = ReadFileToString(SampleDataPath("article/dem_results.csv"));
  ASSERT_TRUE(sim.ok());
  // Empty the last field (rupture) of the first data row, after the comments and the header.
  std::string text = *sim;
  const auto header = text.find("speed_mm_s,depth_mm,draft_N,rupture_mm2\n");
  ASSERT_NE(header, std::string::npos);
  const auto first_eol = text.find('\n', header);
  const auto second_eol = text.find('\n', first_eol + 1);
  const auto last_comma = text.rfind(',', second_eol);
  ASSERT_NE(last_comma, std::string::npos);
  text.erase(last_comma + 1, second_eol - last_comma - 1);
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "sim.csv", text));
  const std::string cmd =
      Tool() + " --experiment " + SampleDataPath("article/experiment_conditions.csv").string() +
      " --simulation " + (dir / "sim.csv").string() +
      " --factors speed_mm_s,depth_mm --responses draft_N,rupture_mm2 --formats md,json -o " +
      dir.path().string();
  std::string out;
  ASSERT_EQ(RunCommand(cmd, &out), 0) << out;
  EXPECT_NE(out.find("rupture_mm2: empty cell in the simulation table"), std::string::npos) << out;
  EXPECT_NE(out.find("draft_N: n = 12"), std::string::npos) << out;
  EXPECT_NE(out.find("rupture_mm2: n = 11"), std::string::npos) << out;
  auto md = ReadFileToString(dir / "validation.md");
  ASSERT_TRUE(md.ok());
  EXPECT_NE(md->find("## Missing values (not compared)"), std::string::npos) << *md;
  EXPECT_EQ(RunCommand(cmd + " --require-all-matched", &out), 1);
  EXPECT_NE(out.find("1 response cell(s) are empty on one side"), std::string::npos) << out;
}

}  // namespace
}  // namespace soilbin

namespace soilbin {
namespace {

TEST(ValidateCliTest, ExperimentSideFromTheArchive) {
  ScratchDir dir;
  const std::string db = (dir / "archive.sqlite").string();
  std::string out;
  ASSERT_EQ(RunCommand(BinaryPath("soilbin-archive").string() + " add " +
                           SampleDataPath("archive_example").string() + " --archive " + db + " -q",
                       &out),
            0)
      << out;
  const std::string base =
      Tool() + " --simulation " + SampleDataPath("article/dem_results.csv").string() +
      " --factors speed_mm_s,depth_mm --responses draft_N,rupture_mm2 -o " + dir.path().string();
  ASSERT_EQ(RunCommand(base + " --experiment-archive " + db, &out), 0) << out;
  // The example session has 200 mm rows that the article's DEM table lacks: listed, not dropped.
  EXPECT_NE(out.find("unmatched condition (experiment only)"), std::string::npos) << out;
  EXPECT_NE(out.find("experiment side: 15 condition(s)"), std::string::npos) << out;
  const auto summary = io::ReadCsvFile(dir / "validation_summary.csv");
  ASSERT_TRUE(summary.ok());
  EXPECT_EQ(summary->cell(0, *summary->ColumnIndex("n")), "12");
  // Exactly one experiment source.
  EXPECT_EQ(RunCommand(base, &out), 2);
  EXPECT_EQ(RunCommand(base + " --experiment-archive " + db + " --experiment x.csv", &out), 2);
  // A session that is not there matches nothing.
  EXPECT_EQ(RunCommand(base + " --experiment-archive " + db + " --archive-session nope", &out), 1)
      << out;
}

}  // namespace
}  // namespace soilbin
