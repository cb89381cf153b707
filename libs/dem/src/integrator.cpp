// The integrator's kick and drift (integrator.h).
#include "integrator.h"

#include <algorithm>

#include "engine_common.h"

namespace soilbin::dem::internal {

double KickDrift(ParticleArrays& p, const SimulationOptions& options, double dt,
                 const NeighborList& nl, const ActiveZone& zone_state, PairForces* pairs) {
  const std::size_t n = p.size();
  const double h = 0.5 * dt;
  const double gx = options.gravity.x(), gy = options.gravity.y(), gz = options.gravity.z();
  const int threads = Threads(options, n);
  const double* const xr = nl.xr.data();
  const double* const yr = nl.yr.data();
  const double* const zr = nl.zr.data();
  const std::uint8_t* const frozen = zone_state.frozen.data();
  double max_d2 = 0.0;
  const bool zone = zone_state.Active(options);
#pragma omp parallel num_threads(threads) reduction(max : max_d2)
  {
    // Every array as a local pointer (KickArrays); the packed copies written here as
    // PairForces::PackAll writes them (positions or, with Precision::kMixed, float offsets).
    // `nowait`: the region's end is the one barrier (the loop's own would be a second per step, and
    // on a loaded machine every barrier waits for a core).
    const KickArrays a(p);
    double* const x = p.x.data();
    double* const y = p.y.data();
    double* const z = p.z.data();
    const double* const radius = p.radius.data();
    PackedPosition* const pos = pairs->positions();
    PackedOffset* const off = pairs->offsets();
    const bool mixed = pairs->mixed();
    PackedVelocity* const vel = pairs->velocities();
#pragma omp for schedule(static) nowait
    for (std::size_t i = 0; i < n; ++i) {
      if (zone && frozen[i]) continue;  // Not integrated (at rest, at its frozen position).
      HalfKick(a, i, h, gx, gy, gz);
      x[i] += dt * a.vx[i];
      y[i] += dt * a.vy[i];
      z[i] += dt * a.vz[i];
      vel[i] = {a.vx[i], a.vy[i], a.vz[i], a.wx[i], a.wy[i], a.wz[i], a.inv_mass[i], radius[i]};
      const double dx = x[i] - xr[i], dy = y[i] - yr[i], dz = z[i] - zr[i];
      if (mixed) {
        off[i] = {static_cast<float>(dx), static_cast<float>(dy), static_cast<float>(dz),
                  static_cast<float>(radius[i])};
      } else {
        pos[i] = {x[i], y[i], z[i], radius[i]};
      }
      max_d2 = std::max(max_d2, dx * dx + dy * dy + dz * dz);
    }
  }
  return max_d2;
}

}  // namespace soilbin::dem::internal
