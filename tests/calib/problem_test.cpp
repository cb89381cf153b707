// The calibration file, and the mapping of parameters onto the DEM soil model: applying values to
// a dem::Scenario and writing them into the scenario YAML must agree, and the written file must
// load as a scenario.
#include "soilbin/calib/problem.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "soilbin/calib/calibration_file.h"
#include "soilbin/core/file_util.h"
#include "soilbin/dem_scenario/scenario_file.h"
#include "test_util.h"

namespace soilbin::calib {
namespace {

constexpr char kProblemSoilModel[] = R"(name: soil_model_test
seed: 3
duration: 0.001
rayleigh_fraction: 0.2
damping: edem
domain: {min: [-0.01, -0.01, -0.01], max: [0.05, 0.05, 0.05]}
materials:
  - {name: soil, density: 2177, shear_modulus: 1.0e8, poisson_ratio: 0.32}
  - {name: steel, density: 7800, shear_modulus: 1.0e6, poisson_ratio: 0.30}
pairs:
  - materials: [soil, soil]
    restitution: 0.01
    friction: 0.5
    rolling_friction: 0.5
    effects:
      - name: eepa
        parameters: {constant_pull_off_force: -0.005, surface_energy: 0.43,
                     contact_plasticity_ratio: 0.926}
  - {materials: [soil, steel], restitution: 0.01, friction: 0.31, rolling_friction: 0.13}
  - {materials: [steel, steel], restitution: 0.5, friction: 0.3}
particles:
  - lattice: {min: [0, 0, 0], max: [0.02, 0.02, 0.02], count: 8, material: soil,
              diameter: {distribution: fixed, value: 0.003}}
)";

std::vector<Parameter> ArticleParameters() {
  auto pair = [](MappingKind k) {
    ParameterMapping m;
    m.kind = k;
    m.pair_a = "soil";
    m.pair_b = "soil";
    return m;
  };
  ParameterMapping g;
  g.kind = MappingKind::kMaterialShearModulus;
  g.material = "soil";
  ParameterMapping f0 = pair(MappingKind::kPairEffect);
  f0.effect = "eepa";
  f0.effect_name = "constant_pull_off_force";
  f0.scale = -1.0;
  ParameterMapping de = pair(MappingKind::kPairEffect);
  de.effect = "eepa";
  de.effect_name = "surface_energy";
  return {{"shear_modulus", "Pa", 1e6, 1e7, false, 0, g},
          {"static_friction", "-", 0.1, 0.6, false, 0, pair(MappingKind::kPairFriction)},
          {"rolling_friction", "-", 0.01, 0.6, false, 0, pair(MappingKind::kPairRollingFriction)},
          {"pull_off_force", "N", 0.0, 0.01, false, 0, f0},
          {"surface_energy", "J/m2", 0.0, 1.0, false, 0, de}};
}

double EffectParam(const dem::Scenario& s, const std::string& name) {
  for (const auto& p : s.pairs)
    if (p.a == "soil" && p.b == "soil")
      for (const auto& e : p.properties.effects)
        for (const auto& [k, v] : e.given)
          if (k == name) return v;
  return NAN;
}

TEST(CalibProblem, ApplyAndWriteAgreeAndTheWrittenFileLoads) {
  testing::ScratchDir dir;
  const auto base = dir / "soil_model.yaml";
  SOILBIN_ASSERT_OK(WriteFileAtomically(base, kProblemSoilModel));
  auto scenario = dem::LoadScenarioFile(base);
  ASSERT_TRUE(scenario.ok()) << scenario.status().ToString();
  const std::vector<Parameter> params = ArticleParameters();
  const std::vector<double> values = {5.63e6, 0.21, 0.41, 0.005, 0.43};  // The article's Table 4.
  dem::Scenario applied = *scenario;
  SOILBIN_ASSERT_OK(ApplyParameters(params, values, &applied));
  EXPECT_DOUBLE_EQ(applied.materials[0].shear_modulus, 5.63e6);
  EXPECT_DOUBLE_EQ(applied.pairs[0].properties.friction, 0.21);
  EXPECT_DOUBLE_EQ(applied.pairs[0].properties.rolling_friction, 0.41);
  EXPECT_DOUBLE_EQ(EffectParam(applied, "constant_pull_off_force"), -0.005);
  EXPECT_DOUBLE_EQ(EffectParam(applied, "surface_energy"), 0.43);
  // Untouched: the steel pair and the other EEPA parameters.
  EXPECT_DOUBLE_EQ(applied.pairs[1].properties.friction, 0.31);
  EXPECT_DOUBLE_EQ(EffectParam(applied, "contact_plasticity_ratio"), 0.926);

  auto yaml = WriteParametersIntoScenarioYaml(base, params, values, "calibrated\nby a test");
  ASSERT_TRUE(yaml.ok()) << yaml.status().ToString();
  EXPECT_EQ(yaml->rfind("# calibrated\n# by a test\n", 0), 0u);
  auto reloaded = dem::ParseScenarioYaml(*yaml, dir / "calibrated.yaml");
  ASSERT_TRUE(reloaded.ok()) << reloaded.status().ToString();
  EXPECT_EQ(reloaded->CanonicalText(), [&] {
    dem::Scenario a = applied;
    a.source = reloaded->source;
    return a.CanonicalText();
  }());
}

TEST(CalibProblem, MissingEffectOrPairIsNamed) {
  testing::ScratchDir dir;
  const auto base = dir / "soil_model.yaml";
  SOILBIN_ASSERT_OK(WriteFileAtomically(base, kProblemSoilModel));
  auto scenario = dem::LoadScenarioFile(base);
  ASSERT_TRUE(scenario.ok());
  std::vector<Parameter> params = ArticleParameters();
  params[3].mapping.effect = "linear_cohesion";
  dem::Scenario s = *scenario;
  const Status st = ApplyParameters(params, {5e6, 0.3, 0.3, 0.005, 0.4}, &s);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.message().find("pull_off_force"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("linear_cohesion"), std::string::npos) << st.message();
}

TEST(CalibProblem, RelativeErrorsFollowEq2) {
  CalibrationProblem p;
  p.parameters = {{"a", "-", 0, 1, false, 0, {}}};
  p.targets = {{"repose_deg", "deg", "", 34.4, 0.5}, {"energy_J", "J", "", 5.2, 0.0}};
  p.tolerance = 0.05;
  const auto re = p.RelativeErrorsPct({34.3, 5.9});
  EXPECT_NEAR(re[0], (34.3 - 34.4) / 34.4 * 100, 1e-12);
  EXPECT_NEAR(re[1], (5.9 - 5.2) / 5.2 * 100, 1e-12);  // 13.5 %, not the article's 11.9 %.
  const auto r = p.ScaledResiduals({34.3, 5.9});
  EXPECT_NEAR(r[0], -0.1 / 0.5, 1e-12);          // By the sd.
  EXPECT_NEAR(r[1], 0.7 / (0.05 * 5.2), 1e-12);  // By the tolerance.
}

TEST(CalibFile, SampleCalibrationFileLoads) {
  auto c = LoadCalibrationFile(testing::SampleDataPath("calibration/calibration_article.yaml"));
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  EXPECT_EQ(c->problem.parameters.size(), 5u);
  EXPECT_EQ(c->problem.targets.size(), 3u);
  EXPECT_DOUBLE_EQ(c->problem.targets[0].measured, 34.4);
  EXPECT_EQ(c->problem.parameters[3].mapping.kind, MappingKind::kPairEffect);
  EXPECT_DOUBLE_EQ(c->problem.parameters[3].mapping.scale, -1.0);
  ASSERT_TRUE(c->design.design.has_value());
  auto d = stats::GenerateDesign(*c->design.design);
  ASSERT_TRUE(d.ok()) << d.status().ToString();
  EXPECT_EQ(d->num_runs(), 28);
}

TEST(CalibFile, ErrorsNameTheFileAndTheKey) {
  const std::string bad = R"(name: x
parameters:
  - {name: a, low: 0, high: 1, maps_to: {kind: pair_friction, pair: [soil, soil]}}
targets:
  - {name: t, measured: 3, sdd: 1}
)";
  auto c = ParseCalibrationYaml(bad, "bad.yaml");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.status().message().find("bad.yaml"), std::string::npos) << c.status().message();
  EXPECT_NE(c.status().message().find("sdd"), std::string::npos) << c.status().message();
  const std::string zero = R"(name: x
parameters: [{name: a, low: 0, high: 1}]
targets: [{name: t, measured: 0}]
)";
  auto z = ParseCalibrationYaml(zero, "zero.yaml");
  ASSERT_FALSE(z.ok());
  EXPECT_NE(z.status().message().find("non-zero"), std::string::npos) << z.status().message();
}

}  // namespace
}  // namespace soilbin::calib
