// Two-body impacts against Hertz theory and the restitution the damping was set for.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem_test_util.h"
#include "test_util.h"

namespace soilbin::dem {
namespace {

using soilbin::testing::ExpectClose;
using testing::OneMaterial;

constexpr double kRho = 2177, kG = 5.63e6, kNu = 0.32, kR = 1.5e-3;

// Head-on impact of two equal spheres approaching at relative speed v (no gravity).
testing::Impact HeadOn(MaterialTable t, double v, double dt_fraction = 0.02) {
  return testing::MeasureHeadOn(std::move(t), kR, v, dt_fraction);
}

TEST(DemContactLawTest, HertzOverlapForceAndDurationMatchTheory) {
  const double v = 0.5;
  const testing::Impact r = HeadOn(OneMaterial(kRho, kG, kNu, 1.0, 0.0), v, 0.005);
  const double E = 2 * kG * (1 + kNu);
  const double e_star = E / (2 * (1 - kNu * kNu));
  const double r_star = kR / 2;
  const double m = kRho * 4.0 / 3.0 * std::numbers::pi * kR * kR * kR;
  const double m_star = m / 2;
  // Hertz (Johnson 1985, 11.2): delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5),
  // t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5).
  const double dmax = std::pow(15 * m_star * v * v / (16 * e_star * std::sqrt(r_star)), 0.4);
  const double fmax = 4.0 / 3.0 * e_star * std::sqrt(r_star) * std::pow(dmax, 1.5);
  const double tc = 2.868 * std::pow(m_star * m_star / (r_star * e_star * e_star * v), 0.2);
  ExpectClose(r.max_overlap, dmax, 0, 2e-3, "max overlap");
  ExpectClose(r.max_force, fmax, 0, 3e-3, "max force");
  ExpectClose(r.duration, tc, 0, 5e-3, "contact duration");
  ExpectClose(r.restitution, 1.0, 1e-4, 0, "elastic restitution");
}

TEST(DemContactLawTest, ExactDampingReproducesTheSetRestitution) {
  for (double e : {0.01, 0.1, 0.3, 0.5, 0.7, 0.9}) {
    const testing::Impact r =
        HeadOn(OneMaterial(kRho, kG, kNu, e, 0.0, 0.0, {}, DampingCalibration::kExact), 0.3);
    ExpectClose(r.restitution, e, 2e-3, 0.01, "restitution for e=" + std::to_string(e));
  }
}

TEST(DemContactLawTest, RestitutionDoesNotDependOnImpactSpeed) {
  const double e1 = HeadOn(OneMaterial(kRho, kG, kNu, 0.5, 0.0), 0.05).restitution;
  const double e2 = HeadOn(OneMaterial(kRho, kG, kNu, 0.5, 0.0), 2.0).restitution;
  ExpectClose(e1, e2, 2e-3, 0, "e(0.05 m/s) vs e(2 m/s)");
}

TEST(DemContactLawTest, EdemDampingReproducesTheRestitution) {
  // EDEM's c = 2 sqrt(5/6) |beta| with the Hertz stiffness: the damped Hertz ODE returns e, and
  // so does the DEM impact.
  for (double e : {0.01, 0.1, 0.5, 0.9}) {
    const double predicted = RestitutionForDamping(EdemDampingCoefficient(e));
    ExpectClose(predicted, e, 1e-3, 0, "ODE restitution of EDEM's damping, e=" + std::to_string(e));
    const testing::Impact r = HeadOn(OneMaterial(kRho, kG, kNu, e, 0.0), 0.3);
    ExpectClose(r.restitution, e, 2e-3, 0.01, "EDEM damping e=" + std::to_string(e));
  }
}

TEST(DemContactLawTest, ElasticFrictionlessObliqueImpactConservesEnergy) {
  SimulationOptions o;
  o.gravity.setZero();
  o.rayleigh_fraction = 0.02;
  o.num_threads = 1;
  Simulation sim(OneMaterial(kRho, kG, kNu, 1.0, 0.0), o);
  ParticleSpec a, b;
  a.radius = b.radius = kR;
  a.position = Eigen::Vector3d(-2 * kR, 0.8 * kR, 0);
  b.position = Eigen::Vector3d(2 * kR, 0, 0);
  a.velocity = Eigen::Vector3d(0.4, 0, 0);
  b.velocity = Eigen::Vector3d(-0.3, 0.1, 0);
  ASSERT_TRUE(sim.AddParticle(a).ok());
  ASSERT_TRUE(sim.AddParticle(b).ok());
  ASSERT_TRUE(sim.Initialize().ok());
  const double e0 = sim.Energy().kinetic_translational;
  ASSERT_TRUE(sim.Step(20000).ok());
  EXPECT_EQ(sim.particles().contacts[0], 0);
  const EnergyBudget e = sim.Energy();
  ExpectClose(e.kinetic_translational, e0, 0, 1e-5, "kinetic energy after an elastic collision");
  EXPECT_EQ(e.kinetic_rotational, 0.0);  // Frictionless: no spin.
}

TEST(DemContactLawTest, LinearAndAngularMomentumAreConservedInACloud) {
  SimulationOptions o;
  o.gravity.setZero();
  o.num_threads = 1;
  Simulation sim(OneMaterial(kRho, kG, kNu, 0.3, 0.5), o);
  std::uint64_t s = 12345;
  auto u = [&] {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(s >> 11) * 0x1.0p-53;
  };
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 6; ++k) {
        ParticleSpec p;
        p.radius = kR * (0.9 + 0.2 * u());
        p.position = Eigen::Vector3d(i, j, k) * 3.05e-3;
        p.velocity = Eigen::Vector3d(u() - 0.5, u() - 0.5, u() - 0.5) * 0.4;
        p.angular_velocity = Eigen::Vector3d(u() - 0.5, u() - 0.5, u() - 0.5) * 50;
        ASSERT_TRUE(sim.AddParticle(p).ok());
      }
  ASSERT_TRUE(sim.Initialize().ok());
  auto momenta = [&](Eigen::Vector3d* P, Eigen::Vector3d* L) {
    const auto& p = sim.particles();
    P->setZero();
    L->setZero();
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double m = 1 / p.inv_mass[i], I = 1 / p.inv_inertia[i];
      const Eigen::Vector3d x(p.x[i], p.y[i], p.z[i]), v(p.vx[i], p.vy[i], p.vz[i]);
      *P += m * v;
      *L += m * x.cross(v) + I * Eigen::Vector3d(p.wx[i], p.wy[i], p.wz[i]);
    }
  };
  Eigen::Vector3d P0, L0, P1, L1;
  momenta(&P0, &L0);
  std::size_t touching = 0;
  for (int k = 0; k < 6; ++k) {
    ASSERT_TRUE(sim.Step(100).ok());
    touching += sim.stats().touching_pairs;
  }
  EXPECT_GT(touching, 10u);
  momenta(&P1, &L1);
  const auto& p = sim.particles();
  double pscale = 0, lscale = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    pscale += std::fabs(p.vx[i]) / p.inv_mass[i];
    lscale += 0.02 * std::fabs(p.vx[i]) / p.inv_mass[i];
  }
  EXPECT_LT((P1 - P0).norm(), 1e-12 * pscale) << "linear momentum";
  // Angular momentum: the contact torques are consistent with the lever arms to the contact
  // point, so L is conserved to round-off of the velocity-Verlet update.
  EXPECT_LT((L1 - L0).norm(), 1e-9 * lscale) << "angular momentum";
}

