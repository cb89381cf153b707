// Builders shared by the DEM physics tests.
#ifndef SOILBIN_TESTS_DEM_DEM_TEST_UTIL_H_
#define SOILBIN_TESTS_DEM_DEM_TEST_UTIL_H_

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <memory>

#include "soilbin/dem/simulation.h"

namespace soilbin::dem::testing {

// One material "m" (rho, G, nu) paired with itself with (e, mu, mu_r) and optional effects.
inline MaterialTable OneMaterial(double rho, double g, double nu, double e, double mu,
                                 double mu_r = 0.0, std::vector<EffectSetting> effects = {},
                                 DampingCalibration cal = DampingCalibration::kEdem) {
  MaterialTable t;
  Material m;
  m.name = "m";
  m.density = rho;
  m.shear_modulus = g;
  m.poisson_ratio = nu;
  const int a = t.AddMaterial(m).value();
  PairProperties p;
  p.restitution = e;
  p.friction = mu;
  p.rolling_friction = mu_r;
  p.effects = std::move(effects);
  EXPECT_TRUE(t.SetPair(a, a, p).ok());
  const Status s = t.Finalize(cal);
  EXPECT_TRUE(s.ok()) << s.ToString();
  return t;
}

inline Geometry Plane(const Eigen::Vector3d& point, const Eigen::Vector3d& normal,
                      std::string name = "plane") {
  Geometry g;
  g.name = std::move(name);
  g.kind = Geometry::Kind::kPlane;
  g.point = point;
  g.normal = normal;
  return g;
}

inline std::vector<double> State(const Simulation& s) {
  const ParticleArrays& p = s.particles();
  std::vector<double> out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    out.insert(out.end(), {static_cast<double>(p.id[i]), p.x[i], p.y[i], p.z[i], p.vx[i], p.vy[i],
                           p.vz[i], p.wx[i], p.wy[i], p.wz[i]});
  }
  return out;
}

}  // namespace soilbin::dem::testing

#endif  // SOILBIN_TESTS_DEM_DEM_TEST_UTIL_H_
