// ExportExperimentTable: the archived example session's conditions come back as the experiment
// table, value for value as its conditions.csv, with rows named by the label; a filter that
// selects nothing, a response never measured, and a missing archive are errors.
#include "soilbin/archive/experiment_table.h"

#include <gtest/gtest.h>

#include "soilbin/archive/processed_session.h"
#include "test_util.h"

namespace soilbin::archive {
namespace {

TEST(ExperimentTableTest, TheArchivedConditionsAreTheExperiment) {
  testing::ScratchDir dir;
  const auto db = dir / "lab.sqlite";
  {
    auto a = Archive::Open(db, Archive::Mode::kReadWrite);
    ASSERT_TRUE(a.ok()) << a.status().ToString();
    auto s = LoadProcessedSession(testing::SampleDataPath("archive_example"));
    ASSERT_TRUE(s.ok()) << s.status().ToString();
    ASSERT_TRUE(a->AddSession(*s).ok());
  }
  ExportOptions options;
  options.responses = {"draft_N"};
  auto t = ExportExperimentTable(db, options, "lab (archive)");
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  const auto original = io::ReadCsvFile(testing::SampleDataPath("archive_example/conditions.csv"));
  ASSERT_TRUE(original.ok());
  ASSERT_EQ(t->num_rows(), original->num_rows());
  EXPECT_EQ(t->header(), (std::vector<std::string>{"speed_mm_s", "depth_mm", "draft_N_mean",
                                                   "draft_N_sd", "draft_N_n"}));
  for (std::size_t r = 0; r < t->num_rows(); ++r)
    for (std::size_t c = 0; c < t->num_columns(); ++c)
      EXPECT_EQ(*t->Number(r, c), *original->Number(r, c)) << "row " << r << " col " << c;
  EXPECT_NE(t->Where(0).find("lab (archive)"), std::string::npos) << t->Where(0);

  options.filter.session_ids = {"no-such-session"};
  EXPECT_FALSE(ExportExperimentTable(db, options, "lab").ok());
  options.filter.session_ids.clear();
  options.responses = {"torque_Nm"};
  EXPECT_FALSE(ExportExperimentTable(db, options, "lab").ok());
  EXPECT_FALSE(ExportExperimentTable(dir / "missing.sqlite", {}, "lab").ok());
}

}  // namespace
}  // namespace soilbin::archive
