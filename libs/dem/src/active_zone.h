// The active zone's state (SimulationOptions::active_zone; docs/dem-engine.md "Active zone"):
// which particles are frozen, and which frozen ones a moving particle touched this step.
//
// Contract: while Active, the integrator skips frozen particles, the pair loop skips pairs of two
// frozen particles and marks in `wake` (relaxed atomic stores of 1, any thread: a set, so the
// order of the stores does not matter) the frozen particles touched by one faster than the rest
// speed; Update, at the end of the step, wakes them and, every `interval` steps, freezes the
// particles at rest away from the moving meshes and wakes those the meshes came near.
#ifndef SOILBIN_DEM_SRC_ACTIVE_ZONE_H_
#define SOILBIN_DEM_SRC_ACTIVE_ZONE_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "soilbin/dem/geometry.h"
#include "soilbin/dem/simulation.h"

namespace soilbin::dem::internal {

class PairForces;

class ActiveZone {
 public:
  void Setup(std::size_t n) {
    frozen.assign(n, 0);
    wake.assign(n, 0);
    num_frozen = 0;
  }
  // True while the active zone is on and something is frozen (the loops' frozen tests).
  bool Active(const SimulationOptions& o) const { return o.active_zone.enabled && num_frozen > 0; }
  void Permute(const std::vector<std::uint32_t>& order);
  // End of a step at `time`: contact wakes; with `check` also the freeze and the wake by distance
  // to the moving meshes (mesh_ids). A particle frozen here is stopped and its packed velocity
  // record refreshed (pairs; its position record is unchanged, as it is). Updates the frozen counts
  // in stats.
  void Update(ParticleArrays& p, const SimulationOptions& options,
              const std::vector<Geometry>& geometries, const std::vector<int>& mesh_ids,
              double time, double dt, bool check, PairForces* pairs, SimulationStats* stats);
  std::size_t Bytes() const { return frozen.capacity() + wake.capacity(); }

  std::vector<std::uint8_t> frozen, wake;  // Per particle; frozen is checkpointed.
  std::size_t num_frozen = 0;
};

}  // namespace soilbin::dem::internal

#endif  // SOILBIN_DEM_SRC_ACTIVE_ZONE_H_
