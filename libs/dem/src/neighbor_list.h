// The neighbour list (docs/dem-engine.md "Neighbour list"): cells, the Verlet half list with each
// pair's contact history, and the reverse lists through which j receives its side of a pair.
//
// Contract:
// - Bin sorts the particles into cells of at least 2 r_max + skin + range_pad (coarser when the
//   box is sparse) by a stable counting sort, after checking every particle is inside the domain.
// - Order gives the particle order of this build: identity, or (sort) the cell order, which the
//   caller applies to every per-particle array (Simulation::Impl::Permute).
// - BuildPairs lists the pairs (i, j) with id[i] < id[j] within r_i + r_j + skin + range_pad
//   under i, in cell-scan order, and carries each pair's history (spring, effect state, touch
//   flag, energy) over from the previous list by j's id; BuildReverse derives the reverse lists.
//   The lists depend on positions and ids only, never on the thread count.
// - Until the next build, no particle moves more than skin / 2 from its reference position
//   (xr, yr, zr: where it was at this build); the integrator checks that and asks for a build.
// - The pair loop (pair_forces.h) writes a pair's result on i directly and j's side to
//   rev_buf[6 rev_pos[k]] (zeros while it does not act); GatherReverse adds them to j in list
//   order, so every particle's sum is in a fixed order.
#ifndef SOILBIN_DEM_SRC_NEIGHBOR_LIST_H_
#define SOILBIN_DEM_SRC_NEIGHBOR_LIST_H_

#include <Eigen/Core>
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "contact_law.h"
#include "energy_ledger.h"
#include "engine_common.h"
#include "soilbin/core/status.h"
#include "soilbin/dem/simulation.h"

namespace soilbin::dem::internal {

class NeighborList {
 public:
  // Checks that every particle is finite and inside [domain_min, domain_max] (an error naming
  // the step and the particle) and bins the particles into cells.
  Status Bin(const ParticleArrays& p, const SimulationOptions& options, std::int64_t step,
             const ContactReach& reach);
  // The particle order of this build (new particle k is old particle order[k]): identity, or
  // with `sort` the cell order (then cells are renumbered to it).
  const std::vector<std::uint32_t>& Order(bool sort);
  // The half list with histories carried over from the previous list (see the contract).
  void BuildPairs(const ParticleArrays& p, const ContactReach& reach, bool track_energy,
                  int threads);
  // The reverse lists of the current half list, and the reverse buffers cleared.
  void BuildReverse(std::size_t n);
  // Reference positions for the skin test: the positions now.
  void SetReference(const ParticleArrays& p) {
    xr = p.x;
    yr = p.y;
    zr = p.z;
  }

  // The effect state of pair slot k (nullptr without effects in the table).
  double* EffectState(std::size_t k) {
    return eff_stride > 0 ? &nl_eff[k * static_cast<std::size_t>(eff_stride)] : nullptr;
  }
  // The energy history of pair slot k (nullptr without energy tracking).
  template <bool kEnergy>
  ContactEnergyState* EnergySlot(std::size_t k) {
    if constexpr (kEnergy) {
      return &nl_energy[k];
    } else {
      (void)k;
      return nullptr;
    }
  }
  // Clears the history (spring and effect state) of pair slot k.
  void ClearPair(std::size_t k) {
    nl_state[k].Clear();
    if (eff_stride > 0) {
      std::fill_n(nl_eff.begin() + static_cast<std::ptrdiff_t>(k * eff_stride), eff_stride, 0.0);
    }
  }
  // A pair stops interacting: the energy left in its tangential spring is released (booked as
  // friction loss) and its history cleared.
  template <bool kEnergy>
  void ReleasePair(std::size_t k, EnergyLedger::Tally* t) {
    ClearPair(k);
    if constexpr (kEnergy) {
      t->fric += nl_energy[k].e_tang;
      nl_energy[k].Clear();
    } else {
      (void)t;
    }
  }
  // Adds what particle i received as j (contiguous, in list order) to its own sum.
  void GatherReverse(ParticleArrays& p, std::size_t i) const {
    const std::uint32_t rb = rev_offset[i], re = rev_offset[i + 1];
    if (rb == re) return;
    double fx = p.fx[i], fy = p.fy[i], fz = p.fz[i], tx = p.tx[i], ty = p.ty[i], tz = p.tz[i];
    int c = p.contacts[i];
    // Slots of pairs that do not act hold zeros (the pair loop clears them), and adding +0
    // changes no sum here (none of them is -0: each starts from +0), so no branch on rev_touch,
    // which would be mispredicted about every other slot.
    const double* b = &rev_buf[6 * static_cast<std::size_t>(rb)];
    for (std::uint32_t r = rb; r < re; ++r, b += 6) {
      fx += b[0];
      fy += b[1];
      fz += b[2];
      tx += b[3];
      ty += b[4];
      tz += b[5];
      c += rev_touch[r] == 2;
    }
    p.fx[i] = fx;
    p.fy[i] = fy;
    p.fz[i] = fz;
    p.tx[i] = tx;
    p.ty[i] = ty;
    p.tz[i] = tz;
    p.contacts[i] = c;
  }
  std::size_t Bytes() const;

  // Verlet half list: pairs (i, j) with id[i] < id[j], listed under i at nl_offset[i] ..
  // nl_offset[i + 1]; j's index and id, the base law's history, the effect state (eff_stride
  // doubles per slot), the touch flag (0: none, 1: interacting, 2: overlapping) and the energy
  // history (empty without track_energy). Checkpointed.
  std::vector<std::uint32_t> nl_offset;
  std::vector<std::uint32_t> nl_j;
  std::vector<std::int64_t> nl_jid;
  std::vector<ContactState> nl_state;
  int eff_stride = 0;
  std::vector<double> nl_eff;
  std::vector<std::uint8_t> nl_touch;
  std::vector<ContactEnergyState> nl_energy;
  // Reverse lists: the slots in which a particle is j, at rev_offset[j] .. rev_offset[j + 1];
  // slot k writes what j receives (-force, torque on j) to rev_buf[6 rev_pos[k]] and whether it
  // acts to rev_touch[rev_pos[k]]. Offsets and positions checkpointed; buffers rebuilt.
  std::vector<std::uint32_t> rev_offset, rev_pos;
  std::vector<double> rev_buf;
  std::vector<std::uint8_t> rev_touch;
  // Positions at the last build (checkpointed).
  std::vector<double> xr, yr, zr;
  std::int64_t last_sort_step = -1;

 private:
  // Cells of the last build: origin, size, counts, per cell its particles (cell_start[c] ..
  // cell_start[c + 1] in cell_list), per particle its cell.
  Eigen::Vector3d cell_min_ = Eigen::Vector3d::Zero();
  double cell_ = 0;
  int nx_ = 1, ny_ = 1, nz_ = 1;
  std::vector<std::uint32_t> cell_start_, cell_list_, cell_of_;
  std::vector<std::uint32_t> perm_;
};

}  // namespace soilbin::dem::internal

#endif  // SOILBIN_DEM_SRC_NEIGHBOR_LIST_H_