TEST(DemContactLawTest, UnsafeTimeStepIsRefusedWithTheLimit) {
  SimulationOptions o;
  o.time_step = 1e-4;  // Rayleigh step for this sphere is 9.98e-5 s.
  Simulation sim(OneMaterial(kRho, kG, kNu, 0.5, 0.5), o);
  ParticleSpec p;
  p.radius = kR;
  ASSERT_TRUE(sim.AddParticle(p).ok());
  const Status s = sim.Initialize();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("the largest allowed"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("4.988e-05"), std::string::npos) << s.message();
}

TEST(DemContactLawTest, RayleighStepMatchesTheBenchmarkValue) {
  Material m;
  m.density = kRho;
  m.shear_modulus = kG;
  m.poisson_ratio = kNu;
  ExpectClose(RayleighTimeStep(kR, m), 9.98e-5, 0, 1e-3, "Rayleigh step (bench README)");
}

TEST(DemContactLawTest, RunawayIsReportedWithStepParticleAndCause) {
  SimulationOptions o;
  o.gravity.setZero();
  o.health_interval = 1;
  o.max_speed = 5;
  Simulation sim(OneMaterial(kRho, kG, kNu, 0.5, 0.5), o);
  ParticleSpec a;
  a.radius = kR;
  a.velocity = Eigen::Vector3d(0, 0, 10);
  ASSERT_TRUE(sim.AddParticle(a).ok());
  ASSERT_TRUE(sim.Initialize().ok());
  const Status s = sim.Step(5);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("step 1: particle 0: speed 10 m/s exceeds max_speed"),
            std::string::npos)
      << s.message();
}

}  // namespace
}  // namespace soilbin::dem

