// tool_adhesion: the effect is inert on particle-particle pairs when geometry_only = 1; the energy
// of a press-and-pull cycle is the loop of its force (the lift-off of a resting particle is in
// effect_tool_adhesion_long_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "effect_test_util.h"
#include "test_util.h"

namespace soilbin::dem {
namespace {

using soilbin::testing::ExpectClose;
using testing::EffectProbe;
using testing::kR;

TEST(DemToolAdhesionTest, ForceFollowsTheLargestContactArea) {
  const double sigma = 1e5;
  EffectProbe wall("tool_adhesion", {{"adhesion_stress", sigma}}, kR, 0.0);
  const double c = sigma * std::numbers::pi * kR;  // sigma pi R* (R* = r on a wall).
  ExpectClose(wall.At(2e-6).fn_extra, -c * 2e-6, 0, 1e-12, "loading: -sigma pi R* delta");
  ExpectClose(wall.At(4e-6).fn_extra, -c * 4e-6, 0, 1e-12, "loading");
  ExpectClose(wall.At(1e-6).fn_extra, -c * 4e-6, 0, 1e-12, "unloading keeps the largest patch");
  EXPECT_EQ(wall.At(-1e-7).fn_extra, 0.0) << "no force once separated";
  ExpectClose(wall.At(1e-6).fn_extra, -c * 1e-6, 0, 1e-12, "a new contact starts afresh");
  // geometry_only (default 1): nothing on a particle-particle contact; 0: it acts there too.
  EffectProbe pair("tool_adhesion", {{"adhesion_stress", sigma}}, kR, kR);
  EXPECT_EQ(pair.At(3e-6).fn_extra, 0.0);
  EffectProbe pair_on("tool_adhesion", {{"adhesion_stress", sigma}, {"geometry_only", 0}}, kR, kR);
  ExpectClose(pair_on.At(3e-6).fn_extra, -sigma * std::numbers::pi * 0.5 * kR * 3e-6, 0, 1e-12,
              "particle pair with geometry_only = 0");
}

TEST(DemToolAdhesionTest, PressAndPullCycleDissipatesTheLoopArea) {
  const double sigma = 2e5;
  EffectProbe wall("tool_adhesion", {{"adhesion_stress", sigma}}, kR, 0.0);
  // Press to delta_max and pull off along a path; integrate the work the particle does on the
  // effect, -F d(delta) (trapezoid), and compare with the ledger's stored energy.
  const double dmax = 5e-6, c = sigma * std::numbers::pi * kR;
  const int n = 4000;
  double work = 0, f_prev = 0, d_prev = 0;
  EffectEnergy en;
  for (int k = 1; k <= 2 * n; ++k) {
    const double d = k <= n ? dmax * k / n : dmax * (2 * n - k) / n + 1e-15;
    const double f = wall.At(d, 0.0, &en).fn_extra;
    work += -0.5 * (f + f_prev) * (d - d_prev) * -1.0;
    f_prev = f;
    d_prev = d;
    if (k == n) ExpectClose(en.stored, -0.5 * c * dmax * dmax, 0, 1e-9, "stored at delta_max");
  }
  // Work done by the particles on the effect over the cycle = loop area c dmax^2 / 2, and what
  // the effect still holds just before separation is that same amount (it is then dissipated).
  ExpectClose(work, 0.5 * c * dmax * dmax, 0, 1e-3, "loop area");
  ExpectClose(en.stored, 0.5 * c * dmax * dmax, 0, 1e-6, "stored before separation");
}

// Without gravity, a particle touching a plate is pulled in until the Hertz force holds the
// adhesion: (4/3) E* sqrt(R) delta^1.5 = sigma pi R delta_max, so it rests at or just beyond
// delta_eq = R (3 pi sigma / (4 E*))^2 (beyond it only by an overshoot of the approach, which
// the largest-patch rule would keep). Past sigma = 4 E* / (3 pi) that is a radius or more, and the
// pair is refused.
TEST(DemToolAdhesionTest, ATouchingParticleSinksToTheAdhesiveOverlapAndBeyondARadiusIsRefused) {
  const double e_star = testing::EStar(), sigma_limit = 4.0 * e_star / (3.0 * std::numbers::pi);
  for (const double ratio : {0.01, 0.05}) {
    const double sigma = sigma_limit * std::sqrt(ratio), delta_eq = ratio * kR;
    SimulationOptions o;
    o.time_step = 1e-5;
    o.num_threads = 1;
    o.gravity = Eigen::Vector3d::Zero();
    o.domain_min = Eigen::Vector3d::Constant(-1);
    o.domain_max = Eigen::Vector3d::Constant(1);
    Simulation sim(testing::OneMaterial(testing::kRho, testing::kG, testing::kNu, 0.05, 0.5, 0.0,
                                        {{"tool_adhesion", {{"adhesion_stress", sigma}}}}),
                   o);
    ParticleSpec p;
    p.radius = kR;
    p.position = Eigen::Vector3d(0, 0, kR - 1e-9);
    ASSERT_TRUE(sim.AddParticle(p).ok());
    ASSERT_TRUE(sim.AddGeometry(testing::Plane({0, 0, 0}, {0, 0, 1}, "plate")).ok());
    ASSERT_TRUE(sim.Initialize().ok());
    ASSERT_TRUE(sim.Step(20000).ok());
    const double delta = kR - sim.particles().z[0];
    std::printf("sigma %.4g Pa (limit %.4g): rests at delta/R = %.5f, delta_eq/R = %.5f\n", sigma,
                sigma_limit, delta / kR, ratio);
    // Measured: 0.01000 and 0.05000 (e = 0.05 damps the approach without an overshoot).
    EXPECT_GE(delta, 0.99 * delta_eq);
    EXPECT_LE(delta, 1.05 * delta_eq);
  }
  // At and beyond the limit the pair is refused, with the numbers to fix it.
  for (const double factor : {1.0, 2.0}) {
    MaterialTable t;
    Material m;
    m.name = "m";
    m.density = testing::kRho;
    m.shear_modulus = testing::kG;
    m.poisson_ratio = testing::kNu;
    const int a = t.AddMaterial(m).value();
    PairProperties pp;
    pp.restitution = 0.3;
    pp.effects = {{"tool_adhesion", {{"adhesion_stress", factor * sigma_limit * 1.0000001}}}};
    ASSERT_TRUE(t.SetPair(a, a, pp).ok());
    const Status s = t.Finalize(DampingCalibration::kEdem);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.ToString().find("pulled into the tool"), std::string::npos) << s.ToString();
    EXPECT_NE(s.ToString().find("pair m-m"), std::string::npos) << s.ToString();
  }
  // Just below it: accepted.
  EXPECT_NO_FATAL_FAILURE(
      testing::OneMaterial(testing::kRho, testing::kG, testing::kNu, 0.3, 0.5, 0.0,
                           {{"tool_adhesion", {{"adhesion_stress", 0.999 * sigma_limit}}}}));
}

}  // namespace
}  // namespace soilbin::dem
