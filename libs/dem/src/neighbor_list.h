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
// - Scatter chunks: the particles in runs of `scatter_chunk` indices (SimulationOptions; fixed,
//   whatever the thread count; the pair loop's threads take whole chunks). A pair whose i and j are
//   in the same chunk is *local*: the pair loop adds j's side to local_sums[j] (only the chunk's
//   thread writes it). A pair across two chunks goes through the reverse lists: it writes j's side
//   to rev_buf[6 rev_pos[k]] (zeros while it does not act). GatherReverse adds to i's own sum its
//   local sums (and clears them for the next step), then its reverse slots in list order; so
//   every particle's force is summed in a fixed order, whatever the thread count.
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

// rev_pos of a local pair: it has no reverse slot.
inline constexpr std::uint32_t kLocalPair = 0xffffffffu;
// What a particle received as j from its chunk's local pairs this step (one cache line; zero
// between steps).
struct alignas(64) LocalSums {
  double fx = 0, fy = 0, fz = 0, tx = 0, ty = 0, tz = 0;
  std::int64_t contacts = 0;
};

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
  // The reverse lists of the current half list for scatter chunks of `chunk` particles, the
  // reverse buffers and local sums cleared.
  void BuildReverse(std::size_t n, std::uint32_t chunk);
  // The reverse lists a half list of n particles gives with scatter chunks of `chunk` (the
  // cross-chunk slots counted per j, filled in list order; kLocalPair for a local pair):
  // BuildReverse's, and what a checkpoint's stored lists are checked against.
  static void ReverseLists(std::size_t n, std::uint32_t chunk,
                           const std::vector<std::uint32_t>& offset,
                           const std::vector<std::uint32_t>& j,
                           std::vector<std::uint32_t>* rev_offset,
                           std::vector<std::uint32_t>* rev_pos);
  // The chunk size of the current reverse lists.
  std::uint32_t scatter_chunk() const { return scatter_chunk_; }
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
  // Adds what particle i received as j to its own sum: its local sums (then cleared), then its
  // reverse slots (contiguous, in list order).
  [[gnu::always_inline]] void GatherReverse(ParticleArrays& p, std::size_t i) {
    LocalSums& l = local_sums[i];
    double fx = p.fx[i] + l.fx, fy = p.fy[i] + l.fy, fz = p.fz[i] + l.fz, tx = p.tx[i] + l.tx,
           ty = p.ty[i] + l.ty, tz = p.tz[i] + l.tz;
    int c = p.contacts[i] + static_cast<int>(l.contacts);
    l = LocalSums();
    const std::uint32_t rb = rev_offset[i], re = rev_offset[i + 1];
    // Slots of pairs that do not act hold zeros (the pair loop clears them), and adding +0
    // changes no sum here (none of them is -0: each starts from +0), so no branch on rev_touch,
    // which would be mispredicted about every other slot.
    const double* b = rev_buf.data() + 6 * static_cast<std::size_t>(rb);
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
  // Reverse lists: the cross-chunk slots in which a particle is j, at rev_offset[j] ..
  // rev_offset[j + 1]; such a slot k writes what j receives (-force, torque on j) to
  // rev_buf[6 rev_pos[k]] and whether it acts to rev_touch[rev_pos[k]] (rev_pos[k] = kLocalPair
  // for a local pair). Offsets and positions checkpointed; buffers rebuilt.
  std::vector<std::uint32_t> rev_offset, rev_pos;
  std::vector<double> rev_buf;
  std::vector<std::uint8_t> rev_touch;
  // Per particle (not checkpointed: zero between steps).
  std::vector<LocalSums> local_sums;
  // Positions at the last build (checkpointed).
  std::vector<double> xr, yr, zr;
  std::int64_t last_sort_step = -1;

 private:
  std::uint32_t scatter_chunk_ = 1;
  // Cells of the last build: origin, size, counts, per particle its cell (c = (z ny + y) nx + x),
  // per cell its rank in the sort order (bricks of kBrick^3 cells, x fastest, then the cells of
  // a brick, x fastest) and its particles (cell_start[rank[c]] .. cell_start[rank[c] + 1] in
  // cell_list).
  static constexpr int kBrick = 4;
  Eigen::Vector3d cell_min_ = Eigen::Vector3d::Zero();
  double cell_ = 0;
  int nx_ = 1, ny_ = 1, nz_ = 1;
  std::vector<std::uint32_t> cell_start_, cell_list_, cell_of_, cell_rank_;
  std::vector<std::uint32_t> perm_;
};

}  // namespace soilbin::dem::internal

#endif  // SOILBIN_DEM_SRC_NEIGHBOR_LIST_H_
