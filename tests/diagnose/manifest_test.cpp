// The manifest and the tables it names: the sample walkthrough loads, errors name the key.
#include "soilbin/diagnose/manifest.h"

#include <gtest/gtest.h>

#include "soilbin/diagnose/diagnosis.h"
#include "soilbin/diagnose/plan.h"
#include "test_util.h"

namespace soilbin::diagnose {
namespace {

TEST(DiagnoseManifest, SampleWalkthroughLoadsAndJoins) {
  auto m = ReadManifest(soilbin::testing::SampleDataPath("diagnose/manifest.json"));
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  ASSERT_EQ(m.value().candidates.size(), 4u);
  auto exp = io::ReadCsvFile(m.value().experiment);
  ASSERT_TRUE(exp.ok()) << exp.status().ToString();
  auto d = LoadDataset(m.value(), exp.value());
  ASSERT_TRUE(d.ok()) << d.status().ToString();
  EXPECT_EQ(d.value().num_conditions(), 12);
  EXPECT_EQ(d.value().baseline_seeds.size(), 2u);
  // Without pooling and without the DEM scatter, the draft χ² is soilbin-validate's:
  // 17.3 over 12 conditions (docs/metrics.md).
  DiagnosisOptions o;
  o.uncertainty.pool_cv = false;
  o.uncertainty.include_dem_scatter = false;
  auto dx = Diagnose(d.value(), o);
  ASSERT_TRUE(dx.ok()) << dx.status().ToString();
  double chi2 = 0.0;
  for (const auto& c : dx.value().cells)
    if (c.output == 0) chi2 += c.z * c.z;
  EXPECT_NEAR(chi2, 17.3, 0.05);
}

TEST(DiagnoseManifest, ErrorsNameTheKey) {
  auto bad = ParseManifest(R"({"factors": ["x"], "outputs": ["y"], "candidates": [{"name": "a"}]})",
                           "m.json");
  ASSERT_FALSE(bad.ok());
  // The one configuration loader: file, line and column, the key path, what was expected.
  EXPECT_NE(
      bad.status().message().find("m.json:1:53: candidates[0]: missing required key 'parameter'"),
      std::string::npos)
      << bad.status().message();
  auto unknown = ParseManifest(R"({"factors": ["x"], "outputs": ["y"], "seeds": []})", "m.json");
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.status().message().find("m.json:1:38: seeds: unknown key 'seeds'"),
            std::string::npos)
      << unknown.status().message();
  auto same = ParseManifest(
      R"({"factors": ["x"], "outputs": ["y"], "candidates": [{"name": "a", "parameter": "p",
          "baseline_value": 1, "reference_value": 1}]})",
      "m.json");
  ASSERT_FALSE(same.ok());
  EXPECT_NE(same.status().message().find("must differ"), std::string::npos);
}

// The outside-the-list check's inputs: a candidate's catalogue range and the effects not offered.
TEST(DiagnoseManifest, ValueRangeAndNotOfferedAreRead) {
  auto m = ParseManifest(
      R"({"factors": ["x"], "outputs": ["y"], "candidates": [{"name": "a", "parameter": "p",
          "reference_value": 1, "value_range": [0, 2]}],
          "not_offered": [{"effect": "linear_cohesion", "pair": "particle-particle"},
                          {"effect": "eepa"}]})",
      "m.json");
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  EXPECT_EQ(m.value().candidates[0].candidate.value_min, 0.0);
  EXPECT_EQ(m.value().candidates[0].candidate.value_max, 2.0);
  ASSERT_EQ(m.value().not_offered.size(), 2u);
  EXPECT_EQ(m.value().not_offered[0].pair, "particle-particle");
  EXPECT_EQ(m.value().not_offered[1].effect, "eepa");
  EXPECT_TRUE(m.value().not_offered[1].pair.empty());
  auto bad = ParseManifest(
      R"({"factors": ["x"], "outputs": ["y"], "candidates": [{"name": "a", "parameter": "p",
          "reference_value": 1, "value_range": [2, 0]}]})",
      "m.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("value_range"), std::string::npos)
      << bad.status().message();
}

TEST(DiagnosePlan, BudgetAndScreeningConditions) {
  const RunBudget full = ComputeRunBudget(15, 2, 4);
  EXPECT_EQ(full.total, 15 + 30 + 60 + 15);
  EXPECT_EQ(full.correction_runs, 15);
  // Screening on 5 conditions, 2 leading candidates completed: 4·5 + 2·10 fingerprint runs.
  const RunBudget screen = ComputeRunBudget(15, 2, 4, 5, 2);
  EXPECT_EQ(screen.fingerprint_runs, 40);
  EXPECT_EQ(screen.total, 15 + 30 + 40 + 15);
  // A 3 × 5 grid: four corners and the centre.
  std::vector<Condition> conds;
  for (double v : {350.0, 400.0, 450.0})
    for (double z : {100.0, 150.0, 175.0, 200.0, 250.0}) {
      Condition c;
      c.factor_numbers = {v, z};
      c.factor_values = {std::to_string(v), std::to_string(z)};
      conds.push_back(c);
    }
  const std::vector<int> picked = ScreeningConditions(conds);
  ASSERT_EQ(picked.size(), 5u);
  EXPECT_EQ(picked, (std::vector<int>{0, 4, 7, 10, 14}));  // 7 = (400, 175): the centre.
  PlannedRun r;
  r.table = "t.csv";
  r.conditions = "c.csv";
  r.seed = 3;
  r.override_file = "o.json";
  r.name = "fp_a";
  EXPECT_EQ(
      ExpandTemplate("run {name} --seed {seed} -c {conditions} -e {override} > {table} {x}", r),
      "run fp_a --seed 3 -c c.csv -e o.json > t.csv {x}");
}

}  // namespace
}  // namespace soilbin::diagnose
