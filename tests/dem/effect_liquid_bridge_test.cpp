// liquid_bridge: the force at contact and its decay against Willett et al. (2000), rupture at
// Lian et al.'s S_c, hysteresis (no force before touching, force after touching up to S_c), and the
// energy: the work of pulling a bridge apart is the integral of its force, and the ledger closes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "effect_test_util.h"
#include "test_util.h"

namespace soilbin::dem {
namespace {

using soilbin::testing::ExpectClose;
using testing::EffectProbe;
using testing::kR;

constexpr double kGamma = 0.072, kW = 0.1, kK = 6, kRhoS = 2650;

// Independent statement of the model for a pair of radii (r_j = 0: a wall).
struct Theory {
  double volume, rupture, f0, r;
  Theory(double r_i, double r_j, double theta) {
    volume = kW * kRhoS / 1000.0 * 4.0 / 3.0 * std::numbers::pi *
             (std::pow(r_i, 3) + std::pow(r_j, 3)) / kK;
    rupture = (1 + theta / 2) * std::cbrt(volume);
    r = r_j > 0 ? 2 * r_i * r_j / (r_i + r_j) : 2 * r_i;  // Willett's R.
    f0 = 2 * std::numbers::pi * r * kGamma * std::cos(theta);
  }
  double Force(double s) const {
    const double sh = 0.5 * s * std::sqrt(r / volume);
    return f0 / (1 + 2.1 * sh + 10 * sh * sh);
  }
  // Work to stretch the bridge from contact to s (Simpson, independent of the closed form).
  double Work(double s) const {
    const int n = 2000;
    double sum = Force(0) + Force(s);
    for (int k = 1; k < n; ++k) sum += (k % 2 ? 4 : 2) * Force(s * k / n);
    return sum * s / (3 * n);
  }
};

std::vector<std::pair<std::string, double>> Params(double theta) {
  return {{"surface_tension", kGamma},
          {"contact_angle", theta},
          {"moisture_content", kW},
          {"coordination_number", kK},
          {"solid_density", kRhoS}};
}

TEST(DemLiquidBridgeTest, ForceAtContactDecayAndRuptureFollowWillettAndLian) {
  for (double theta : {0.0, 0.4}) {
    for (double rj : {kR, 0.6 * kR, 0.0}) {
      const Theory th(kR, rj, theta);
      EffectProbe probe("liquid_bridge", Params(theta), kR, rj);
      ExpectClose(probe.Range(), th.rupture, 0, 1e-12, "range = rupture distance");
      // At contact (and while overlapping): 2 pi R gamma cos(theta), attractive.
      ExpectClose(probe.At(1e-6).fn_extra, -th.f0, 0, 1e-12, "force at contact");
      ExpectClose(probe.At(0.0).fn_extra, -th.f0, 0, 1e-12, "force at zero separation");
      // Decay with separation, monotone, as the closed form.
      double last = th.f0;
      for (double frac : {0.1, 0.3, 0.6, 0.9, 0.999}) {
        const double s = frac * th.rupture;
        const double f = -probe.At(-s).fn_extra;
        ExpectClose(f, th.Force(s), 0, 1e-12, "force at separation");
        EXPECT_LT(f, last);
        last = f;
      }
      EXPECT_LT(last, 0.5 * th.f0) << "the force decays substantially before rupture";
      // Rupture at S_c: no force there, and none on the way back until the surfaces touch.
      EXPECT_EQ(probe.At(-1.0001 * th.rupture).fn_extra, 0.0);
      EXPECT_EQ(probe.At(-0.5 * th.rupture).fn_extra, 0.0) << "a broken bridge does not re-form";
      EXPECT_LT(probe.At(1e-7).fn_extra, 0.0) << "touching re-forms it";
    }
  }
}

TEST(DemLiquidBridgeTest, HysteresisApproachWithoutTouchingFeelsNothing) {
  const Theory th(kR, kR, 0.0);
  EffectProbe probe("liquid_bridge", Params(0.0), kR, kR);
  for (double frac : {0.9, 0.5, 0.1, 0.001}) {
    EffectEnergy en;
    EXPECT_EQ(probe.At(-frac * th.rupture, -0.1, &en).fn_extra, 0.0);
    EXPECT_EQ(en.stored, 0.0);
  }
  // In a simulation: two spheres at rest half the rupture distance apart stay at rest.
  SimulationOptions o;
  o.gravity.setZero();
  o.time_step = 2e-6;
  o.num_threads = 1;
  Simulation sim(testing::OneMaterial(testing::kRho, testing::kG, testing::kNu, 1.0, 0.0, 0.0,
                                      {{"liquid_bridge", Params(0.0)}}),
                 o);
  ParticleSpec a, b;
  a.radius = b.radius = kR;
  a.position = Eigen::Vector3d(-kR - 0.25 * th.rupture, 0, 0);
  b.position = Eigen::Vector3d(kR + 0.25 * th.rupture, 0, 0);
  ASSERT_TRUE(sim.AddParticle(a).ok());
  ASSERT_TRUE(sim.AddParticle(b).ok());
  ASSERT_TRUE(sim.Initialize().ok());
  ASSERT_TRUE(sim.Step(2000).ok());
  EXPECT_EQ(sim.particles().vx[0], 0.0);
  EXPECT_EQ(sim.particles().vx[1], 0.0);
}

TEST(DemLiquidBridgeTest, StoredEnergyIsTheIntegralOfTheForce) {
  const Theory th(kR, 0.7 * kR, 0.2);
  EffectProbe probe("liquid_bridge", Params(0.2), kR, 0.7 * kR);
  EffectEnergy en;
  probe.At(2e-6, 0.0, &en);
  ExpectClose(en.stored, -th.f0 * 2e-6, 0, 1e-12, "stored while overlapping");
  for (double frac : {0.2, 0.5, 0.99}) {
    probe.At(-frac * th.rupture, 0.01, &en);
    ExpectClose(en.stored, th.Work(frac * th.rupture), 0, 1e-9, "stored = int F dS");
    ExpectClose(en.power_in, th.Force(frac * th.rupture) * 0.01, 0, 1e-12, "power = F v_n");
  }
}

// Two spheres collide at 0.3 m/s (no damping): after rupture the pair has lost exactly the work
// of stretching the bridge to S_c, 1/2 m* (v_in^2 - v_out^2) = int_0^S_c F dS. S_c (3.6 mm) is
// beyond the default Verlet skin (3 mm), so this also checks that the neighbour list keeps a
// stretched bridge.
TEST(DemLiquidBridgeTest, PullingABridgeApartCostsTheIntegralOfItsForce) {
  const Theory th(kR, kR, 0.0);
  const double v = 0.3;
  const testing::ImpactResult r =
      testing::HeadOnImpact({{"liquid_bridge", Params(0.0)}}, v, 2e-6, 1.05 * th.rupture);
  const double m_eff = 0.5 * testing::SphereMass();
  const double work = th.Work(th.rupture);
  const double v_out = std::sqrt(v * v - 2 * work / m_eff);
  std::printf(
      "liquid_bridge pair: S_c = %.4g m, F0 = %.5g N, work to rupture %.5g J; v_out %.5f "
      "vs %.5f m/s; kinetic lost %.5g J, dissipated %.5g J, balance error %.2g J\n",
      th.rupture, th.f0, work, r.restitution * v, v_out, r.kinetic_lost, r.effect_dissipated,
      r.balance_error);
  ExpectClose(r.restitution * v, v_out, 0, 2e-3, "separation speed after rupture");
  ExpectClose(r.kinetic_lost, work, 0, 5e-3, "kinetic energy lost = bridge work");
  ExpectClose(r.effect_dissipated, work, 0, 5e-3, "ledger: dissipated at rupture");
  EXPECT_EQ(r.effect_stored, 0.0);
  EXPECT_LT(r.balance_error, 2e-3 * work) << "energy budget closes";
  // Slower than the escape speed the bridge holds the pair.
  const double v_escape = std::sqrt(2 * work / m_eff);
  EXPECT_GT(v_escape, 0.1);
}

// A sphere leaving a wall it touched drags a bridge with it (4 pi r gamma at contact): it escapes
// with 1/2 m (v^2 - v_out^2) = int_0^S_c F dS of the sphere-wall bridge.
TEST(DemLiquidBridgeTest, BridgeToAWallHoldsUntilItsRuptureDistance) {
  const Theory th(kR, 0.0, 0.0);
  const double v = 0.2;
  SimulationOptions o;
  o.gravity.setZero();
  o.time_step = 2e-6;
  o.num_threads = 1;
  Simulation sim(testing::OneMaterial(testing::kRho, testing::kG, testing::kNu, 1.0, 0.0, 0.0,
                                      {{"liquid_bridge", Params(0.0)}}),
                 o);
  ParticleSpec p;
  p.radius = kR;
  p.position = Eigen::Vector3d(0, 0, kR - 1e-9);
  p.velocity = Eigen::Vector3d(0, 0, v);
  ASSERT_TRUE(sim.AddParticle(p).ok());
  ASSERT_TRUE(sim.AddGeometry(testing::Plane({0, 0, 0}, {0, 0, 1})).ok());
  ASSERT_TRUE(sim.Initialize().ok());
  bool held_beyond_contact = false;
  while (sim.particles().z[0] - kR < 1.05 * th.rupture) {
    ASSERT_TRUE(sim.Step(1).ok());
    const double s = sim.particles().z[0] - kR;
    if (s > 0.5 * th.rupture && s < 0.9 * th.rupture) {
      held_beyond_contact |=
          sim.geometry_loads()[0].force.z() > 0;  // The bridge pulls the wall up.
    }
    ASSERT_LT(sim.step_count(), 200000);
  }
  EXPECT_TRUE(held_beyond_contact);
  EXPECT_EQ(sim.geometry_loads()[0].force.z(), 0.0) << "ruptured";
  const double m = testing::SphereMass();
  const double v_out = std::sqrt(v * v - 2 * th.Work(th.rupture) / m);
  ExpectClose(sim.particles().vz[0], v_out, 0, 2e-3, "speed after rupture");
  const EnergyBudget en = sim.Energy();
  ExpectClose(en.effect_dissipated[0], th.Work(th.rupture), 0, 5e-3, "ledger");
}

TEST(DemLiquidBridgeTest, ZeroSurfaceTensionIsOff) {
  EffectProbe probe("liquid_bridge", {{"surface_tension", 0.0}}, kR, kR);
  EXPECT_EQ(probe.Range(), 0.0);
  EXPECT_EQ(probe.At(1e-6).fn_extra, 0.0);
}

}  // namespace
}  // namespace soilbin::dem
