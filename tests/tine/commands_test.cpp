// soilbin-tine's commands as library calls: the flags' units (kPa, mm, kg/m³) become SI, the
// conditions grid is speeds outer, predict's draft is the sum of its terms and scales with the
// unit weight where nothing else acts, and strength's compression stress is E / (travel · A).
#include "soilbin/tine/commands.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "test_util.h"

namespace soilbin::tine {
namespace {

using testing::ScratchDir;

// "key value" lines into a map (the numeric ones).
std::map<std::string, double> ParseLines(const std::string& text) {
  std::map<std::string, double> m;
  std::istringstream in(text);
  std::string key, value;
  while (in >> key >> value) {
    try {
      m[key] = std::stod(value);
    } catch (...) {
    }
  }
  return m;
}

TEST(TineCommandsTest, SetupIsInSiUnits) {
  ModelFlags f;
  f.cohesion_kpa = 5;
  f.adhesion_kpa = 2;
  f.surcharge_kpa = 1.5;
  f.width_mm = 40;
  f.model = "godwin-spoor";
  auto s = ToSetup(f);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_DOUBLE_EQ(s->soil.unit_weight, 1340.0 * 9.81);
  EXPECT_DOUBLE_EQ(s->soil.cohesion, 5000.0);
  EXPECT_DOUBLE_EQ(s->soil.adhesion, 2000.0);
  EXPECT_DOUBLE_EQ(s->soil.surcharge, 1500.0);
  EXPECT_DOUBLE_EQ(s->tool.width, 0.040);
  EXPECT_EQ(s->options.model, FailureModel::kGodwinSpoor);
  f.rake_deg = 120;
  EXPECT_EQ(ToSetup(f).status().code(), StatusCode::kInvalidArgument);
  f.rake_deg = 45;
  f.model = "hettiaratchi";
  EXPECT_EQ(ToSetup(f).status().code(), StatusCode::kInvalidArgument);
}

TEST(TineCommandsTest, GridIsSpeedsOuterAndRefusesMixedOrNegativeInput) {
  ConditionFlags f;
  f.speeds = "350,450";
  f.depths = "100,150,200";
  auto c = ToConditions(f);
  ASSERT_TRUE(c.ok()) << c.status().ToString();
  ASSERT_EQ(c->size(), 6u);
  EXPECT_EQ((*c)[0].speed_mm_s, 350);
  EXPECT_EQ((*c)[2].depth_mm, 200);
  EXPECT_EQ((*c)[3].speed_mm_s, 450);
  EXPECT_EQ((*c)[3].depth_mm, 100);
  f.depths = "100,-5";
  EXPECT_EQ(ToConditions(f).status().code(), StatusCode::kInvalidArgument);
  f.depths = "100,x";
  EXPECT_EQ(ToConditions(f).status().code(), StatusCode::kInvalidArgument);
  f.depths = "";
  EXPECT_EQ(ToConditions(f).status().code(), StatusCode::kInvalidArgument);
  f.depths = "100";
  f.conditions = "c.csv";
  EXPECT_EQ(ToConditions(f).status().code(), StatusCode::kInvalidArgument);
}

TEST(TineCommandsTest, PredictDraftIsTheSumOfItsTermsAndScalesWithUnitWeight) {
  PredictFlags f;
  f.model.cohesion_kpa = 3;
  f.model.adhesion_kpa = 1;
  f.model.surcharge_kpa = 0.5;
  std::ostringstream out;
  SOILBIN_ASSERT_OK(RunPredict(f, out));
  auto m = ParseLines(out.str());
  const double terms = m["draft_weight_N"] + m["draft_cohesion_N"] + m["draft_surcharge_N"] +
                       m["draft_adhesion_N"] + m["draft_inertia_N"] + m["draft_lateral_N"];
  EXPECT_NEAR(m["draft_N"], terms, 0.006);  // Six terms printed to 3 decimals.
  EXPECT_EQ(m["speed_mm_s"], 400);
  EXPECT_EQ(m["depth_mm"], 150);
  EXPECT_GT(m["draft_cohesion_N"], 0);

  // Without cohesion, adhesion, surcharge and inertia every force is γ times a geometric factor:
  // doubling the density doubles the draft, and leaves the rupture's shape.
  PredictFlags g;
  g.model.inertia_factor = 0;
  std::ostringstream a, b;
  SOILBIN_ASSERT_OK(RunPredict(g, a));
  g.model.bulk_density *= 2;
  SOILBIN_ASSERT_OK(RunPredict(g, b));
  auto ma = ParseLines(a.str()), mb = ParseLines(b.str());
  EXPECT_NEAR(mb["draft_N"], 2 * ma["draft_N"], 0.002);
  EXPECT_NEAR(mb["vertical_N"], 2 * ma["vertical_N"], 0.002);
  EXPECT_EQ(mb["rupture_mm2"], ma["rupture_mm2"]);
}

TEST(TineCommandsTest, StrengthBoundsAndCompressionStress) {
  StrengthFlags f;
  std::ostringstream none;
  EXPECT_EQ(RunStrength(f, none).code(), StatusCode::kInvalidArgument);
  f.energy_j = 5.2;  // Over 10 mm with the 21 mm plunger.
  f.repose_deg = 38;
  std::ostringstream out;
  SOILBIN_ASSERT_OK(RunStrength(f, out));
  const double stress_kpa = 5.2 / 0.010 / (std::numbers::pi * 0.0105 * 0.0105) / 1000;
  char expected[64];
  std::snprintf(expected, sizeof expected, "mean stress %.1f kPa", stress_kpa);
  EXPECT_NE(out.str().find(expected), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("phi >= ~38 deg"), std::string::npos) << out.str();
}

TEST(TineCommandsTest, StrengthUsesTheDirectShearFitsFrictionAngle) {
  ScratchDir dir;
  // τ = 20 kPa + σ tan 34°.
  std::ofstream(dir / "shear.csv")
      << "normal_stress_kPa,shear_stress_kPa\n"
      << "10," << 20 + 10 * std::tan(34 * std::numbers::pi / 180) << "\n40,"
      << 20 + 40 * std::tan(34 * std::numbers::pi / 180) << "\n70,"
      << 20 + 70 * std::tan(34 * std::numbers::pi / 180) << "\n";
  StrengthFlags f;
  f.direct_shear = (dir / "shear.csv").string();
  f.friction_deg = 20;  // Replaced by the fit's.
  f.cone_index_kpa = 845.3;
  std::ostringstream out;
  SOILBIN_ASSERT_OK(RunStrength(f, out));
  EXPECT_NE(out.str().find("c = 20.00 kPa"), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("(phi = 34.00 deg)"), std::string::npos) << out.str();
}

TEST(TineCommandsTest, FingerprintsTakeTheGivenReferences) {
  ScratchDir dir;
  FingerprintsFlags f;
  f.conditions.speeds = "350,450";
  f.conditions.depths = "100,200";
  f.out_dir = (dir / "fp").string();
  f.candidates = "cohesion,lateral_failure";
  f.reference_cohesion_kpa = 0.5;
  f.reference_lateral = 0.25;
  SOILBIN_ASSERT_OK(RunFingerprints(f));
  std::ifstream in(dir / "fp" / "manifest.json");
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j["candidates"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["candidates"][0]["reference_value"].get<double>(), 500.0);
  EXPECT_DOUBLE_EQ(j["candidates"][1]["reference_value"].get<double>(), 0.25);
  EXPECT_TRUE(std::filesystem::exists(dir / "fp" / "fp_cohesion.csv"));
  f.candidates = "friction";
  EXPECT_FALSE(RunFingerprints(f).ok());
}

}  // namespace
}  // namespace soilbin::tine
