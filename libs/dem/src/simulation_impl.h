// The engine behind Simulation (simulation.h for the contract): its parts, each with its own
// state and a header stating its contract (docs/dem-engine.md "Parts"), and the step that runs
// them in order:
//   neighbor_list.h     cells, Verlet half list with pair histories, reverse lists
//   wall_contacts.h     plane and mesh contacts with histories, mesh candidates, geometry loads
//   pair_forces.h       the contact law over the half list (packed particle copies)
//   energy_ledger.h     per-particle stored and dissipated energy (track_energy)
//   integrator.h        velocity-Verlet kick and drift, the rebuild test
//   active_zone.h       frozen particles and their wakes
// One step (Advance): kick + drift; a neighbour build when the skin test asks for one (then a
// re-sort every sort_interval steps: all parts permute their per-particle state together); the
// pair forces; one pass per particle in fixed chunks gathering its reverse contributions, its
// wall contacts and the second half kick; the active zone's update.
#ifndef SOILBIN_DEM_SRC_SIMULATION_IMPL_H_
#define SOILBIN_DEM_SRC_SIMULATION_IMPL_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "active_zone.h"
#include "energy_ledger.h"
#include "engine_common.h"
#include "neighbor_list.h"
#include "pair_forces.h"
#include "soilbin/dem/simulation.h"
#include "wall_contacts.h"

namespace soilbin::dem {

struct Simulation::Impl {
  internal::ContactReach reach;
  internal::NeighborList neighbors;
  internal::WallContacts walls;
  internal::PairForces pairs;
  internal::EnergyLedger ledger;
  internal::ActiveZone zone;
  // Thread ranges of the per-particle pass over chunks of kChunk particles (gather, wall
  // contacts, kick), balanced like the pair loop's. The geometry loads are reduced per chunk, in
  // chunk order, so where the ranges fall changes no bit of the output.
  internal::LoopSplit chunk_split;

  Status Setup(Simulation* s);
  Status BuildNeighbors(Simulation* s, bool sort);
  // Pair forces, then per particle (in fixed chunks): what it received as j, its geometry
  // contacts and, with kick > 0, the half kick v += kick F / m (the second half of Advance).
  void ComputeForces(Simulation* s, bool accumulate, double kick = 0.0);
  template <bool kEnergy>
  void ParticlePass(Simulation* s, double kick);
  Status Advance(Simulation* s);
  Status CheckHealth(Simulation* s);
  EnergyBudget Energy(const Simulation* s) const;
  std::size_t Bytes(const Simulation* s) const;
  // Every per-particle array of the particles and the parts into the new order.
  void Permute(Simulation* s, const std::vector<std::uint32_t>& order);
};

}  // namespace soilbin::dem

#endif  // SOILBIN_DEM_SRC_SIMULATION_IMPL_H_
