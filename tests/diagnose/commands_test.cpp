// soilbin-diagnose's commands as library calls: which experiment table is used (the flags', the
// manifest's, or the caller's archive reader with the manifest's outputs), the planned runs and
// their files (1 + S baseline runs, one fingerprint run per candidate on the 4 corners and the
// centre when screening, overrides at the candidates' reference strengths), their execution, and
// analyze's verdict line.
#include "soilbin/diagnose/commands.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "soilbin/core/logging.h"
#include "soilbin/core/strings.h"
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

TEST(DiagnoseCommandsTest, PlanRunsEachFingerprintOnItsPairedSeeds) {
  SetVerbosity(Verbosity::kQuiet);
  ScratchDir dir;
  PlanFlags f;
  f.manifest = kManifest.string();
  f.out_dir = (dir / "plan").string();
  f.seeds = 2;
  f.fingerprint_seeds = 3;
  SOILBIN_ASSERT_OK(RunPlan(f, nullptr));
  auto runs = io::ReadCsvFile(dir / "plan" / "runs.csv");
  ASSERT_TRUE(runs.ok()) << runs.status().ToString();
  ASSERT_EQ(runs->num_rows(), 1u + 2u + 4u * 3u);
  EXPECT_EQ(runs->cell(3, 0), "fp_liquid_bridge");
  EXPECT_EQ(runs->cell(4, 0), "fp_liquid_bridge_seed2");
  EXPECT_EQ(runs->cell(4, 4), "2");
  EXPECT_EQ(runs->cell(5, 0), "fp_liquid_bridge_seed3");
  EXPECT_EQ(runs->cell(5, 4), "3");
  EXPECT_EQ(runs->cell(5, 3), runs->cell(3, 3));  // The same override, on seed 3's bed.
  ScratchDir two;
  PlanFlags g = f;
  g.out_dir = (two / "plan").string();
  g.candidates = "tool_adhesion,rate_damping";
  SOILBIN_ASSERT_OK(RunPlan(g, nullptr));
  EXPECT_EQ(io::ReadCsvFile(two / "plan" / "runs.csv")->num_rows(), 1u + 2u + 2u * 3u);
  g.candidates = "gravity";
  EXPECT_EQ(RunPlan(g, nullptr).code(), StatusCode::kInvalidArgument);
  f.fingerprint_seeds = 4;  // Seed 4 has no baseline run to pair with.
  EXPECT_EQ(RunPlan(f, nullptr).code(), StatusCode::kInvalidArgument);
  SetVerbosity(Verbosity::kNormal);
}

// A candidate's "seed_tables" make its fingerprint the mean of the paired differences.
TEST(DiagnoseCommandsTest, SeedTablesAverageThePairedDifferences) {
  ScratchDir dir;
  const fs::path base = kManifest.parent_path();
  auto abs = [&](const std::string& f) { return (base / f).string(); };
  const std::string json = fmt::format(
      R"({{"factors": ["speed_mm_s", "depth_mm"], "outputs": ["draft_N", "rupture_mm2"],
  "experiment": "{}", "baseline": "{}", "baseline_seeds": ["{}"],
  "candidates": [{{"name": "liquid_bridge", "parameter": "m", "reference_value": 1,
                  "table": "{}", "seed_tables": ["{}"]}}]}})",
      kExperiment.string(), (base / "../article/dem_results.csv").string(),
      abs("baseline_seed2.csv"), abs("fp_liquid_bridge.csv"), abs("fp_rate_damping.csv"));
  auto m = ParseManifest(json, dir / "m.json");
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  auto ex = io::ReadCsvFile(kExperiment);
  ASSERT_TRUE(ex.ok());
  auto d = LoadDataset(*m, *ex);
  ASSERT_TRUE(d.ok()) << d.status().ToString();
  Manifest one = *m;
  one.candidates[0].seed_tables.clear();
  one.candidates[0].table = base / "fp_rate_damping.csv";
  auto d2 = LoadDataset(one, *ex);  // Seed 2's fingerprint, read as a seed-1 table.
  ASSERT_TRUE(d2.ok());
  one.candidates[0].table = base / "fp_liquid_bridge.csv";
  auto d1only = LoadDataset(one, *ex);
  ASSERT_TRUE(d1only.ok());
  const Candidate& c = d->candidates[0];
  EXPECT_EQ(c.fingerprint_seeds, 2);
  for (int k = 0; k < d->num_conditions(); ++k) {
    const double diff1 = d1only->candidates[0].simulated[0][k] - d->baseline[0][k];
    const double diff2 = d2->candidates[0].simulated[0][k] - d->baseline_seeds[0][0][k];
    EXPECT_NEAR(c.simulated[0][k] - d->baseline[0][k], 0.5 * (diff1 + diff2), 1e-9) << k;
  }
  // The scatter of one paired difference: with two, var = (d1 − d2)²/2 per cell, pooled.
  double ss = 0.0;
  int n = 0;
  for (int o = 0; o < d->num_outputs(); ++o)
    for (int k = 0; k < d->num_conditions(); ++k) {
      const double e1 = d1only->candidates[0].simulated[o][k] - d->baseline[o][k];
      const double e2 = d2->candidates[0].simulated[o][k] - d->baseline_seeds[0][o][k];
      if (!std::isfinite(e1) || !std::isfinite(e2)) continue;
      ss += 0.5 * (e1 - e2) * (e1 - e2) / (d->baseline[o][k] * d->baseline[o][k]);
      ++n;
    }
  ASSERT_GT(n, 0);
  EXPECT_NEAR(c.paired_noise_cv, std::sqrt(ss / n), 1e-12);
  // More seed tables than baseline seeds to pair with: an error naming the key.
  auto bad =
      ParseManifest(fmt::format(R"({{"factors": ["s"], "outputs": ["d"], "baseline_seeds": [],
  "candidates": [{{"name": "x", "parameter": "m", "reference_value": 1, "table": "a.csv",
                  "seed_tables": ["b.csv"]}}]}})"),
                    dir / "bad.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("seed_tables"), std::string::npos)
      << bad.status().ToString();
}

