// rate_damping: an undamped Hertz impact with the area-scaled dashpot rebounds as the model's
// equation of motion (integrated independently here) predicts, its restitution falls with the
// impact speed, the ledger's dissipation equals the kinetic energy lost, and the force does not
// depend on whether the energy budget is tracked; a strong dashpot shrinks the time step as the
// damped-oscillator bound says, a step too large for it is refused, and the scaled step keeps the
// run stable where the springs' step blows up. Also the catalogue lists the new effects.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "effect_test_util.h"
#include "test_util.h"

namespace soilbin::dem {
namespace {

using soilbin::testing::ExpectClose;
using testing::kR;

// m* u' = -(K d^1.5 + eta pi R* d |u|^p u / v_ref^(p+1)), d' = u, from d = 0, u = v (RK4).
double OdeRestitution(double v, double eta, double p) {
  const double m = 0.5 * testing::SphereMass(), r_eff = 0.5 * kR;
  const double k = 4.0 / 3.0 * testing::EStar() * std::sqrt(r_eff);
  auto acc = [&](double d, double u) {
    const double dd = std::max(d, 0.0);
    return -(k * std::pow(dd, 1.5) +
             eta * std::numbers::pi * r_eff * dd * std::pow(std::fabs(u), p) * u) /
           m;
  };
  double d = 0, u = v;
  const double h = 2e-9;
  for (int it = 0; it < 10000000; ++it) {
    const double k1d = u, k1u = acc(d, u);
    const double k2d = u + 0.5 * h * k1u, k2u = acc(d + 0.5 * h * k1d, u + 0.5 * h * k1u);
    const double k3d = u + 0.5 * h * k2u, k3u = acc(d + 0.5 * h * k2d, u + 0.5 * h * k2u);
    const double k4d = u + h * k3u, k4u = acc(d + h * k3d, u + h * k3u);
    const double dn = d + h / 6 * (k1d + 2 * k2d + 2 * k3d + k4d);
    const double un = u + h / 6 * (k1u + 2 * k2u + 2 * k3u + k4u);
    if (it > 0 && dn <= 0) {
      const double s = d / (d - dn);  // Linear interpolation to d = 0.
      return -(u + s * (un - u)) / v;
    }
    d = dn;
    u = un;
  }
  return -1;
}

TEST(DemRateDampingTest, RestitutionFallsWithImpactSpeedAsTheModelPredicts) {
  const double eta = 1.5e5;
  for (double p : {0.0, 1.0}) {
    double e_slow = 0, e_fast = 0;
    for (double v : {0.2, 1.0}) {
      const testing::ImpactResult r = testing::HeadOnImpact(
          {{"rate_damping", {{"coefficient", eta}, {"exponent", p}}}}, v, 1e-6, 1e-6);
      const double e_ode = OdeRestitution(v, eta, p);
      std::printf(
          "rate_damping p %.0f v %.1f: e = %.5f vs ODE %.5f; dissipated %.5g J, kinetic "
          "lost %.5g J, balance error %.2g J\n",
          p, v, r.restitution, e_ode, r.effect_dissipated, r.kinetic_lost, r.balance_error);
      ExpectClose(r.restitution, e_ode, 0, 2e-3, "restitution vs the equation of motion");
      ExpectClose(r.effect_dissipated, r.kinetic_lost, 0, 3e-3, "dissipated = int F v dt");
      EXPECT_LT(r.balance_error, 3e-3 * r.kinetic_lost);
      (v < 0.5 ? e_slow : e_fast) = r.restitution;
    }
    EXPECT_LT(e_fast, e_slow) << "faster impacts lose a larger share";
    // First order: 1 - e grows as v^(p + 3/5) (the damping is weak enough here for ~15 %).
    ExpectClose((1 - e_fast) / (1 - e_slow), std::pow(5.0, p + 0.6), 0, 0.15, "speed scaling");
  }
  // The base law's damping alone: restitution independent of speed (the contrast).
  const double e1 = testing::HeadOnImpact({}, 0.2, 1e-6, 1e-6, 0.8).restitution;
  const double e2 = testing::HeadOnImpact({}, 1.0, 1e-6, 1e-6, 0.8).restitution;
  ExpectClose(e1, e2, 0, 2e-3, "base damping is speed-independent");
}

TEST(DemRateDampingTest, ForcesDoNotDependOnEnergyTracking) {
  std::vector<double> out[2];
  for (int track = 0; track < 2; ++track) {
    SimulationOptions o;
    o.gravity.setZero();
    o.time_step = 1e-6;
    o.num_threads = 1;
    o.track_energy = track == 1;
    Simulation sim(testing::OneMaterial(testing::kRho, testing::kG, testing::kNu, 0.5, 0.3, 0.0,
                                        {{"rate_damping", {{"coefficient", 1e5}}}}),
                   o);
    ParticleSpec a, b;
    a.radius = b.radius = kR;
    a.position = Eigen::Vector3d(-kR, 0, 0);
    b.position = Eigen::Vector3d(kR + 1e-7, 1e-3, 0);
    a.velocity = Eigen::Vector3d(0.5, 0, 0);
    b.velocity = Eigen::Vector3d(-0.5, 0.1, 0);
    ASSERT_TRUE(sim.AddParticle(a).ok());
    ASSERT_TRUE(sim.AddParticle(b).ok());
    ASSERT_TRUE(sim.Initialize().ok());
    ASSERT_TRUE(sim.Step(2000).ok());
    out[track] = testing::State(sim);
  }
  EXPECT_EQ(out[0], out[1]);
}

// The time step and a strong dashpot. Two equal spheres with rate_damping (p = 0) strong enough
// for a damping ratio of ~100 at the check's overlap (5 % of the radius).
constexpr double kStrongEta = 3.5e8;  // Pa.

Simulation* TwoSpheres(Simulation* sim, double v) {
  testing::AddHeadOnPair(sim, kR, v, 1e-7);
  return sim;
}

MaterialTable DampedMaterial(double eta) {
  return testing::OneMaterial(testing::kRho, testing::kG, testing::kNu, 1.0, 0.0, 0.0,
                              {{"rate_damping", {{"coefficient", eta}}}});
}

// The largest stable step of a damped oscillator, relative to the undamped one.
double Bound(double z) { return std::sqrt(1 + z * z) - z; }

TEST(DemRateDampingTest, AStrongDashpotShrinksTheStableStepAsTheDampedOscillatorBoundSays) {
  SimulationOptions o;
  o.gravity.setZero();
  Simulation sim(DampedMaterial(kStrongEta), o);
  ASSERT_TRUE(TwoSpheres(&sim, 0.5)->Initialize().ok());
  // Independently: at delta = 0.05 r, S = 2 E* sqrt(R* delta), c = eta pi R* delta (p = 0,
  // v_ref = 1 m/s), zeta = c / (2 sqrt(S m*)); restitution 1, so the base law adds no damping.
  const double r_eff = 0.5 * kR, delta = 0.05 * kR, m_eff = 0.5 * testing::SphereMass();
  const double stiffness = 2 * testing::EStar() * std::sqrt(r_eff * delta);
  const double zeta =
      kStrongEta * std::numbers::pi * r_eff * delta / (2 * std::sqrt(stiffness * m_eff));
  std::printf("zeta %.4g: stable step %.4g s of Rayleigh %.4g s (factor %.4g)\n", zeta,
              sim.stable_time_step(), sim.rayleigh_time_step(),
              sim.stable_time_step() / sim.rayleigh_time_step());
  EXPECT_GT(zeta, 50);
  ExpectClose(sim.stable_time_step() / sim.rayleigh_time_step(), Bound(zeta), 0, 1e-12,
              "dashpot factor");
  ExpectClose(sim.time_step(), o.rayleigh_fraction * sim.stable_time_step(), 0, 1e-15, "dt");
  // A weak dashpot barely moves it; no dashpot (or a zero coefficient) not at all.
  for (double eta : {0.0, 1e5}) {
    Simulation weak(DampedMaterial(eta), o);
    ASSERT_TRUE(TwoSpheres(&weak, 0.5)->Initialize().ok());
    const double f = weak.stable_time_step() / weak.rayleigh_time_step();
    // zeta is linear in eta.
    ExpectClose(f, Bound(zeta * eta / kStrongEta), 0, 1e-12, "weak dashpot factor");
    if (eta == 0) {
      EXPECT_EQ(f, 1.0);
    }
  }
}

TEST(DemRateDampingTest, AStepTooLargeForTheDashpotIsRefusedWithTheLimitAndTheCause) {
  SimulationOptions probe;
  probe.gravity.setZero();
  Simulation ref(DampedMaterial(kStrongEta), probe);
  ASSERT_TRUE(TwoSpheres(&ref, 0.5)->Initialize().ok());
  SimulationOptions o = probe;
  o.time_step = 0.2 * ref.rayleigh_time_step();  // Fine for the spring alone.
  Simulation sim(DampedMaterial(kStrongEta), o);
  const Status s = TwoSpheres(&sim, 0.5)->Initialize();
  ASSERT_FALSE(s.ok());
  std::printf("%s\n", s.message().c_str());
  EXPECT_NE(s.message().find("normal dashpot"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find(fmt::format("is {:.4g} s", 0.5 * ref.stable_time_step())),
            std::string::npos)
      << s.message();
}

// Why: at the spring's step the explicit update of this dashpot overshoots and grows (the run
// blows up); at the scaled step the impact stays bounded and no particle gains speed.
TEST(DemRateDampingTest, TheScaledStepKeepsAStrongDashpotStable) {
  const double v = 0.5;
  SimulationOptions o;
  o.gravity.setZero();
  o.num_threads = 1;
  o.health_interval = 1;
  o.max_speed = 10 * v;
  Simulation ok(DampedMaterial(kStrongEta), o);
  ASSERT_TRUE(TwoSpheres(&ok, v)->Initialize().ok());
  double fastest = 0, closest = 1;
  for (int k = 0; k < 20000; ++k) {
    ASSERT_TRUE(ok.Step(1).ok()) << "step " << k;
    const ParticleArrays& p = ok.particles();
    for (double vx : p.vx) fastest = std::max(fastest, std::fabs(vx));
    closest = std::min(closest, std::fabs(p.x[1] - p.x[0]) - 2 * kR);
  }
  EXPECT_LT(closest, 0.0) << "the spheres touched";
  EXPECT_LE(fastest, 0.5 * v * (1 + 1e-12));
  EXPECT_LT(std::fabs(ok.particles().vx[1] - ok.particles().vx[0]), 0.5 * v) << "damped";
  // The check nearly off (an overlap of 1e-9 r sees almost no dashpot): the Rayleigh fraction
  // alone, and the run stops with the health error.
  o.dashpot_overlap = 1e-9;
  Simulation bad(DampedMaterial(kStrongEta), o);
  ASSERT_TRUE(TwoSpheres(&bad, v)->Initialize().ok());
  EXPECT_GT(bad.time_step(), 50 * ok.time_step());
  bool failed = false;
  for (int k = 0; k < 2000 && !failed; ++k) failed = !bad.Step(1).ok();
  EXPECT_TRUE(failed) << "the unscaled step should blow up";
}

TEST(DemNewEffectsTest, CatalogueListsThemWithAStrengthParameter) {
  const EffectCatalogue& c = EffectCatalogue::Get();
  for (const char* name : {"liquid_bridge", "tool_adhesion", "hysteretic_spring", "rate_damping"}) {
    const ContactEffect* e = c.Find(name);
    ASSERT_NE(e, nullptr) << name;
    EXPECT_FALSE(e->info().reference.empty());
    bool has_strength = false;
    for (const auto& p : e->info().parameters) {
      EXPECT_FALSE(p.unit.empty()) << name << "." << p.name;
      EXPECT_LE(p.min_value, p.default_value);
      EXPECT_LE(p.default_value, p.max_value);
      if (p.name == e->info().strength_parameter) {
        has_strength = true;
        EXPECT_EQ(p.min_value, 0.0) << name << ": the strength scales from zero";
      }
    }
    EXPECT_TRUE(has_strength) << name;
  }
  EXPECT_EQ(c.Find("hysteretic_spring")->info().stage, EffectStage::kNormalLaw);
}

}  // namespace
}  // namespace soilbin::dem
