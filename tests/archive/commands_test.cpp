// soilbin-archive's commands (archive/commands.h) as library calls, on a scratch archive holding
// the example processed session (sample_data/archive_example).
#include "soilbin/archive/commands.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "soilbin/core/file_util.h"
#include "soilbin/io/csv_table.h"
#include "test_util.h"

namespace soilbin::archive {
namespace {

constexpr char kExampleId[] = "2025-06-12-bayer-shank";

class ArchiveCommandsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    db_.archive = (dir_ / "lab.sqlite").string();
    SOILBIN_ASSERT_OK(RunAdd({db_, testing::SampleDataPath("archive_example").string(), false}));
  }
  std::string Read(const std::string& name) {
    auto text = ReadFileToString(dir_ / name);
    EXPECT_TRUE(text.ok()) << text.status().ToString();
    return text.ok() ? *text : "";
  }
  testing::ScratchDir dir_;
  ArchiveFlags db_;
};

TEST(ArchiveFlagsTest, FilterFromFlags) {
  FilterFlags f;
  f.sessions = {"a,b", "c"};
  f.speed = "400";
  const auto filter = BuildFilter(f);
  ASSERT_TRUE(filter.ok()) << filter.status().ToString();
  EXPECT_EQ(filter->session_ids, (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(filter->speed_mm_s, 400.0);
  EXPECT_FALSE(filter->depth_mm.has_value());
  f.depth = "deep";
  EXPECT_EQ(BuildFilter(f).status().message(), "--depth 'deep': expected a number");
  f.depth.clear();
  f.date_from = "2025-06-02";
  f.date_to = "2025-06-01";
  EXPECT_EQ(BuildFilter(f).status().message(), "date range 2025-06-02 to 2025-06-01 is empty");
  f.date_to = "June";
  EXPECT_EQ(BuildFilter(f).status().message(), "date 'June': expected YYYY-MM-DD");
  for (auto format : {OutputFormat::kText, OutputFormat::kCsv, OutputFormat::kJson})
    EXPECT_EQ(*OutputFormatFromString(ToString(format)), format);
  EXPECT_EQ(OutputFormatFromString("xml").status().message(),
            "--format 'xml': expected text, csv or json");
  EXPECT_EQ(*ExportFormatFromString("text"), OutputFormat::kCsv);
  EXPECT_EQ(ExportFormatFromString("json").status().message(),
            "export: --format 'json': only csv is written");
}

TEST(ArchiveFlagsTest, TextListPadsEachColumnToItsWidestCell) {
  SessionSummary a;
  a.session_id = "s";
  a.soil = "a long soil name";
  a.runs = 12;
  const std::string text = FormatSessionList({a}, OutputFormat::kText);
  const auto lines = std::count(text.begin(), text.end(), '\n');
  ASSERT_EQ(lines, 2);
  const std::string header = text.substr(0, text.find('\n'));
  const std::string row = text.substr(text.find('\n') + 1);
  // Every column starts at the same place in the header and the row.
  EXPECT_EQ(header.find("tool"), row.find("  ", row.find("a long soil name")) + 2);
  EXPECT_EQ(header.find("session_id"), 0u);
  EXPECT_EQ(header.find("date"), std::string("session_id  ").size());
  const auto json = nlohmann::json::parse(FormatSessionList({a}, OutputFormat::kJson));
  EXPECT_EQ(json[0]["runs"], 12);
  EXPECT_EQ(json[0]["soil"], "a long soil name");
}

TEST_F(ArchiveCommandsTest, ListShowAndExportWriteTheirFiles) {
  ListFlags list{db_, {}, OutputFormat::kCsv, (dir_ / "list.csv").string()};
  SOILBIN_ASSERT_OK(RunList(list));
  const auto table = io::ParseCsv(Read("list.csv"), "list.csv");
  ASSERT_TRUE(table.ok()) << table.status().ToString();
  ASSERT_EQ(table->num_rows(), 1u);
  EXPECT_EQ(table->cell(0, *table->ColumnIndex("runs")), "45");

  list.filter.soil = "Other soil";
  list.output = (dir_ / "none.csv").string();
  SOILBIN_ASSERT_OK(RunList(list));
  EXPECT_EQ(io::ParseCsv(Read("none.csv"), "none.csv")->num_rows(), 0u);

  SOILBIN_ASSERT_OK(RunShow({db_, kExampleId, OutputFormat::kJson, (dir_ / "s.json").string()}));
  const auto show = nlohmann::json::parse(Read("s.json"));
  EXPECT_EQ(show["session"]["id"], kExampleId);
  EXPECT_EQ(show["runs"].size(), 45u);
  // The first condition as the processed folder's conditions.csv has it.
  EXPECT_EQ(show["conditions"][0]["draft_N_mean"], 108.3);
  EXPECT_EQ(show["conditions"][0]["draft_N_n"], 3);
  SOILBIN_ASSERT_OK(RunShow({db_, kExampleId, OutputFormat::kText, (dir_ / "s.txt").string()}));
  EXPECT_NE(Read("s.txt").find("350  100  108.3  3.8  3"), std::string::npos) << Read("s.txt");
  EXPECT_EQ(RunShow({db_, kExampleId, OutputFormat::kCsv, ""}).code(),
            StatusCode::kInvalidArgument);

  SOILBIN_ASSERT_OK(
      RunExport({db_, {}, {"draft_N"}, OutputFormat::kCsv, (dir_ / "export.csv").string()}));
  const auto exported = io::ReadCsvFile(dir_ / "export.csv");
  ASSERT_TRUE(exported.ok()) << exported.status().ToString();
  EXPECT_EQ(exported->num_rows(), 15u);
  EXPECT_FALSE(exported->ColumnIndex("rupture_mm2_mean").ok());  // Only the asked response.
  EXPECT_EQ(RunExport({db_, {}, {}, OutputFormat::kJson, ""}).code(), StatusCode::kInvalidArgument);
}

TEST_F(ArchiveCommandsTest, ExperimentTableForValidation) {
  FilterFlags filter;
  filter.sessions = {kExampleId};
  const auto table = LoadExperimentTable(db_.archive, filter, {"draft_N", "rupture_mm2"});
  ASSERT_TRUE(table.ok()) << table.status().ToString();
  EXPECT_EQ(table->num_rows(), 15u);
  EXPECT_EQ(table->cell(0, *table->ColumnIndex("rupture_mm2_mean")), "2385.6");
  filter.sessions = {"no-such-session"};
  const auto none = LoadExperimentTable(db_.archive, filter, {});
  EXPECT_TRUE(!none.ok() || none->num_rows() == 0u);
  EXPECT_EQ(LoadExperimentTable(db_.archive, {}, {"draft_N", "draft_N"}).status().code(),
            StatusCode::kInvalidArgument);
}

TEST_F(ArchiveCommandsTest, RemoveNeedsYesAndWaitIsChecked) {
  EXPECT_EQ(RunRemove({db_, kExampleId, false}).code(), StatusCode::kInvalidArgument);
  ArchiveFlags bad = db_;
  bad.wait_s = -1;
  EXPECT_EQ(RunList({bad, {}, OutputFormat::kCsv, ""}).message(),
            "--wait-s -1: expected 0 to 86400 seconds");
  SOILBIN_ASSERT_OK(RunRemove({db_, kExampleId, true}));
  EXPECT_EQ(RunShow({db_, kExampleId, OutputFormat::kJson, ""}).code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace soilbin::archive