// size on the sample manifest: at the pilot's own 2 seeds the detectable sizes are analyze
// --average-seeds' (candidates.csv), and the files are written; a bad target is a usage error.
TEST(DiagnoseCommandsTest, SizeAtThePilotsPlanIsTheAveragedAnalysis) {
  SetVerbosity(Verbosity::kQuiet);
  ScratchDir dir;
  SizeFlags f;
  f.manifest = kManifest.string();
  f.out_dir = (dir / "size").string();
  f.target_change_percent = 5.0;
  f.seeds = "0,2,8";
  f.fingerprint_seeds = "1";
  f.seconds_per_condition = 60.0;
  f.write_plan = true;
  std::ostringstream out;
  SOILBIN_ASSERT_OK(RunSize(f, nullptr, out));
  EXPECT_NE(out.str().find("Smallest plan meeting the target"), std::string::npos) << out.str();
  EXPECT_TRUE(fs::exists(dir / "size" / "sizing.md"));
  EXPECT_TRUE(fs::exists(dir / "size" / "plan" / "runs.csv"));
  auto sizing = io::ReadCsvFile(dir / "size" / "sizing.csv");
  ASSERT_TRUE(sizing.ok()) << sizing.status().ToString();
  AnalyzeFlags a;
  a.manifest = kManifest.string();
  a.out_dir = (dir / "d").string();
  a.no_report = true;
  a.no_loo = true;
  a.average_seeds = true;
  std::ostringstream verdict;
  SOILBIN_ASSERT_OK(RunAnalyze(a, nullptr, verdict));
  auto cands = io::ReadCsvFile(dir / "d" / "candidates.csv");
  ASSERT_TRUE(cands.ok());
  const std::size_t det = *cands->ColumnIndex("detectable_theta");
  int compared = 0;
  for (std::size_t r = 0; r < sizing->num_rows(); ++r) {
    if (sizing->cell(r, 2) != "2") continue;  // S = 2: the pilot's own.
    for (std::size_t c = 0; c < cands->num_rows(); ++c)
      if (cands->cell(c, 0) == sizing->cell(r, 0)) {
        EXPECT_NEAR(*ParseDouble(sizing->cell(r, 5)), *ParseDouble(cands->cell(c, det)), 1e-12)
            << sizing->cell(r, 0);
        ++compared;
      }
    // CPU time = runs × 60 s.
    EXPECT_DOUBLE_EQ(*ParseDouble(sizing->cell(r, sizing->num_columns() - 1)),
                     60.0 * *ParseDouble(sizing->cell(r, sizing->num_columns() - 2)));
  }
  EXPECT_EQ(compared, 5);  // Four candidates and the draft's shift.
  for (const char* bad : {"", "both", "negative", "output", "list"}) {
    SizeFlags b = f;
    b.write_plan = false;
    b.out_dir = (dir / "bad").string();
    const std::string w = bad;
    if (w.empty()) b.target_change_percent = 0.0;
    if (w == "both") b.target_theta = 1.0;
    if (w == "negative") b.target_change_percent = -5.0;
    if (w == "output") b.target_output = "vertical_N";
    if (w == "list") b.seeds = "1,two";
    EXPECT_EQ(RunSize(b, nullptr, out).code(), StatusCode::kInvalidArgument) << w;
  }
  EXPECT_FALSE(fs::exists(dir / "bad"));
  SetVerbosity(Verbosity::kNormal);
}

}  // namespace
}  // namespace soilbin::diagnose
