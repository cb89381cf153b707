// The effect catalogue: EEPA's loading-unloading-pull-off curve against the published model,
// linear cohesion's equilibrium, parameter validation, and the catalogue's contents.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem_test_util.h"
#include "soilbin/dem/effect.h"
#include "test_util.h"

namespace soilbin::dem {
namespace {

using soilbin::testing::ExpectClose;

TEST(DemEffectsTest, CatalogueListsTheBuiltInsWithParameters) {
  const EffectCatalogue& c = EffectCatalogue::Get();
  for (const char* name : {"rolling_constant_torque", "rolling_epsd", "eepa", "linear_cohesion"}) {
    const ContactEffect* e = c.Find(name);
    ASSERT_NE(e, nullptr) << name;
    EXPECT_FALSE(e->info().reference.empty());
    for (const auto& p : e->info().parameters) {
      EXPECT_FALSE(p.unit.empty()) << name << "." << p.name;
      EXPECT_LE(p.min_value, p.default_value);
      EXPECT_LE(p.default_value, p.max_value);
    }
  }
  EXPECT_EQ(c.Find("no_such_effect"), nullptr);
}

TEST(DemEffectsTest, ParametersAreCheckedByNameAndRange) {
  const ContactEffect& e = *EffectCatalogue::Get().Find("eepa");
  double out[kMaxEffectParams];
  Status s = ResolveEffectParameters(e, {{"surface_energy", -1.0}}, out);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("surface_energy = -1 J/m2 outside [0, 1000]"), std::string::npos)
      << s.message();
  s = ResolveEffectParameters(e, {{"surfce_energy", 1.0}}, out);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("unknown parameter 'surfce_energy'"), std::string::npos);
  SOILBIN_EXPECT_OK(ResolveEffectParameters(e, {{"slope_exponent", 1.5}}, out));
  EXPECT_EQ(out[2], 0.5);  // Default plasticity ratio.
}

// The article's EEPA parameters (Table 1) on a 3 mm soil sphere pair.
TEST(DemEffectsTest, EepaLoadingUnloadingPullOffFollowsThePublishedModel) {
  const ContactEffect& e = *EffectCatalogue::Get().Find("eepa");
  double p[kMaxEffectParams];
  SOILBIN_ASSERT_OK(ResolveEffectParameters(e,
                                            {{"constant_pull_off_force", -0.005},
                                             {"surface_energy", 0.43},
                                             {"contact_plasticity_ratio", 0.926},
                                             {"slope_exponent", 1.5},
                                             {"tensile_exponent", 1.5},
                                             {"tangential_stiffness_multiplier", 0.66667}},
                                            p));
  const double G = 1e8, nu = 0.32, E = 2 * G * (1 + nu);
  ContactFrame f;
  f.n = Eigen::Vector3d::UnitZ();
  f.omega_rel.setZero();
  f.r_i = f.r_j = 1.5e-3;
  f.r_eff = 0.75e-3;
  f.e_star = E / (2 * (1 - nu * nu));
  double state[kMaxEffectState] = {0};
  auto force = [&](double delta) {
    f.overlap = delta;
    ContactTerms t;
    t.torque_i.setZero();
    EffectEnergy en;
    e.Apply(f, p, state, &t, &en);
    return t.fn_elastic;
  };
  // Independent statement of Thakur et al. (2014), eqs. 1-7, for this path.
  const double f0 = -0.005, lp = 0.926, n = 1.5, chi = 1.5, dg = 0.43;
  const double k1 = 4.0 / 3.0 * f.e_star * std::sqrt(f.r_eff), k2 = k1 / (1 - lp);
  const double dmax = 2e-5;
  // Virgin loading.
  for (double d : {0.25 * dmax, 0.5 * dmax, dmax}) {
    ExpectClose(force(d), f0 + k1 * std::pow(d, n), 1e-12, 1e-12, "loading branch");
  }
  const double dp = std::pow(lp, 1 / n) * dmax;
  // Unloading: steeper branch through (dmax, f0 + K1 dmax^n), zero hysteretic force at dp.
  ExpectClose(force(0.99 * dmax), f0 + k2 * (std::pow(0.99 * dmax, n) - std::pow(dp, n)), 1e-12,
              1e-12, "unloading branch");
  ExpectClose(force(dp), f0, 1e-12, 0, "f = f0 at the plastic overlap");
  // Reloading below dmax retraces the unloading branch.
  ExpectClose(force(0.995 * dmax), f0 + k2 * (std::pow(0.995 * dmax, n) - std::pow(dp, n)), 1e-12,
              1e-12, "reloading");
  // Adhesive branch: the unloading branch meets f_min = f0 - 3/2 pi dgamma a at delta_min.
  const double f_adh = 1.5 * std::numbers::pi * dg * std::sqrt(f.r_eff * dmax);
  const double dmin = std::pow(std::pow(dp, n) - f_adh / k2, 1 / n);
  ExpectClose(force(dmin), f0 - f_adh, 1e-12, 1e-9, "f_min at delta_min");
  const double k_adh = f_adh / std::pow(dmin, chi);
  ExpectClose(force(0.5 * dmin), f0 - k_adh * std::pow(0.5 * dmin, chi), 1e-12, 1e-9,
              "adhesive branch");
  ExpectClose(force(1e-12 * dmax), f0, 1e-9, 0, "pull-off f0 at vanishing overlap");
  // The minimum of the curve is f_min.
  double fmin = 1e9;
  for (int k = 1; k < 1000; ++k) fmin = std::min(fmin, force(dp * k / 1000.0));
  ExpectClose(fmin, f0 - f_adh, 1e-12, 2e-3, "minimum force");
}

