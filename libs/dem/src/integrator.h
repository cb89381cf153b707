// The integrator (docs/dem-engine.md "Integration"): velocity Verlet with half kicks,
// in kick-drift-kick form:
//   v += dt/2 (F/m + g), omega += dt/2 T/I;   x += dt v;   (forces at the new x);
//   v += dt/2 (F/m + g), omega += dt/2 T/I.
// The second half kick is fused into the force loop's per-particle pass (HalfKick), the first
// half and the drift are KickDrift. The particles' state is ParticleArrays; this part has no
// other state.
//
// Contract: KickDrift advances every particle not frozen by the active zone, refreshes its
// packed copy for the pair loop and returns the largest squared displacement from the
// neighbour list's reference positions; NeedsRebuild says whether that, with the geometries'
// motion since the build, can have brought a pair or a wall inside the list's reach (skin).
// Per particle only, so independent of the thread count.
#ifndef SOILBIN_DEM_SRC_INTEGRATOR_H_
#define SOILBIN_DEM_SRC_INTEGRATOR_H_

#include <cstddef>

#include "active_zone.h"
#include "neighbor_list.h"
#include "pair_forces.h"
#include "soilbin/dem/simulation.h"

namespace soilbin::dem::internal {

// The arrays a half kick reads and writes, as raw pointers taken once per loop: through the
// vectors the compiler reloads every array's address for every particle (a store of a double may
// alias them as far as it knows), a third of the kick-and-drift loop's instructions.
struct KickArrays {
  explicit KickArrays(ParticleArrays& p)
      : vx(p.vx.data()),
        vy(p.vy.data()),
        vz(p.vz.data()),
        wx(p.wx.data()),
        wy(p.wy.data()),
        wz(p.wz.data()),
        fx(p.fx.data()),
        fy(p.fy.data()),
        fz(p.fz.data()),
        tx(p.tx.data()),
        ty(p.ty.data()),
        tz(p.tz.data()),
        inv_mass(p.inv_mass.data()),
        inv_inertia(p.inv_inertia.data()) {}
  double *vx, *vy, *vz, *wx, *wy, *wz;
  const double *fx, *fy, *fz, *tx, *ty, *tz, *inv_mass, *inv_inertia;
};

// v += h (F/m + g), omega += h T/I: half a velocity-Verlet kick of particle i.
inline void HalfKick(const KickArrays& a, std::size_t i, double h, double gx, double gy,
                     double gz) {
  const double im = a.inv_mass[i], ii = a.inv_inertia[i];
  a.vx[i] += h * (a.fx[i] * im + gx);
  a.vy[i] += h * (a.fy[i] * im + gy);
  a.vz[i] += h * (a.fz[i] * im + gz);
  a.wx[i] += h * a.tx[i] * ii;
  a.wy[i] += h * a.ty[i] * ii;
  a.wz[i] += h * a.tz[i] * ii;
}

// The first half kick and the drift over dt (see the contract); returns max |x - x_ref|^2.
double KickDrift(ParticleArrays& p, const SimulationOptions& options, double dt,
                 const NeighborList& nl, const ActiveZone& zone, PairForces* pairs);

// Whether the list must be rebuilt: a particle moved more than skin / 2 (two may have closed by
// skin), or a particle plus a geometry more than skin.
inline bool NeedsRebuild(double max_d, double mesh_move, double skin) {
  return 2.0 * max_d > skin || max_d + mesh_move > skin;
}

}  // namespace soilbin::dem::internal

#endif  // SOILBIN_DEM_SRC_INTEGRATOR_H_
