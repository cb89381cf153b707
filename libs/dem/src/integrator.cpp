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
#pragma omp parallel for schedule(static) num_threads(threads) reduction(max : max_d2)
  for (std::size_t i = 0; i < n; ++i) {
    if (zone && frozen[i]) continue;  // Not integrated (at rest, at its frozen position).
    HalfKick(p, i, h, gx, gy, gz);
    p.x[i] += dt * p.vx[i];
    p.y[i] += dt * p.vy[i];
    p.z[i] += dt * p.vz[i];
    pairs->Pack(p, i);
    const double dx = p.x[i] - xr[i], dy = p.y[i] - yr[i], dz = p.z[i] - zr[i];
    max_d2 = std::max(max_d2, dx * dx + dy * dy + dz * dz);
  }
  return max_d2;
}

}  // namespace soilbin::dem::internal
