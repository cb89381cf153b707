// A sphere on an incline: rolling without slip, sliding, and rolling resistance (types A and C)
// against the rigid-body solutions.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem_test_util.h"
#include "test_util.h"

namespace soilbin::dem {
namespace {

using soilbin::testing::ExpectClose;
using testing::OneMaterial;

constexpr double kRho = 2177, kG = 5.63e6, kNu = 0.32, kR = 1.5e-3, kGrav = 9.81;

struct Slope {
  double distance;  // Travelled down the slope (m) in time T.
  double speed;     // Final speed (m/s).
  double spin;      // |omega| R / speed (1 when rolling without slip).
};

// The plane z = 0; gravity tilted by theta (a slope of angle theta along +x).
Slope RunSlope(MaterialTable t, double theta_deg, double duration) {
  const double th = theta_deg * std::numbers::pi / 180;
  SimulationOptions o;
  o.gravity = Eigen::Vector3d(std::sin(th), 0, -std::cos(th)) * kGrav;
  o.time_step = 2e-5;
  o.num_threads = 1;
  const Material& mat = t.material(0);
  const double E = mat.YoungsModulus();
  const double e_star = E / (2 * (1 - kNu * kNu));  // Plane of the same material.
  const double m = kRho * 4.0 / 3.0 * std::numbers::pi * kR * kR * kR;
  // Start at the static overlap under the normal weight, at rest.
  const double delta =
      std::pow(m * kGrav * std::cos(th) / (4.0 / 3.0 * e_star * std::sqrt(kR)), 2.0 / 3.0);
  Simulation sim(std::move(t), o);
  ParticleSpec p;
  p.radius = kR;
  p.position = Eigen::Vector3d(0, 0, kR - delta);
  EXPECT_TRUE(sim.AddParticle(p).ok());
  Geometry g = testing::Plane({0, 0, 0}, {0, 0, 1});
  EXPECT_TRUE(sim.AddGeometry(g).ok());
  EXPECT_TRUE(sim.Initialize().ok());
  const Status s = sim.Step(static_cast<std::int64_t>(std::llround(duration / o.time_step)));
  EXPECT_TRUE(s.ok()) << s.ToString();
  const auto& q = sim.particles();
  const double v = std::hypot(q.vx[0], q.vy[0]);
  const double w = std::sqrt(q.wx[0] * q.wx[0] + q.wy[0] * q.wy[0] + q.wz[0] * q.wz[0]);
  return {q.x[0], v, v > 0 ? w * kR / v : 0.0};
}

constexpr double kT = 0.1;

TEST(DemInclineTest, RollsWithoutSlipAtFiveSevenths) {
  const double th = 20 * std::numbers::pi / 180;
  const Slope s = RunSlope(OneMaterial(kRho, kG, kNu, 0.5, 0.5), 20, kT);
  const double a = 5.0 / 7.0 * kGrav * std::sin(th);
  ExpectClose(s.speed, a * kT, 0, 0.01, "speed, rolling without slip");
  ExpectClose(s.distance, 0.5 * a * kT * kT, 0, 0.015, "distance");
  ExpectClose(s.spin, 1.0, 0.01, 0, "omega R / v");
}

TEST(DemInclineTest, SlidesWithCoulombFriction) {
  const double th = 20 * std::numbers::pi / 180, mu = 0.05;  // tan(20) > 7/2 mu: slides.
  const Slope s = RunSlope(OneMaterial(kRho, kG, kNu, 0.5, mu), 20, kT);
  const double a = kGrav * (std::sin(th) - mu * std::cos(th));
  ExpectClose(s.speed, a * kT, 0, 0.01, "speed, sliding");
  EXPECT_LT(s.spin, 0.9) << "a sliding sphere spins slower than rolling";
}

TEST(DemInclineTest, ConstantTorqueRollingResistanceSlowsRolling) {
  const double th = 20 * std::numbers::pi / 180, mu_r = 0.1;
  const Slope s = RunSlope(
      OneMaterial(kRho, kG, kNu, 0.5, 0.5, mu_r, {{"rolling_constant_torque", {}}}), 20, kT);
  // I a / R^2 = F_f - mu_r F_n  =>  a = 5/7 g (sin - mu_r cos).
  const double a = 5.0 / 7.0 * kGrav * (std::sin(th) - mu_r * std::cos(th));
  ExpectClose(s.speed, a * kT, 0, 0.015, "speed with type-A rolling resistance");
}

TEST(DemInclineTest, EpsdHoldsTheSphereBelowTheRollingAngle) {
  // tan(20 deg) = 0.36 < mu_r = 0.5: EPSD reaches static equilibrium (type A would creep).
  const Slope s =
      RunSlope(OneMaterial(kRho, kG, kNu, 0.5, 0.5, 0.5, {{"rolling_epsd", {}}}), 20, 0.05);
  EXPECT_LT(s.speed, 1e-4);
  EXPECT_LT(std::fabs(s.distance), 0.01 * kR);
}

TEST(DemInclineTest, EpsdRollsAtTheMobilisedTorqueAboveTheRollingAngle) {
  const double th = 20 * std::numbers::pi / 180, mu_r = 0.15;
  const Slope s =
      RunSlope(OneMaterial(kRho, kG, kNu, 0.5, 0.5, mu_r, {{"rolling_epsd", {}}}), 20, kT);
  const double a = 5.0 / 7.0 * kGrav * (std::sin(th) - mu_r * std::cos(th));
  ExpectClose(s.speed, a * kT, 0, 0.02, "speed with EPSD rolling, fully mobilised");
}

}  // namespace
}  // namespace soilbin::dem
