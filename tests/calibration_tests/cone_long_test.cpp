#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "soil_models.h"
#include "soilbin/calibration_tests/cone.h"
#include "test_util.h"

namespace soilbin::calibration_tests {
namespace {

using testing::MeanOver;
using testing::SoilKnobs;
using testing::SoilModel;

// The test size: 5 mm spheres in a 44 mm x 45 mm column (about 600 particles). The cone is the
// ASABE base (323 mm2) with a 60 degree apex so that it is 17.6 mm long instead of 37.8 mm and
// its tip stays 2 particle diameters above the floor at 15 mm base depth.
ConeOptions ConeTestOptions() {
  ConeOptions o = ConeOptions::Reduced();
  o.bed.container_diameter = 0.044;
  o.bed.bed_height = 0.045;
  o.apex_angle_deg = 60;
  o.max_depth = 0.015;
  o.shaft_length = 0.03;
  o.report_depths = {0.005, 0.012};
  o.speed_up = 40;
  return o;
}

// EEPA with a contact plasticity ratio of 0.7 instead of 0.926: the unloading branch is 3.3x
// instead of 13.5x stiffer than loading, so the stable step is 2x longer (bed.h
// StiffnessStepFactor); the physics checked here does not depend on it.
SoilKnobs ConeTestSoil() {
  SoilKnobs k;
  k.shear_modulus = 2e6;
  k.plasticity = 0.7;
  return k;
}

TEST(LabConeTest, ConeIndexRisesWithDepthInASettledBed) {
  auto r = RunConePenetrometer(SoilModel(ConeTestSoil()), ConeTestOptions());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const ConeSummary& s = *r;
  std::printf("%s\n", s.ToString().c_str());
  ASSERT_GT(s.depth.size(), 30u);
  // Nothing touches the cone before its tip reaches the bed.
  EXPECT_LT(std::abs(MeanOver(s.tip_depth, s.force, -1.0, -0.003)), 1e-6);
  // In a frictional bed under gravity the confining stress and hence the penetration
  // resistance grow with depth.
  const double shallow = MeanOver(s.depth, s.cone_index_kpa, -0.004, 0.002);
  const double deep = MeanOver(s.depth, s.cone_index_kpa, 0.010, 0.015);
  EXPECT_GT(shallow, 0);
  EXPECT_GT(deep, 1.3 * shallow);
  EXPECT_GE(s.max_cone_index_kpa, deep);
  EXPECT_LE(s.max_cone_index_kpa,
            *std::max_element(s.cone_index_kpa.begin(), s.cone_index_kpa.end()));
  ASSERT_EQ(s.cone_index_at_kpa.size(), 2u);
  EXPECT_TRUE(std::isfinite(s.cone_index_at_kpa[1]));
  // CI = F / A: check against the force column.
  for (std::size_t i = 0; i < s.force.size(); ++i)
    ASSERT_NEAR(s.cone_index_kpa[i], s.force[i] / 323e-6 / 1000.0, 1e-9);
}

TEST(LabConeTest, ConeIndexRisesWithShearModulusAndRunsAreDeterministic) {
  SoilKnobs soft = ConeTestSoil(), stiff = ConeTestSoil();
  soft.shear_modulus = 1e6;
  stiff.shear_modulus = 8e6;
  auto a = RunConePenetrometer(SoilModel(soft), ConeTestOptions());
  auto b = RunConePenetrometer(SoilModel(stiff), ConeTestOptions());
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  ASSERT_TRUE(b.ok()) << b.status().ToString();
  EXPECT_GT(b->max_cone_index_kpa, a->max_cone_index_kpa);
  auto again = RunConePenetrometer(SoilModel(soft), ConeTestOptions());
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->max_cone_index_kpa, a->max_cone_index_kpa);
  EXPECT_EQ(again->cone_index_kpa, a->cone_index_kpa);
}

TEST(LabConeTest, ATipBelowTheBedIsRefused) {
  ConeOptions o = ConeTestOptions();
  o.max_depth = 0.04;
  auto r = RunConePenetrometer(SoilModel(), o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("bed_height"), std::string::npos) << r.status().ToString();
}

}  // namespace
}  // namespace soilbin::calibration_tests
