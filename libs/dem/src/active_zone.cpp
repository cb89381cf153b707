// The active zone's freeze and wake rules (active_zone.h).
#include "active_zone.h"

#include <Eigen/Core>
#include <cmath>

#include "engine_common.h"
#include "pair_forces.h"

namespace soilbin::dem::internal {

void ActiveZone::Permute(const std::vector<std::uint32_t>& order) {
  ApplyOrder(frozen, order, 1);
  ApplyOrder(wake, order, 1);
}

void ActiveZone::Update(ParticleArrays& p, const SimulationOptions& options,
                        const std::vector<Geometry>& geometries, const std::vector<int>& mesh_ids,
                        double time, double dt, bool check, PairForces* pairs,
                        SimulationStats* stats) {
  const std::size_t n = p.size();
  const ActiveZoneOptions& az = options.active_zone;
  const double rest2 = az.rest_speed * az.rest_speed;
  // The moving meshes now: displacement and bounding box grown by the wake distance (a quick
  // reject before the distance to the mesh's triangles).
  struct Moving {
    const TriangleMesh* mesh;
    Eigen::Vector3d disp, lo, hi;
  };
  std::vector<Moving> moving;
  if (check) {
    for (int g : mesh_ids) {
      const Geometry& geo = geometries[g];
      if (geo.motion.is_static()) continue;
      const Eigen::Vector3d d = geo.motion.Displacement(time);
      const Eigen::Vector3d pad = Eigen::Vector3d::Constant(az.wake_distance);
      moving.push_back(
          {geo.mesh.get(), d, geo.mesh->min_corner() + d - pad, geo.mesh->max_corner() + d + pad});
    }
  }
  const double wake2 = az.wake_distance * az.wake_distance;
  // Within the wake distance of a moving mesh's surface (or inside its box when it is closer).
  auto near_mesh = [&](const Eigen::Vector3d& x) {
    for (const Moving& m : moving) {
      if ((x.array() < m.lo.array()).any() || (x.array() > m.hi.array()).any()) continue;
      const Eigen::Vector3d xl = x - m.disp;
      for (int t = 0; t < m.mesh->num_triangles(); ++t) {
        const auto& v = m.mesh->triangle_vertices(t);
        MeshFeature f;
        int idx;
        const Eigen::Vector3d c = ClosestPointOnTriangle(
            xl, m.mesh->vertex(v[0]), m.mesh->vertex(v[1]), m.mesh->vertex(v[2]), &f, &idx);
        if ((xl - c).squaredNorm() < wake2) return true;
      }
    }
    return false;
  };
  const double gx = options.gravity.x(), gy = options.gravity.y(), gz = options.gravity.z();
  const double g2 = options.gravity.squaredNorm();
  const double a_rest = g2 > 0 ? 0.1 * std::sqrt(g2) : az.rest_speed / (az.interval * dt);
  const double a_rest2 = a_rest * a_rest;
  const int threads = Threads(options, n);
  std::size_t count = 0;
#pragma omp parallel for schedule(static) num_threads(threads) reduction(+ : count)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint8_t f = frozen[i];
    if (f && wake[i]) f = 0;
    wake[i] = 0;
    if (check) {
      const bool near = near_mesh(Eigen::Vector3d(p.x[i], p.y[i], p.z[i]));
      if (f && near) {
        f = 0;
      } else if (!f && !near) {
        const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
        const double w2 =
            (p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i]) * p.radius[i] * p.radius[i];
        // In equilibrium too (a particle released at rest is not at rest): the net acceleration
        // below a tenth of gravity (without gravity: below rest_speed per check interval).
        const double im = p.inv_mass[i];
        const double ax = p.fx[i] * im + gx, ay = p.fy[i] * im + gy, az2 = p.fz[i] * im + gz;
        const double a2 = ax * ax + ay * ay + az2 * az2;
        if (v2 < rest2 && w2 < rest2 && a2 < a_rest2) {
          f = 1;
          p.vx[i] = p.vy[i] = p.vz[i] = 0.0;
          p.wx[i] = p.wy[i] = p.wz[i] = 0.0;
          pairs->PackVelocity(p, i);
        }
      }
    }
    frozen[i] = f;
    count += f;
  }
  num_frozen = count;
  stats->frozen_particles = count;
  stats->frozen_particle_steps += static_cast<std::int64_t>(count);
}

}  // namespace soilbin::dem::internal
