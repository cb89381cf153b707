// soilbin-diagnose's commands as library calls: which experiment table is used (the flags', the
// manifest's, or the caller's archive reader with the manifest's outputs), the planned runs and
// their files (1 + S baseline runs, one fingerprint run per candidate on the 4 corners and the
// centre when screening, overrides at the candidates' reference strengths), their execution, and
// analyze's verdict line.
#include "soilbin/diagnose/commands.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "soilbin/core/logging.h"
#include "test_util.h"

namespace soilbin::diagnose {
namespace {

namespace fs = std::filesystem;
using testing::SampleDataPath;
using testing::ScratchDir;

const fs::path kManifest = SampleDataPath("diagnose/manifest.json");
const fs::path kExperiment = SampleDataPath("article/experiment_conditions.csv");

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(DiagnoseCommandsTest, ExperimentComesFromOneSourceOnly) {
  auto m = ReadManifest(kManifest);
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  std::vector<std::string> asked;
  const ArchiveExperiment archive = [&](const ExperimentFlags& f,
                                        const std::vector<std::string>& responses) {
    EXPECT_EQ(f.archive, "lab.sqlite");
    asked = responses;
    return io::ReadCsvFile(kExperiment);
  };
  ExperimentFlags f;
  auto manifests = LoadExperiment(f, *m, archive);  // The manifest's experiment.
  ASSERT_TRUE(manifests.ok()) << manifests.status().ToString();
  EXPECT_EQ(manifests->num_rows(), 12u);
  EXPECT_TRUE(asked.empty());
  f.archive = "lab.sqlite";
  auto from_archive = LoadExperiment(f, *m, archive);
  ASSERT_TRUE(from_archive.ok());
  EXPECT_EQ(asked, (std::vector<std::string>{"draft_N", "rupture_mm2"}));
  EXPECT_EQ(LoadExperiment(f, *m, nullptr).status().code(), StatusCode::kInvalidArgument);
  f.experiment = kExperiment.string();
  EXPECT_EQ(LoadExperiment(f, *m, archive).status().code(), StatusCode::kInvalidArgument);
  f.archive.clear();
  f.experiment = "/nonexistent/experiment.csv";
  EXPECT_FALSE(LoadExperiment(f, *m, archive).ok());
  Manifest without = *m;
  without.experiment.clear();
  EXPECT_EQ(LoadExperiment({}, without, archive).status().code(), StatusCode::kInvalidArgument);
}

TEST(DiagnoseCommandsTest, PlanWritesTheRunsAndExecutesThem) {
  SetVerbosity(Verbosity::kQuiet);
  ScratchDir dir;
  PlanFlags f;
  f.manifest = kManifest.string();
  f.out_dir = (dir / "plan").string();
  f.seeds = 1;
  f.screening = true;
  f.command_template = "echo {seed} {name} > {table}";
  f.execute = true;
  SOILBIN_ASSERT_OK(RunPlan(f, nullptr));

  auto runs = io::ReadCsvFile(dir / "plan" / "runs.csv");
  ASSERT_TRUE(runs.ok()) << runs.status().ToString();
  ASSERT_EQ(runs->num_rows(), 1u + 1u + 4u);  // Baseline, one seed, four candidates.
  EXPECT_EQ(runs->cell(0, 0), "baseline");
  EXPECT_EQ(runs->cell(1, 0), "seed_2");
  EXPECT_EQ(runs->cell(4, 0), "fp_rate_damping");
  EXPECT_EQ(runs->cell(0, 5), "12");
  EXPECT_EQ(runs->cell(4, 5), "5");  // 2 x 2 corners and the centre of the 3 x 4 grid.
  EXPECT_EQ(io::ReadCsvFile(dir / "plan" / "conditions_all.csv")->num_rows(), 12u);
  EXPECT_EQ(io::ReadCsvFile(dir / "plan" / "conditions_screening.csv")->num_rows(), 5u);
  // Executed: each table holds its run's seed and name.
  EXPECT_EQ(ReadText(dir / "plan" / "baseline.csv"), "1 baseline\n");
  EXPECT_EQ(ReadText(dir / "plan" / "baseline_seed2.csv"), "2 seed_2\n");
  EXPECT_EQ(ReadText(dir / "plan" / "fp_tool_adhesion.csv"), "1 fp_tool_adhesion\n");

  const auto ov = nlohmann::json::parse(ReadText(dir / "plan" / "override_rate_damping.json"));
  EXPECT_EQ(ov["status"], "fingerprint");
  EXPECT_EQ(ov["baseline_scenario"], "../dem/soil_bin_article.yaml");
  ASSERT_EQ(ov["effects"].size(), 1u);
  EXPECT_EQ(ov["effects"][0]["parameter"], "coefficient");
  EXPECT_EQ(ov["effects"][0]["value"].get<double>(), 2000.0);
  const auto base = nlohmann::json::parse(ReadText(dir / "plan" / "override_baseline.json"));
  EXPECT_TRUE(base["effects"].empty());

  f.seeds = -1;
  EXPECT_EQ(RunPlan(f, nullptr).code(), StatusCode::kInvalidArgument);
  // A failing command fails the plan (exit 1), the others still run.
  f.seeds = 0;
  f.out_dir = (dir / "fail").string();
  f.command_template = "test {name} != fp_liquid_bridge && echo x > {table}";
  EXPECT_EQ(RunPlan(f, nullptr).code(), StatusCode::kDataError);
  EXPECT_TRUE(fs::exists(dir / "fail" / "fp_rate_damping.csv"));
  SetVerbosity(Verbosity::kNormal);
}

TEST(DiagnoseCommandsTest, AnalyzePrintsTheVerdict) {
  SetVerbosity(Verbosity::kQuiet);
  ScratchDir dir;
  AnalyzeFlags f;
  f.manifest = kManifest.string();
  f.out_dir = (dir / "d").string();
  f.no_report = true;
  std::ostringstream out;
  SOILBIN_ASSERT_OK(RunAnalyze(f, nullptr, out));
  EXPECT_EQ(out.str().rfind("verdict: ", 0), 0u) << out.str();
  EXPECT_TRUE(fs::exists(dir / "d" / "diagnosis.json"));
  f.prior = "cauchy";
  EXPECT_EQ(RunAnalyze(f, nullptr, out).code(), StatusCode::kInvalidArgument);
  SetVerbosity(Verbosity::kNormal);
}

}  // namespace
}  // namespace soilbin::diagnose
