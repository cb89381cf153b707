// soilbin-diagnose end to end on the sample walkthrough (tables only; no DEM): usage errors,
// the plan with its budget, and analyze writing every machine-readable output.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "soilbin/io/csv_table.h"
#include "test_util.h"

namespace soilbin {
namespace {

using testing::BinaryPath;
using testing::RunCommand;
using testing::SampleDataPath;

std::string Tool() { return BinaryPath("soilbin-diagnose").string(); }
std::string Read(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(DiagnoseCli, HelpAndUsage) {
  std::string out;
  EXPECT_EQ(RunCommand(Tool() + " --help", &out), 0);
  EXPECT_NE(out.find("analyze"), std::string::npos);
  EXPECT_EQ(RunCommand(Tool() + " analyze --help", &out), 0);
  EXPECT_NE(out.find("--prior"), std::string::npos);
  EXPECT_EQ(RunCommand(Tool() + " analyze", &out), 2) << out;  // --manifest is required.
  EXPECT_EQ(RunCommand(Tool() + " frobnicate", &out), 2) << out;
  EXPECT_EQ(RunCommand(Tool() + " analyze --manifest /nonexistent.json", &out), 1) << out;
}

TEST(DiagnoseCli, PlanPrintsTheBudgetAndWritesTheRuns) {
  testing::ScratchDir dir;
  std::string out;
  const std::string cmd = Tool() + " plan --manifest " +
                          SampleDataPath("diagnose/manifest.json").string() +
                          " --screening --out-dir " + dir.path().string();
  ASSERT_EQ(RunCommand(cmd, &out), 0) << out;
  // 12 conditions, 2 seeds, 4 candidates screened on 5 conditions, 2 completed on 7.
  EXPECT_NE(out.find("baseline               12 runs"), std::string::npos) << out;
  EXPECT_NE(out.find("fingerprints           34 runs"), std::string::npos) << out;
  auto runs = io::ReadCsvFile(dir / "runs.csv");
  ASSERT_TRUE(runs.ok()) << runs.status().ToString();
  EXPECT_EQ(runs.value().num_rows(), 1u + 2u + 4u);
  const std::string script = Read(dir / "run_plan.sh");
  EXPECT_NE(script.find("soilbin-dem sweep"), std::string::npos);
  EXPECT_NE(script.find("override_tool_adhesion.json"), std::string::npos);
  EXPECT_NE(Read(dir / "override_tool_adhesion.json").find("\"adhesion_stress\""),
            std::string::npos);
}

TEST(DiagnoseCli, ScreeningAnalysisBudgetCompletesOnlyTheLeaders) {
  // The sample manifest with every fingerprint cut to its first 5 conditions (a screening pass):
  // the budget analyze prints completes exactly the candidates next_runs.csv completes.
  testing::ScratchDir dir;
  const auto src = SampleDataPath("diagnose");
  std::string manifest = Read(src / "manifest.json");
  for (const char* name : {"liquid_bridge", "hysteretic_spring", "rate_damping", "tool_adhesion"}) {
    const std::string table = std::string("fp_") + name + ".csv";
    std::istringstream in(Read(src / table));
    std::ofstream out(dir / table);
    std::string line;
    int data_rows = 0;
    bool header = false;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      if (!header) {
        header = true;
      } else if (++data_rows > 5) {
        continue;
      }
      out << line << "\n";
    }
    ASSERT_EQ(data_rows, 12) << table;
  }
  // Every other path of the manifest stays the sample's (absolute).
  for (const char* rel : {"../article/experiment_conditions.csv", "../article/dem_results.csv",
                          "../dem/soil_bin_article.yaml", "baseline_seed2.csv",
                          "baseline_seed3.csv", "confirm_hysteretic_spring.csv"}) {
    const std::string quoted = std::string("\"") + rel + "\"";
    const auto at = manifest.find(quoted);
    ASSERT_NE(at, std::string::npos) << rel;
    manifest.replace(at, quoted.size(), "\"" + (src / rel).lexically_normal().string() + "\"");
  }
  { std::ofstream(dir / "manifest.json") << manifest; }
  std::string out;
  ASSERT_EQ(RunCommand(Tool() + " analyze --manifest " + (dir / "manifest.json").string() +
                           " --no-report -o " + (dir / "out").string(),
                       &out),
            0)
      << out;
  auto next = io::ReadCsvFile(dir / "out" / "next_runs.csv");
  ASSERT_TRUE(next.ok()) << next.status().ToString();
  const io::CsvTable& t = next.value();
  auto action = t.ColumnIndex("action"), candidate = t.ColumnIndex("candidate");
  ASSERT_TRUE(action.ok() && candidate.ok());
  std::set<std::string> completed;
  for (std::size_t r = 0; r < t.num_rows(); ++r)
    if (t.cell(r, action.value()) == "complete-fingerprint")
      completed.insert(t.cell(r, candidate.value()));
  ASSERT_FALSE(completed.empty()) << out;
  EXPECT_NE(out.find("screening 4 x 5 + completing " + std::to_string(completed.size()) + " x 7"),
            std::string::npos)
      << out;
}

TEST(DiagnoseCli, PlanExecuteRunsTheCommandsAndResumes) {
  testing::ScratchDir dir;
  std::string out;
  // A stand-in for soilbin-dem sweep: copies the condition list to the table.
  const std::string cmd = Tool() + " plan --manifest " +
                          SampleDataPath("diagnose/manifest.json").string() +
                          " --seeds 1 --execute --command-template 'cp {conditions} {table}'" +
                          " --out-dir " + dir.path().string();
  ASSERT_EQ(RunCommand(cmd, &out), 0) << out;
  for (const char* t : {"baseline.csv", "baseline_seed2.csv", "fp_liquid_bridge.csv"})
    EXPECT_TRUE(std::filesystem::exists(dir / t)) << t;
  std::filesystem::remove(dir / "fp_liquid_bridge.csv");
  ASSERT_EQ(RunCommand(cmd + " -v", &out), 0) << out;
  EXPECT_NE(out.find("baseline.csv exists, not rerun"), std::string::npos) << out;
  EXPECT_TRUE(std::filesystem::exists(dir / "fp_liquid_bridge.csv"));
  // A failing command fails the plan (exit 1) after trying every run.
  EXPECT_EQ(
      RunCommand(Tool() + " plan --manifest " + SampleDataPath("diagnose/manifest.json").string() +
                     " --seeds 0 --execute --command-template false --out-dir " +
                     (dir / "f").string(),
                 &out),
      1)
      << out;
  EXPECT_NE(out.find("5 of 5 DEM runs failed"), std::string::npos) << out;
}

TEST(DiagnoseCli, AnalyzeWritesTheOutputsAndNeverTheInputs) {
  testing::ScratchDir dir;
  const auto manifest = SampleDataPath("diagnose/manifest.json");
  const std::string before = Read(SampleDataPath("article/dem_results.csv"));
  std::string out;
  const std::string cmd = Tool() + " analyze --no-report --manifest " + manifest.string() +
                          " --out-dir " + dir.path().string();
  ASSERT_EQ(RunCommand(cmd, &out), 0) << out;
  EXPECT_NE(out.find("verdict:"), std::string::npos) << out;
  for (const char* f : {"residuals.csv", "candidates.csv", "loo.csv", "stages.csv",
                        "diagnosis.json", "next_runs.csv", "validation_before.md"})
    EXPECT_TRUE(std::filesystem::exists(dir / f)) << f;
  auto cands = io::ReadCsvFile(dir / "candidates.csv");
  ASSERT_TRUE(cands.ok());
  // Four candidates, "none" and a common shift per output.
  EXPECT_EQ(cands.value().num_rows(), 7u);
  EXPECT_EQ(cands.value().cell(4, 0), "none");
  EXPECT_EQ(cands.value().cell(5, 0), "shift:draft_N");
  auto res = io::ReadCsvFile(dir / "residuals.csv");
  ASSERT_TRUE(res.ok());
  EXPECT_EQ(res.value().num_rows(), 24u);  // 12 conditions × 2 outputs.
  EXPECT_EQ(Read(SampleDataPath("article/dem_results.csv")), before);
  // The sample's confirmation rerun agrees, so the override is confirmed.
  const std::string override_json = Read(dir / "effect_override.json");
  EXPECT_NE(override_json.find("\"status\": \"confirmed\""), std::string::npos) << override_json;
  EXPECT_NE(override_json.find("\"parameter\": \"plasticity_ratio\""), std::string::npos);
  // Restricting to an unknown candidate is a usage error naming it.
  EXPECT_EQ(RunCommand(cmd + " --candidates nonsense", &out), 2) << out;
  EXPECT_NE(out.find("nonsense"), std::string::npos);
}

// Each subcommand has its own flags: one of the other subcommand's is a usage error (exit 2), and
// nothing is written.
TEST(DiagnoseCli, AFlagOfTheOtherSubcommandIsAUsageError) {
  testing::ScratchDir dir;
  const std::string m = " --manifest " + SampleDataPath("diagnose/manifest.json").string() +
                        " -o " + (dir / "o").string();
  std::string out;
  EXPECT_EQ(RunCommand(Tool() + " analyze" + m + " --no-report --seeds 1", &out), 2) << out;
  EXPECT_NE(
      out.find("--seeds is not a flag of `soilbin-diagnose analyze` (it belongs to: plan, size)"),
      std::string::npos)
      << out;
  EXPECT_EQ(RunCommand(Tool() + " analyze" + m + " --no-report --scheduler slurm", &out), 2) << out;
  EXPECT_EQ(RunCommand(Tool() + " plan" + m + " --prior uniform", &out), 2) << out;
  EXPECT_NE(out.find("prior"), std::string::npos) << out;
  EXPECT_EQ(RunCommand(Tool() + " plan" + m + " --no-report", &out), 2) << out;
  EXPECT_FALSE(std::filesystem::exists(dir / "o"));
}

TEST(DiagnoseCli, SizeWritesTheTableAndRefusesBadTargets) {
  testing::ScratchDir dir;
  const std::string m = " --manifest " + SampleDataPath("diagnose/manifest.json").string() +
                        " -o " + (dir / "s").string();
  std::string out;
  ASSERT_EQ(RunCommand(Tool() + " size" + m +
                           " --target-change-percent 5 --seeds 0,2,8 --fingerprint-seeds 1,2 "
                           "--seconds-per-condition 60 --write-plan",
                       &out),
            0)
      << out;
  EXPECT_NE(out.find("Smallest plan meeting the target"), std::string::npos) << out;
  auto table = io::ReadCsvFile(dir / "s" / "sizing.csv");
  ASSERT_TRUE(table.ok()) << table.status().ToString();
  // 4 candidates × (S, F) with F ≤ 1 + S: (0,1), (2,1), (2,2), (8,1), (8,2); the shift per S.
  EXPECT_EQ(table->num_rows(), 4u * 5u + 3u);
  EXPECT_NE(Read(dir / "s" / "sizing.md").find("| candidate | S | F | θ_det |"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "s" / "plan" / "runs.csv"));
  testing::ScratchDir bad;
  const std::string mb = " --manifest " + SampleDataPath("diagnose/manifest.json").string() +
                         " -o " + (bad / "s").string();
  for (const char* flags :
       {"", " --target-change-percent -5", " --target-theta 0",
        " --target-change-percent 5 --target-theta 1",
        " --target-change-percent 5 --target-output vertical_N",
        " --target-change-percent 5 --seeds 1,x",
        " --target-change-percent 5 --fingerprint-seeds 0",
        " --target-change-percent 5 --power 1.5", " --target-change-percent 5 --prior uniform"}) {
    EXPECT_EQ(RunCommand(Tool() + " size" + mb + flags, &out), 2) << flags << "\n" << out;
  }
  EXPECT_FALSE(std::filesystem::exists(bad / "s"));
}

}  // namespace
}  // namespace soilbin
