// End-to-end tests of the soilbin-archive program: commands, flags, exit codes, outputs.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "soilbin/core/file_util.h"
#include "soilbin/core/sha256.h"
#include "soilbin/io/csv_table.h"
#include "test_util.h"

namespace soilbin {
namespace {

using testing::BinaryPath;
using testing::RunCommand;
using testing::SampleDataPath;
using testing::ScratchDir;

std::string Tool() { return BinaryPath("soilbin-archive").string(); }
std::string Example() { return SampleDataPath("archive_example").string(); }

class ArchiveCliTest : public ::testing::Test {
 protected:
  std::string Archive() const { return " --archive " + (dir_ / "lab.sqlite").string(); }
  int Cmd(const std::string& args, std::string* out) {
    return RunCommand(Tool() + " " + args + Archive(), out);
  }
  ScratchDir dir_;
};

TEST_F(ArchiveCliTest, HelpListsEveryCommandAndFlag) {
  std::string out;
  ASSERT_EQ(RunCommand(Tool() + " --help", &out), 0);
  for (const char* word : {"add", "FOLDER", "list", "show", "SESSION_ID", "export", "remove"})
    EXPECT_NE(out.find(word), std::string::npos) << word;
  // Each command's --help lists its own flags and the common ones.
  for (const auto& [command, words] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"add", {"--replace"}},
           {"list",
            {"--session", "--soil", "--tool", "--speed", "--depth", "--from", "--to", "--format",
             "--output"}},
           {"show", {"--format", "--output"}},
           {"export", {"--session", "--speed", "--format", "--output", "--responses"}},
           {"remove", {"--yes"}}}) {
    ASSERT_EQ(RunCommand(Tool() + " " + command + " --help", &out), 0) << command;
    for (const std::string& word : words) EXPECT_NE(out.find(word), std::string::npos) << word;
    for (const char* word : {"--archive", "SOILBIN_ARCHIVE", "--wait-s", "--quiet", "--verbose"})
      EXPECT_NE(out.find(word), std::string::npos) << command << ": " << word;
  }
}

TEST_F(ArchiveCliTest, UsageErrorsExitTwo) {
  std::string out;
  EXPECT_EQ(RunCommand(Tool(), &out), 2) << out;
  EXPECT_NE(out.find("Usage: soilbin-archive add|list|show|export|remove"), std::string::npos)
      << out;
  EXPECT_EQ(Cmd("bogus", &out), 2);
  EXPECT_NE(out.find("unknown command 'bogus'"), std::string::npos) << out;
  EXPECT_EQ(Cmd("add", &out), 2);
  EXPECT_NE(out.find("'add' needs a FOLDER"), std::string::npos) << out;
  EXPECT_EQ(Cmd("list --yes", &out), 2);
  EXPECT_NE(out.find("--yes is not a flag of `soilbin-archive list` (it belongs to: remove)"),
            std::string::npos)
      << out;
  EXPECT_EQ(Cmd("show", &out), 2);
  EXPECT_NE(out.find("'show' needs a SESSION_ID"), std::string::npos) << out;
  EXPECT_EQ(Cmd("list extra", &out), 2);
  EXPECT_EQ(Cmd("list --bogus", &out), 2);
  ASSERT_EQ(Cmd("add " + Example(), &out), 0) << out;
  EXPECT_EQ(Cmd("list --format xml", &out), 2);
  EXPECT_NE(out.find("--format 'xml': expected text, csv or json"), std::string::npos) << out;
  EXPECT_EQ(Cmd("list --speed fast", &out), 2);
  EXPECT_NE(out.find("--speed 'fast': expected a number"), std::string::npos) << out;
  EXPECT_EQ(Cmd("remove 2025-06-12-bayer-shank", &out), 2);
  EXPECT_NE(out.find("needs --yes (nothing was removed)"), std::string::npos) << out;
  EXPECT_EQ(Cmd("list -q --format csv", &out), 0);
  EXPECT_NE(out.find("2025-06-12-bayer-shank"), std::string::npos);  // Still there.
}

