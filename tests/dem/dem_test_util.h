// Builders shared by the DEM physics tests.
#ifndef SOILBIN_TESTS_DEM_DEM_TEST_UTIL_H_
#define SOILBIN_TESTS_DEM_DEM_TEST_UTIL_H_

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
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

// Adds two equal spheres of radius r on the x axis, `gap` apart (surface to surface) about
// x = x0, approaching head-on at relative speed v (each at v/2).
inline void AddHeadOnPair(Simulation* sim, double r, double v, double gap, double x0 = 0.0) {
  ParticleSpec a, b;
  a.radius = b.radius = r;
  a.position = Eigen::Vector3d(x0 - r - 0.5 * gap, 0, 0);
  b.position = Eigen::Vector3d(x0 + r + 0.5 * gap, 0, 0);
  a.velocity = Eigen::Vector3d(0.5 * v, 0, 0);
  b.velocity = Eigen::Vector3d(-0.5 * v, 0, 0);
  EXPECT_TRUE(sim->AddParticle(a).ok());
  EXPECT_TRUE(sim->AddParticle(b).ok());
}

// What a head-on impact of two equal spheres measures (MeasureHeadOn).
struct Impact {
  double restitution = 0;  // -(v_rel after)/(v_rel before), normal component.
  double max_overlap = 0;
  double max_force = 0;
  double duration = 0;
};

// Two equal spheres of radius r, 20 um apart and centred at x = x0, meeting head-on at relative
// speed v without gravity (one thread, the step dt_fraction x Rayleigh, `precision`); their
// impact measured until they separate.
inline Impact MeasureHeadOn(MaterialTable t, double r, double v, double dt_fraction,
                            double x0 = 0.0, Precision precision = Precision::kDouble) {
  SimulationOptions o;
  o.gravity.setZero();
  o.rayleigh_fraction = dt_fraction;
  o.num_threads = 1;
  o.precision = precision;
  Simulation sim(std::move(t), o);
  AddHeadOnPair(&sim, r, v, 2e-5, x0);
  EXPECT_TRUE(sim.Initialize().ok());
  Impact out;
  double t_in = -1, t_out = -1;
  for (int s = 0; s < 200000; ++s) {
    const Status st = sim.Step();
    EXPECT_TRUE(st.ok()) << st.ToString();
    if (!st.ok()) break;
    const auto& p = sim.particles();
    const int ia = p.id[0] == 0 ? 0 : 1, ib = 1 - ia;
    const double overlap = 2 * r - (p.x[ib] - p.x[ia]);
    if (overlap > 0) {
      if (t_in < 0) t_in = sim.time() - 0.5 * sim.time_step();
      out.max_overlap = std::max(out.max_overlap, overlap);
      out.max_force = std::max(out.max_force, std::fabs(p.fx[ia]));
    } else if (t_in >= 0) {
      t_out = sim.time() - 0.5 * sim.time_step();
      out.restitution = (p.vx[ib] - p.vx[ia]) / v;
      break;
    }
  }
  out.duration = t_out - t_in;
  return out;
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

// Deterministic uniform numbers in [0, 1) (a 64-bit LCG; tests only).
class TestRng {
 public:
  explicit TestRng(std::uint64_t seed) : s_(seed) {}
  double Uniform() {
    s_ = s_ * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(s_ >> 11) * 0x1.0p-53;
  }

 private:
  std::uint64_t s_;
};

// Five walls of an open box [0, lx] x [0, ly] x [0, ...) with material `material`.
inline void AddOpenBox(Simulation* sim, double lx, double ly, int material = 0) {
  const std::pair<Eigen::Vector3d, Eigen::Vector3d> walls[] = {{{0, 0, 0}, {0, 0, 1}},
                                                               {{0, 0, 0}, {1, 0, 0}},
                                                               {{lx, 0, 0}, {-1, 0, 0}},
                                                               {{0, 0, 0}, {0, 1, 0}},
                                                               {{0, ly, 0}, {0, -1, 0}}};
  int k = 0;
  for (const auto& [pt, nrm] : walls) {
    Geometry g = Plane(pt, nrm, "wall" + std::to_string(k++));
    g.material = material;
    EXPECT_TRUE(sim->AddGeometry(g).ok());
  }
}

// Simple-cubic lattice of spheres (diameter uniform in [d_min, d_max]) filling
// [margin, lx - margin] x [margin, ly - margin] x [margin, ...) up to `count` particles; particle
// k gets material_of(k) when given (else the default material).
inline void FillLattice(Simulation* sim, double lx, double ly, int count, double d_min,
                        double d_max, std::uint64_t seed,
                        const std::function<int(int)>& material_of = nullptr) {
  TestRng rng(seed);
  const double a = d_max * 1.13;
  const int nx = static_cast<int>((lx - a) / a) + 1, ny = static_cast<int>((ly - a) / a) + 1;
  for (int k = 0; k < count; ++k) {
    const int layer = k / (nx * ny), r = k % (nx * ny);
    ParticleSpec p;
    p.radius = 0.5 * (d_min + (d_max - d_min) * rng.Uniform());
    p.position =
        Eigen::Vector3d(a * (r % nx) + a * 0.5 + 1e-5 * rng.Uniform(),
                        a * (r / nx) + a * 0.5 + 1e-5 * rng.Uniform(), a * layer + a * 0.5);
    if (material_of) p.material = material_of(k);
    EXPECT_TRUE(sim->AddParticle(p).ok());
  }
}

// A bed of n lattice-placed spheres (d uniform in [2.7, 3.3] mm, the article's soil particle,
// G = 5.63 MPa) in a 24 x 24 mm open box, ready to settle: the fixture of the bed tests. `tune`
// changes the options further (precision, energy tracking ...).
inline constexpr double kBedLx = 0.024, kBedLy = 0.024;
inline std::unique_ptr<Simulation> BoxBed(
    int n, int threads, double e = 0.3, double mu = 0.5, int sort_interval = 1000,
    const std::function<void(SimulationOptions*)>& tune = nullptr) {
  SimulationOptions o;
  o.time_step = 2e-5;
  o.num_threads = threads;
  o.min_particles_per_thread = 1;
  o.scatter_chunk = 64;  // Several chunks: local and cross-chunk pairs, split between threads.
  o.sort_interval = sort_interval;
  if (tune) tune(&o);
  auto sim = std::make_unique<Simulation>(OneMaterial(2177, 5.63e6, 0.32, e, mu), o);
  AddOpenBox(sim.get(), kBedLx, kBedLy);
  FillLattice(sim.get(), kBedLx, kBedLy, n, 2.7e-3, 3.3e-3, 7);
  EXPECT_TRUE(sim->Initialize().ok());
  return sim;
}

}  // namespace soilbin::dem::testing

#endif  // SOILBIN_TESTS_DEM_DEM_TEST_UTIL_H_
