#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "soil_models.h"
#include "soilbin/calibration_tests/repose.h"
#include "test_util.h"

namespace soilbin::calibration_tests {
namespace {

using testing::SoilKnobs;
using testing::SoilModel;

// 4 mm spheres, a 40 mm x 40 mm tube (about 900 particles) lifted at 0.1 m/s.
ReposeOptions ReposeTestOptions() {
  ReposeOptions o = ReposeOptions::Reduced();
  o.bed.particle_diameter = 0.004;
  o.bed.container_diameter = 0.04;
  o.bed.bed_height = 0.04;
  o.lift_speed = 0.1;
  o.max_time = 1.0;
  return o;
}

// Without EEPA and with G = 1 MPa the stable step is 2.6x that of the Table 4 soil; the pile's
// angle is set by sliding and rolling friction, which the tests vary.
SoilKnobs ReposeTestSoil() {
  SoilKnobs k;
  k.shear_modulus = 1e6;
  k.eepa = false;
  return k;
}

// A synthetic pile of spheres of diameter d on a grid of d/2: a flat top out to r_core (0: a
// cone) on a flank of slope_deg down to the toe at r_toe.
std::vector<dem::ParticleSpec> SyntheticPile(double d, double slope_deg, double r_core,
                                             double r_toe) {
  const double tan_slope = std::tan(slope_deg * std::numbers::pi / 180);
  std::vector<dem::ParticleSpec> pile;
  for (double x = -r_toe; x <= r_toe; x += d / 2) {
    for (double y = -r_toe; y <= r_toe; y += d / 2) {
      const double top = (r_toe - std::max(r_core, std::hypot(x, y))) * tan_slope;
      if (top <= 0) continue;
      dem::ParticleSpec p;
      p.radius = d / 2;
      p.position = {x, y, top - d / 2};
      pile.push_back(p);
    }
  }
  return pile;
}

// A synthetic cone of spheres of slope 30 degrees: the fit returns it.
TEST(LabReposeTest, SurfaceFitRecoversTheSlopeOfASyntheticCone) {
  const double d = 0.004, slope_deg = 30;
  const std::vector<dem::ParticleSpec> pile = SyntheticPile(d, slope_deg, 0.0, 0.08);
  ReposeOptions o;
  o.toe_height = 1.0;
  const ReposeSummary s = FitPileSurface(pile, d, o);
  EXPECT_EQ(s.method, "sector_fit");
  EXPECT_NEAR(s.repose_deg, slope_deg, 1.0);
  EXPECT_NEAR(s.pooled_deg, slope_deg, 1.0);
  EXPECT_LT(s.repose_se_deg, 1.0);
  EXPECT_EQ(s.sector_deg.size(), 8u);
}

// A cohesive pile's standing core: a flat plateau out to 40 mm on a 30 degree flank to a 100 mm
// toe. The radius window (20-80 % of R_p) fits part of the plateau and reads too low; the height
// window (the flank between 20 and 80 % of the plateau's height) returns the flank, on bins of d
// and of d/2.
TEST(LabReposeTest, HeightWindowFitsTheFlankOfAPileWithAPlateau) {
  const double d = 0.004, slope_deg = 30, r_core = 0.04, r_toe = 0.10;
  const std::vector<dem::ParticleSpec> pile = SyntheticPile(d, slope_deg, r_core, r_toe);
  ReposeOptions o;
  o.toe_height = 1.0;
  const ReposeSummary by_radius = FitPileSurface(pile, d, o);
  EXPECT_LT(by_radius.repose_deg, slope_deg - 5);
  o.fit_window = FitWindow::kHeight;
  for (double w : {1.0, 0.5}) {
    o.bin_width = w;
    const ReposeSummary s = FitPileSurface(pile, d, o);
    EXPECT_EQ(s.method, "sector_fit");
    EXPECT_NEAR(s.repose_deg, slope_deg, 1.0) << "bin width " << w;
    EXPECT_NEAR(s.pooled_deg, slope_deg, 1.0) << "bin width " << w;
    EXPECT_GT(s.fit_radius_from, r_core);
    EXPECT_LT(s.fit_radius_to, r_toe);
  }
  EXPECT_EQ(FitWindowFromString("height").value(), FitWindow::kHeight);
  EXPECT_EQ(ToString(FitWindow::kRadius), "radius");
  EXPECT_FALSE(FitWindowFromString("area").ok());
}

TEST(LabReposeTest, FrictionlessBedSpreadsFlatAndAFrictionalOneStandsInPhysicalBounds) {
  SoilKnobs slick = ReposeTestSoil();
  slick.friction = 0;
  slick.rolling_friction = 0;
  slick.eepa = false;
  auto flat = RunAngleOfRepose(SoilModel(slick), ReposeTestOptions());
  ASSERT_TRUE(flat.ok()) << flat.status().ToString();
  std::printf("frictionless: %s\n", flat->ToString().c_str());
  EXPECT_LT(flat->repose_deg, 8.0);
  SoilKnobs rough = ReposeTestSoil();
  rough.friction = 0.5;
  rough.rolling_friction = 0.4;
  auto pile = RunAngleOfRepose(SoilModel(rough), ReposeTestOptions());
  ASSERT_TRUE(pile.ok()) << pile.status().ToString();
  std::printf("frictional: %s\n", pile->ToString().c_str());
  EXPECT_EQ(pile->method, "sector_fit");
  EXPECT_GT(pile->repose_deg, 15.0);
  EXPECT_LT(pile->repose_deg, 60.0);
}

TEST(LabReposeTest, AngleIncreasesWithRollingFriction) {
  SoilKnobs low = ReposeTestSoil(), high = ReposeTestSoil();
  low.rolling_friction = 0.02;
  high.rolling_friction = 0.5;
  auto a = RunAngleOfRepose(SoilModel(low), ReposeTestOptions());
  auto b = RunAngleOfRepose(SoilModel(high), ReposeTestOptions());
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  ASSERT_TRUE(b.ok()) << b.status().ToString();
  std::printf("mu_r 0.02: %.2f, 0.5: %.2f\n", a->repose_deg, b->repose_deg);
  EXPECT_GT(b->repose_deg, a->repose_deg + 2 * std::hypot(a->repose_se_deg, b->repose_se_deg));
}

TEST(LabReposeTest, AngleIncreasesWithSlidingFrictionAndIsDeterministic) {
  SoilKnobs low = ReposeTestSoil(), high = ReposeTestSoil();
  low.friction = 0.1;
  high.friction = 0.6;
  auto a = RunAngleOfRepose(SoilModel(low), ReposeTestOptions());
  auto b = RunAngleOfRepose(SoilModel(high), ReposeTestOptions());
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  ASSERT_TRUE(b.ok()) << b.status().ToString();
  std::printf("mu 0.1: %.2f, 0.6: %.2f\n", a->repose_deg, b->repose_deg);
  EXPECT_GT(b->repose_deg, a->repose_deg + 2 * std::hypot(a->repose_se_deg, b->repose_se_deg));
  auto again = RunAngleOfRepose(SoilModel(low), ReposeTestOptions());
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->repose_deg, a->repose_deg);
  EXPECT_EQ(again->mean_height, a->mean_height);
}

}  // namespace
}  // namespace soilbin::calibration_tests