TEST_F(ArchiveCliTest, AFlagOfAnotherCommandIsAUsageErrorNamingIt) {
  std::string out;
  ASSERT_EQ(Cmd("add -q " + Example(), &out), 0) << out;
  const auto before = Sha256File(dir_ / "lab.sqlite");
  for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
           {"add " + Example() + " --format json",
            "--format is not a flag of `soilbin-archive add` (it belongs to: list, show, export)"},
           {"list --replace",
            "--replace is not a flag of `soilbin-archive list` (it belongs to: add)"},
           {"show 2025-06-12-bayer-shank --soil x",
            "--soil is not a flag of `soilbin-archive show` (it belongs to: list, export)"},
           {"show 2025-06-12-bayer-shank --responses draft_N",
            "--responses is not a flag of `soilbin-archive show` (it belongs to: export)"},
           {"export --yes",
            "--yes is not a flag of `soilbin-archive export` (it belongs to: remove)"},
           {"remove 2025-06-12-bayer-shank --yes --output x.csv",
            "--output is not a flag of `soilbin-archive remove` (it belongs to: list, show, "
            "export)"}}) {
    EXPECT_EQ(Cmd(args, &out), 2) << args;
    EXPECT_NE(out.find("soilbin-archive: usage error: " + message), std::string::npos) << out;
  }
  EXPECT_EQ(*Sha256File(dir_ / "lab.sqlite"), *before);  // Not even remove --yes ran.
}

TEST_F(ArchiveCliTest, AddTwiceIsRefusedAndLeavesTheArchiveAsItWas) {
  std::string out;
  ASSERT_EQ(Cmd("add " + Example(), &out), 0) << out;
  EXPECT_NE(out.find("added session '2025-06-12-bayer-shank'"), std::string::npos) << out;
  const auto before = Sha256File(dir_ / "lab.sqlite");
  EXPECT_EQ(Cmd("add " + Example(), &out), 1);
  EXPECT_NE(out.find("is already in the archive"), std::string::npos) << out;
  EXPECT_EQ(*Sha256File(dir_ / "lab.sqlite"), *before);
  EXPECT_EQ(Cmd("add --replace " + Example(), &out), 0) << out;
  EXPECT_NE(out.find("replaced session"), std::string::npos) << out;
}

TEST_F(ArchiveCliTest, RejectedSessionNamesTheProblemAndChangesNothing) {
  std::string out;
  std::filesystem::copy(SampleDataPath("archive_example"), dir_ / "bad",
                        std::filesystem::copy_options::recursive);
  auto runs = ReadFileToString(dir_ / "bad/runs.csv");
  runs->replace(runs->find(",105.35,"), 8, ",heavy,");
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir_ / "bad/runs.csv", *runs));
  EXPECT_EQ(Cmd("add " + (dir_ / "bad").string(), &out), 1);
  EXPECT_NE(out.find("runs.csv:2:7 'draft_N': found 'heavy', expected a number"), std::string::npos)
      << out;
  EXPECT_EQ(Cmd("list", &out), 0) << out;  // The archive was created, and is empty.
  EXPECT_EQ(out.find("bayer"), std::string::npos) << out;
}