TEST(DemEffectsTest, EepaSpheresStickAfterASlowImpact) {
  SimulationOptions o;
  o.gravity.setZero();
  o.time_step = 2e-6;
  o.num_threads = 1;
  Simulation sim(testing::OneMaterial(2177, 1e8, 0.32, 0.5, 0.5, 0.0,
                                      {{"eepa",
                                        {{"constant_pull_off_force", -0.005},
                                         {"surface_energy", 0.43},
                                         {"contact_plasticity_ratio", 0.926}}}}),
                 o);
  const double r = 1.5e-3;
  ParticleSpec a, b;
  a.radius = b.radius = r;
  a.position = Eigen::Vector3d(-r - 1e-6, 0, 0);
  b.position = Eigen::Vector3d(r + 1e-6, 0, 0);
  a.velocity = Eigen::Vector3d(0.01, 0, 0);
  b.velocity = Eigen::Vector3d(-0.01, 0, 0);
  ASSERT_TRUE(sim.AddParticle(a).ok());
  ASSERT_TRUE(sim.AddParticle(b).ok());
  ASSERT_TRUE(sim.Initialize().ok());
  ASSERT_TRUE(sim.Step(20000).ok());
  EXPECT_EQ(sim.particles().contacts[0], 1) << "the pull-off force holds the pair together";
  // Without EEPA (same restitution) the pair separates.
  Simulation free(testing::OneMaterial(2177, 1e8, 0.32, 0.5, 0.5), o);
  ASSERT_TRUE(free.AddParticle(a).ok());
  ASSERT_TRUE(free.AddParticle(b).ok());
  ASSERT_TRUE(free.Initialize().ok());
  ASSERT_TRUE(free.Step(20000).ok());
  EXPECT_EQ(free.particles().contacts[0], 0);
  // The ledger attributes the plastic work to EEPA.
  const EnergyBudget en = sim.Energy();
  ASSERT_EQ(en.effect_dissipated.size(), 1u);
  EXPECT_GT(en.effect_dissipated[0], 0.0);
}

TEST(DemEffectsTest, LinearCohesionShiftsTheStaticOverlapOnAWall) {
  // A sphere resting on a plane: 4/3 E* sqrt(R) d^1.5 - k pi R d = m g at equilibrium.
  const double k = 2e6, r = 1.5e-3, rho = 2177, G = 5.63e6, nu = 0.32;
  SimulationOptions o;
  o.time_step = 2e-5;
  o.num_threads = 1;
  Simulation sim(testing::OneMaterial(rho, G, nu, 0.1, 0.5, 0.0,
                                      {{"linear_cohesion", {{"energy_density", k}}}}),
                 o);
  ParticleSpec p;
  p.radius = r;
  p.position = Eigen::Vector3d(0, 0, r - 1e-6);
  ASSERT_TRUE(sim.AddParticle(p).ok());
  ASSERT_TRUE(sim.AddGeometry(testing::Plane({0, 0, 0}, {0, 0, 1})).ok());
  ASSERT_TRUE(sim.Initialize().ok());
  ASSERT_TRUE(sim.Step(20000).ok());
  // The plane is made of the same material: E* = E / (2 (1 - nu^2)).
  const double E = 2 * G * (1 + nu), e_star = E / (2 * (1 - nu * nu));
  const double m = rho * 4.0 / 3.0 * std::numbers::pi * r * r * r, g = 9.81;
  double lo = 1e-9, hi = 1e-3;  // Bisection for the equilibrium overlap.
  for (int it = 0; it < 200; ++it) {
    const double d = 0.5 * (lo + hi);
    const double f =
        4.0 / 3.0 * e_star * std::sqrt(r) * std::pow(d, 1.5) - k * std::numbers::pi * r * d - m * g;
    (f > 0 ? hi : lo) = d;
  }
  const double overlap = r - sim.particles().z[0];
  ExpectClose(overlap, 0.5 * (lo + hi), 0, 1e-3, "equilibrium overlap with cohesion");
  // Cohesion is conservative: nothing dissipated beyond round-off of the ledger.
  const EnergyBudget e = sim.Energy();
  EXPECT_LT(std::fabs(e.effect_dissipated[0]), 0.02 * std::fabs(e.effect_stored[0]) + 1e-15);
}

}  // namespace
}  // namespace soilbin::dem
