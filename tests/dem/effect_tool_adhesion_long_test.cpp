// tool_adhesion: a particle resting on a plate needs the predicted extra pull to come off.
// Label `long`: 61,000 single steps (2 s optimised, past the sanitizer build's time limit).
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

// A sphere rests on a plate at its equilibrium overlap; the plate then accelerates downward with
// a slowly rising acceleration a(t). The sphere follows while the contact can pull it:
// m (a - g) <= sigma pi R* delta_0 (the Hertz force vanishes as delta -> 0), so it comes off at
// a = g + sigma pi r delta_0 / m; without adhesion at a = g.
double LiftOffAcceleration(double sigma, double* dissipated_gain, double* delta_0) {
  const double g = 9.81, r = kR, m = testing::SphereMass();
  const double e_star = testing::EStar(), k = 4.0 / 3.0 * e_star * std::sqrt(r);
  const double c = sigma * std::numbers::pi * r;
  double lo = 1e-12, hi = 1e-3;  // Equilibrium on the loading branch: k d^1.5 - c d = m g.
  for (int it = 0; it < 200; ++it) {
    const double d = 0.5 * (lo + hi);
    (k * std::pow(d, 1.5) - c * d - m * g > 0 ? hi : lo) = d;
  }
  *delta_0 = 0.5 * (lo + hi);
  SimulationOptions o;
  o.time_step = 1e-5;
  o.num_threads = 1;
  o.domain_min = Eigen::Vector3d::Constant(-5);
  o.domain_max = Eigen::Vector3d::Constant(5);
  Simulation sim(testing::OneMaterial(testing::kRho, testing::kG, testing::kNu, 0.3, 0.5, 0.0,
                                      {{"tool_adhesion", {{"adhesion_stress", sigma}}}}),
                 o);
  ParticleSpec p;
  p.radius = r;
  p.position = Eigen::Vector3d(0, 0, r - *delta_0);
  EXPECT_TRUE(sim.AddParticle(p).ok());
  Geometry plate = testing::Plane({0, 0, 0}, {0, 0, 1}, "plate");
  // a(t) = j (t - t0) for t > t0: v(t) = -j (t - t0)^2 / 2, as fine velocity knots.
  const double t0 = 0.01, ramp = 0.6, j = 3.0 * g / ramp;
  std::vector<double> times{0.0};
  std::vector<Eigen::Vector3d> vel{Eigen::Vector3d::Zero()};
  for (int q = 0; q <= 1200; ++q) {
    const double t = t0 + ramp * q / 1200;
    times.push_back(t);
    vel.push_back(Eigen::Vector3d(0, 0, -0.5 * j * (t - t0) * (t - t0)));
  }
  plate.motion = MotionProfile::FromKnots(times, vel).value();
  EXPECT_TRUE(sim.AddGeometry(plate).ok());
  EXPECT_TRUE(sim.Initialize().ok());
  const double dissipated_start = sim.Energy().effect_dissipated[0];
  double a_off = -1;
  while (sim.time() < t0 + ramp) {
    EXPECT_TRUE(sim.Step(1).ok());
    const double plate_z = sim.geometries()[0].motion.Displacement(sim.time()).z();
    if (sim.particles().z[0] - plate_z > r) {
      a_off = j * (sim.time() - t0);
      break;
    }
  }
  *dissipated_gain = sim.Energy().effect_dissipated[0] - dissipated_start;
  return a_off;
}

TEST(DemToolAdhesionTest, ARestingParticleNeedsThePredictedExtraPullToLift) {
  const double g = 9.81, m = testing::SphereMass();
  double gain = 0, d0 = 0;
  const double a_free = LiftOffAcceleration(0.0, &gain, &d0);
  ExpectClose(a_free, g, 0, 0.02, "lift-off without adhesion at a = g");
  const double sigma = 1e5;
  const double a_stuck = LiftOffAcceleration(sigma, &gain, &d0);
  const double pull_off = sigma * std::numbers::pi * kR * d0;
  std::printf(
      "lift-off: a_free = %.4f m/s2 (g = %.4f); m (a - g) = %.5g N vs sigma pi R d0 = %.5g N; "
      "dissipated %.4g J vs %.4g J\n",
      a_free, g, m * (a_stuck - g), pull_off, gain, 0.5 * sigma * std::numbers::pi * kR * d0 * d0);
  EXPECT_GT(pull_off, 0.5 * m * g) << "the test case must make adhesion matter";
  ExpectClose(m * (a_stuck - g), pull_off, 0, 0.03, "extra pull needed = sigma pi R* delta_0");
  // The ledger: pulling the patch off dissipated sigma pi R* delta_0^2 / 2.
  ExpectClose(gain, 0.5 * sigma * std::numbers::pi * kR * d0 * d0, 0, 0.03, "dissipated");
}

}  // namespace
}  // namespace soilbin::dem