namespace soilbin::dem {
namespace {

// Relative ledger error |E(t) - E(0)| / E(0) after an oblique damped (and frictional) impact of
// two spheres at time step dt, once they have separated.
double ImpactLedgerError(double mu, double dt, EnergyBudget* out = nullptr) {
  SimulationOptions o;
  o.gravity.setZero();
  o.time_step = dt;
  o.num_threads = 1;
  Simulation sim(testing::OneMaterial(kRho, kG, kNu, 0.3, mu), o);
  ParticleSpec a, b;
  a.radius = b.radius = kR;
  a.position = Eigen::Vector3d(-kR - 1e-4, 0.5 * kR, 0);
  b.position = Eigen::Vector3d(kR + 1e-4, 0, 0);
  a.velocity = Eigen::Vector3d(0.6, 0, 0);
  b.velocity = Eigen::Vector3d(-0.6, 0, 0);
  EXPECT_TRUE(sim.AddParticle(a).ok());
  EXPECT_TRUE(sim.AddParticle(b).ok());
  EXPECT_TRUE(sim.Initialize().ok());
  const double e0 = sim.Energy().Total();
  EXPECT_TRUE(sim.Step(static_cast<std::int64_t>(8e-3 / dt)).ok());
  EXPECT_EQ(sim.particles().contacts[0], 0) << "still in contact";
  const EnergyBudget e = sim.Energy();
  if (out) *out = e;
  return std::fabs(e.Total() - e0) / e0;
}

// The ledger books every force's work with the trapezoidal rule on the half-step velocity, which
// is the work the velocity-Verlet update gives the particles; what is left is the integrator's own
// energy error on the elastic normal force (mostly the step in which the contact starts), which
// falls with dt: 2.2 % (frictionless) and 1.3 % (mu = 0.5) of the impact energy at 20 % of the
// Rayleigh step for this short, fast impact (about 12 steps of contact), 0.6 % at half the step.
TEST(DemContactLawTest, DampingDissipationClosesTheEnergyLedger) {
  for (double mu : {0.0, 0.5}) {
    EnergyBudget e;
    const double err = ImpactLedgerError(mu, 2e-5, &e);
    std::printf("mu %.1f: KE %.4g, damping %.4g, friction %.4g, ledger error %.3g\n", mu,
                e.kinetic_translational + e.kinetic_rotational, e.dissipated_damping,
                e.dissipated_friction, err);
    EXPECT_GT(e.dissipated_damping, 0.5 * (e.kinetic_translational + e.kinetic_rotational));
    if (mu > 0) {
      EXPECT_GT(e.dissipated_friction, 0.0);
    }
    EXPECT_LT(err, 0.03) << "mu " << mu;
  }
}

TEST(DemContactLawTest, LedgerErrorIsSecondOrderInTheTimeStep) {
  for (double mu : {0.0, 0.5}) {
    const double coarse = ImpactLedgerError(mu, 2e-5), fine = ImpactLedgerError(mu, 1e-5);
    std::printf("mu %.1f: ledger error %.3g at dt, %.3g at dt/2 (ratio %.2f)\n", mu, coarse, fine,
                coarse / fine);
    // Second order without friction; with friction the slip onset adds a first-order part.
    EXPECT_GT(coarse / fine, mu > 0 ? 1.8 : 3.0) << "mu " << mu;
  }
}

}  // namespace
}  // namespace soilbin::dem
