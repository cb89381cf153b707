// The pair forces (docs/dem-engine.md "Pair loop"): the contact law over the neighbour list,
// each pair once, by the particle with the smaller id.
//
// Contract:
// - Reads positions (double, or with Precision::kMixed float offsets from the last build and
//   per-pair reference separations), radii, velocities and inverse masses from the packed copies
//   (PackAll at each neighbour build and load, refreshed by the integrator's drift), materials
//   from the particles.
// - Writes the force, torque and contact count of each owner i (in list order, replacing last
//   step's), j's side of each pair to the neighbour list's reverse buffer (zeros for a pair that
//   does not act), each pair's history and touch flag, and with kEnergy the owner's energy tally
//   to the ledger. Every write is to the owner's entries or the pair's slot, so the result does
//   not depend on the thread count or on where the balanced thread ranges fall.
// - A pair that stops interacting is released: history cleared, the energy its tangential spring
//   held booked as friction loss.
// - Active zone: pairs of two frozen particles are skipped (their history and reverse slot keep
//   what they held); a frozen owner's own sums are not written.
#ifndef SOILBIN_DEM_SRC_PAIR_FORCES_H_
#define SOILBIN_DEM_SRC_PAIR_FORCES_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "active_zone.h"
#include "energy_ledger.h"
#include "engine_common.h"
#include "neighbor_list.h"
#include "soilbin/dem/material.h"
#include "soilbin/dem/simulation.h"

namespace soilbin::dem::internal {

// What the pair loop reads of a neighbour j, packed (one or two cache lines instead of eleven
// arrays): position and radius for every listed pair, velocities, inverse mass and radius for the
// touching ones. Copies of ParticleArrays.
struct alignas(32) PackedPosition {
  double x, y, z, r;
};
struct alignas(64) PackedVelocity {
  double vx, vy, vz, wx, wy, wz, inv_mass, r;
};
// Precision::kMixed: what the distance test reads of j instead of its PackedPosition, the
// displacement since the last neighbour build (x - x^ref, at most half the skin) and the radius,
// in float (16 B against 32 B); and per listed pair the separation of the two reference positions,
// x_i^ref - x_j^ref, rounded to float at the build.
struct alignas(16) PackedOffset {
  float dx, dy, dz, r;
};
struct PairSeparation {
  float x, y, z;
};

class PairForces {
 public:
  // Refreshes particle i's packed velocity record from the arrays (the active zone stops a
  // particle where it is: its position record stays what it was).
  void PackVelocity(const ParticleArrays& p, std::size_t i) {
    vel_[i] = {p.vx[i], p.vy[i], p.vz[i], p.wx[i], p.wy[i], p.wz[i], p.inv_mass[i], p.radius[i]};
  }
  // The copies, for the integrator's drift, which refreshes them as PackAll does: the positions
  // with Precision::kDouble, the offsets with kMixed (the other array is empty).
  PackedPosition* positions() { return pos_.data(); }
  PackedOffset* offsets() { return off_.data(); }
  PackedVelocity* velocities() { return vel_.data(); }
  bool mixed() const { return mixed_; }
  // Resizes the copies to the particle count and refreshes them all in the form `precision`
  // asks for; with kMixed also each listed pair's reference separation from nl's reference
  // positions. Called after every neighbour build and checkpoint load.
  void PackAll(const ParticleArrays& p, const NeighborList& nl, Precision precision, int threads);
  // Forces of all pairs (see the contract); returns the number of overlapping pairs.
  // `range_pad`: the reach's (contact acting apart when > 0 with effects enabled).
  template <bool kEnergy>
  std::size_t Compute(ParticleArrays& p, const MaterialTable& mt, const SimulationOptions& options,
                      double dt, double range_pad, int threads, NeighborList* nl, ActiveZone* zone,
                      EnergyLedger* ledger);
  std::size_t Bytes() const {
    return pos_.capacity() * sizeof(PackedPosition) + vel_.capacity() * sizeof(PackedVelocity) +
           off_.capacity() * sizeof(PackedOffset) + sep0_.capacity() * sizeof(PairSeparation);
  }

 private:
  // Which path a pair model takes with the ledger off (pair_kernel.h).
  enum : std::uint8_t { kScalar, kVecHm, kVecEpsd };
  static std::uint8_t VectorKind(const PairModel& pm) {
    if (pm.num_effects == 0) return kVecHm;
    const EffectBinding& b = pm.effects[0];
    if (pm.num_effects == 1 && !pm.has_normal_law && b.kernel == EffectKernel::kRollingEpsd &&
        b.state_offset == 0) {
      return kVecEpsd;
    }
    return kScalar;
  }
  // Compute's loop, with the active zone's tests compiled in (kZone) or out, and the distance
  // test in double or (kMixed) from the float offsets.
  template <bool kEnergy, bool kZone, bool kMixed>
  std::size_t Loop(ParticleArrays& p, const MaterialTable& mt, const SimulationOptions& options,
                   double dt, double range_pad, int threads, NeighborList* nl, ActiveZone* zone,
                   EnergyLedger* ledger);
  std::vector<PackedPosition> pos_;
  std::vector<PackedVelocity> vel_;
  std::vector<PackedOffset> off_;
  std::vector<PairSeparation> sep0_;  // Per listed pair (kMixed).
  bool mixed_ = false;
  // Thread ranges over the owners, balanced by the time each thread took last step (a settled
  // bed sorted by cell has its dense, floor-touching layers at the low indices, so equal counts
  // leave one thread waiting).
  LoopSplit split_;
  std::vector<std::uint8_t> vec_kind_;  // Per material pair (a * nm + b): kScalar, kVecHm, ...
};

}  // namespace soilbin::dem::internal

#endif  // SOILBIN_DEM_SRC_PAIR_FORCES_H_