TEST_F(ArchiveCliTest, ListAndShowInEveryFormat) {
  std::string out;
  ASSERT_EQ(Cmd("add -q " + Example(), &out), 0) << out;
  EXPECT_TRUE(out.empty()) << out;  // -q: nothing on stderr.
  ASSERT_EQ(Cmd("list -q --format csv --output " + (dir_ / "list.csv").string(), &out), 0) << out;
  const auto list = io::ReadCsvFile(dir_ / "list.csv");
  ASSERT_TRUE(list.ok()) << list.status().ToString();
  ASSERT_EQ(list->num_rows(), 1u);
  EXPECT_EQ(list->cell(0, *list->ColumnIndex("soil")), "Bayer sandy loam");
  EXPECT_EQ(list->cell(0, *list->ColumnIndex("ok_runs")), "43");
  ASSERT_EQ(Cmd("list -q --format json --soil 'bayer sandy loam' --from 2025-06-01", &out), 0);
  const auto j = nlohmann::json::parse(out);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0]["conditions"], 15);
  ASSERT_EQ(Cmd("list -q --format json --tool other-tool", &out), 0);
  EXPECT_EQ(nlohmann::json::parse(out).size(), 0u);

  ASSERT_EQ(Cmd("show -q 2025-06-12-bayer-shank --format json", &out), 0) << out;
  const auto s = nlohmann::json::parse(out);
  EXPECT_EQ(s["session"]["soil"]["moisture_pct"], 4.0);
  EXPECT_EQ(s["runs"].size(), 45u);
  EXPECT_EQ(s["runs"][44]["status"], "excluded");
  EXPECT_TRUE(s["runs"][44]["draft_N"].is_null());
  EXPECT_EQ(s["conditions"][0]["draft_N_mean"], 108.3);
  EXPECT_EQ(s["provenance"]["inputs"].size(), 91u);
  EXPECT_EQ(s["provenance"]["settings"]["rupture"]["calibration"], "aruco");
  ASSERT_EQ(Cmd("show -q 2025-06-12-bayer-shank", &out), 0);
  EXPECT_NE(out.find("runs        45 (43 ok)"), std::string::npos) << out;
  EXPECT_EQ(Cmd("show 2025-01-01", &out), 1);
  EXPECT_NE(out.find("no session '2025-01-01' in the archive"), std::string::npos) << out;
}

// "Compare DEM runs against archived experiments" is export, then soilbin-validate.
TEST_F(ArchiveCliTest, ExportFeedsSoilbinValidate) {
  std::string out;
  ASSERT_EQ(Cmd("add -q " + Example(), &out), 0) << out;
  const std::string exported = (dir_ / "experiment.csv").string();
  ASSERT_EQ(Cmd("export -q --output " + exported, &out), 0) << out;
  const std::string cmd =
      BinaryPath("soilbin-validate").string() + " --experiment " + exported + " --simulation " +
      SampleDataPath("article/dem_results.csv").string() + " --experiment-schema " +
      testing::SourcePath("data_schema/experiment_conditions.schema.json").string() +
      " --factors speed_mm_s,depth_mm --responses draft_N,rupture_mm2 --formats csv -o " +
      (dir_ / "validation").string();
  ASSERT_EQ(RunCommand(cmd, &out), 0) << out;
  // The article's DEM table has no 200 mm rows: three experiment conditions stay unmatched.
  EXPECT_NE(out.find("unmatched condition (experiment only)"), std::string::npos) << out;
  const auto rows = io::ReadCsvFile(dir_ / "validation/validation.csv");
  ASSERT_TRUE(rows.ok()) << rows.status().ToString();
  EXPECT_EQ(rows->num_rows(), 24u);  // 12 matched conditions x 2 responses.

  // Filters narrow the export to one condition and one response.
  ASSERT_EQ(Cmd("export -q --speed 400 --depth 200 --responses rupture_mm2", &out), 0) << out;
  EXPECT_NE(out.find("speed_mm_s,depth_mm,rupture_mm2_mean,rupture_mm2_sd,rupture_mm2_n\n400,200,"),
            std::string::npos)
      << out;
  EXPECT_EQ(Cmd("export --soil clay", &out), 1);
  EXPECT_NE(out.find("no archived condition matches the query"), std::string::npos) << out;
}

TEST_F(ArchiveCliTest, RemoveAndTheArchiveLocation) {
  std::string out;
  // Read-only commands never create an archive.
  EXPECT_EQ(Cmd("list", &out), 1);
  EXPECT_NE(out.find("no archive there"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "lab.sqlite"));
  // $SOILBIN_ARCHIVE is the default location.
  const std::string env = "SOILBIN_ARCHIVE=" + (dir_ / "env.sqlite").string() + " ";
  ASSERT_EQ(RunCommand(env + Tool() + " add -q " + Example(), &out), 0) << out;
  EXPECT_TRUE(std::filesystem::exists(dir_ / "env.sqlite"));
  ASSERT_EQ(RunCommand(env + Tool() + " remove -q 2025-06-12-bayer-shank --yes", &out), 0) << out;
  EXPECT_EQ(RunCommand(env + Tool() + " remove 2025-06-12-bayer-shank --yes", &out), 1);
  EXPECT_NE(out.find("nothing was removed"), std::string::npos) << out;
}

}  // namespace
}  // namespace soilbin
