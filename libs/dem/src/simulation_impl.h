// Internal state of the engine: neighbour lists with contact histories, cells, geometry
// contacts and energy accumulators. See simulation.h for the contract.
#ifndef SOILBIN_DEM_SRC_SIMULATION_IMPL_H_
#define SOILBIN_DEM_SRC_SIMULATION_IMPL_H_

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "contact_law.h"
#include "soilbin/dem/simulation.h"

namespace soilbin::dem {

inline constexpr int kMaxWallContacts = 8;   // Geometry contacts per particle.
inline constexpr int kMaxActiveEffects = 4;  // Distinct effects tracked in the energy budget.
inline constexpr int kChunk = 256;           // Particles per deterministic reduction chunk.
inline constexpr int kMaxMeshCandidates = 32;

struct WallSlot {
  std::uint64_t key = 0;  // geometry << 40 | feature << 32 | feature index.
  internal::ContactState state;
};

// What the pair loop reads of a neighbour j, packed (one or two cache lines instead of eleven
// arrays): position and radius for every listed pair, velocities and inverse mass for the
// touching ones. Copies of ParticleArrays, refreshed by the drift (Advance) and at each
// neighbour build (after a re-sort).
struct alignas(32) PackedPosition {
  double x, y, z, r;
};
struct alignas(64) PackedVelocity {
  double vx, vy, vz, wx, wy, wz, inv_mass, unused;
};

// Contiguous ranges of a parallel loop's items, one per thread, moved after every pass so that
// each thread's share of the measured time is equal: the time of each range is spread evenly
// over its items, the boundaries put where the cumulative time reaches t/T of the total, and
// half of that move made (damped against timing noise, e.g. a core shared with another job).
class LoopSplit {
 public:
  // Serial, before the loop: n items over `threads` threads (an even split when either changed).
  void Prepare(std::size_t n, int threads);
  // This thread's range (an even split if the runtime gave another thread count than prepared).
  std::pair<std::size_t, std::size_t> Range(int thread, int threads) const;
  // Records the seconds `thread` spent on its range this pass.
  void Record(int thread, double seconds) {
    if (static_cast<std::size_t>(thread) < seconds_.size()) seconds_[thread] = seconds;
  }
  // Serial, after the loop: moves the boundaries.
  void Rebalance();

 private:
  std::vector<std::size_t> bounds_, next_;  // next_: Rebalance's scratch (no allocation per step).
  std::vector<double> seconds_;
};

struct Simulation::Impl {
  std::vector<PackedPosition> pk_pos;
  std::vector<PackedVelocity> pk_vel;
  // Refreshes particle i's packed copies from the arrays.
  void Pack(const ParticleArrays& p, std::size_t i) {
    pk_pos[i] = {p.x[i], p.y[i], p.z[i], p.radius[i]};
    pk_vel[i] = {p.vx[i], p.vy[i], p.vz[i], p.wx[i], p.wy[i], p.wz[i], p.inv_mass[i], 0.0};
  }
  // Verlet half list: pairs (i, j) with id[i] < id[j], listed under i, within r_i + r_j + cut.
  std::vector<std::uint32_t> nl_offset;
  std::vector<std::uint32_t> nl_j;
  std::vector<std::int64_t> nl_jid;
  std::vector<internal::ContactState> nl_state;
  // Effect state per pair, eff_stride doubles per slot (the most any pair model of the table
  // needs; 0 without effects, then empty): nl_eff[eff_stride k ...].
  int eff_stride = 0;
  std::vector<double> nl_eff;
  std::vector<std::uint8_t> nl_touch;  // 0: none, 1: interacting, 2: overlapping.
  // Energy history per pair (empty without track_energy).
  std::vector<internal::ContactEnergyState> nl_energy;
  // Reverse lists: the slots in which a particle is j, at rev_offset[j] .. rev_offset[j + 1];
  // slot k writes what j receives (-force, torque on j) to rev_buf[6 rev_pos[k]] (zeros while
  // the pair does not act), and whether it acts (0 no, 1 interacting, 2 overlapping) to
  // rev_touch[rev_pos[k]].
  std::vector<std::uint32_t> rev_offset, rev_pos;
  std::vector<double> rev_buf;
  std::vector<std::uint8_t> rev_touch;
  // Positions at the last build, and geometry (plane and mesh) displacements then.
  std::vector<double> xr, yr, zr;
  std::vector<Eigen::Vector3d> mesh_disp_build;
  // Triangle candidates per particle: geometry << 32 | triangle.
  std::vector<std::uint32_t> tri_offset;
  std::vector<std::uint64_t> tri_entry;
  // 1 where a particle may touch geometry before the next neighbour build.
  std::vector<std::uint8_t> near_geom;
  // Geometry contacts (history) per particle.
  std::vector<WallSlot> wall;
  std::vector<double> wall_eff;  // Effect state parallel to wall, eff_stride doubles per slot.
  std::vector<std::uint8_t> wall_count;
  std::vector<internal::ContactEnergyState> wall_energy;  // Parallel to wall (track_energy only).
  // Energy accumulators per particle.
  std::vector<double> acc_damp, acc_fric, acc_wgeom, acc_eff;  // acc_eff: N x kMaxActiveEffects.
  std::vector<double> st_norm, st_tang, st_eff;                // Stored now.
  std::vector<int> eff_slot;  // Catalogue index -> energy slot (or -1).
  int num_active = 0;
  // Cells.
  Eigen::Vector3d cell_min = Eigen::Vector3d::Zero();
  double cell = 0;
  int nx = 1, ny = 1, nz = 1;
  std::vector<std::uint32_t> cell_start, cell_list, cell_of;
  double skin = 0, r_max = 0;
  // Largest InteractionRange of the enabled effects at r_max (m): widens the neighbour list and
  // the geometry search so contacts acting before touching are found and kept; 0 without them.
  double range_pad = 0;
  std::int64_t last_sort_step = -1;
  std::vector<double> chunk_loads;  // chunks x geometries x 8 (force, torque, count, work).
  // Per geometry, this step: displacement at t and velocity at t − dt/2 (kept to reuse the
  // storage across steps).
  std::vector<Eigen::Vector3d> geom_disp, geom_vel;
  std::vector<std::uint32_t> perm;
  std::vector<int> plane_ids, mesh_ids;
  // Thread ranges of the two heavy particle loops, balanced by the time each thread took last
  // step (a settled bed sorted by cell has its dense, floor-touching layers at the low indices,
  // so equal particle counts leave one thread waiting at every step's barriers). Every
  // particle's result is its own (the geometry loads are reduced per chunk, in chunk order), so
  // where the ranges fall changes no bit of the output.
  LoopSplit pair_split;   // Over particles: the pair loop.
  LoopSplit chunk_split;  // Over chunks of kChunk particles: the gather, geometry and kick loop.
  // Active zone (SimulationOptions::active_zone): 1 where a particle is frozen; `wake` marks the
  // frozen particles a moving one touched this step (set by the pair loop, any thread, as a set:
  // relaxed atomic stores of 1), applied and cleared at the end of the step by UpdateZone.
  std::vector<std::uint8_t> frozen, wake;
  std::size_t num_frozen = 0;
  // True while the active zone is on and something is frozen (the loops' frozen tests).
  bool ZoneActive(const Simulation* s) const {
    return s->options().active_zone.enabled && num_frozen > 0;
  }
  // End of a step: contact wakes; every `interval` steps (check) also the freeze and the wake by
  // distance to the moving meshes.
  void UpdateZone(Simulation* s, bool check);

  Status Setup(Simulation* s);
  Status BuildNeighbors(Simulation* s, bool sort);
  // Pair forces, then per particle (in fixed chunks): what it received as j, its geometry
  // contacts and, with kick > 0, the half kick v += kick F / m (the second half of Advance).
  void ComputeForces(Simulation* s, bool accumulate, double kick = 0.0);
  template <bool kEnergy>
  void PairForces(Simulation* s);
  // The energy history of pair slot k (nullptr without energy tracking).
  template <bool kEnergy>
  internal::ContactEnergyState* EnergySlot(std::size_t k) {
    if constexpr (kEnergy) {
      return &nl_energy[k];
    } else {
      (void)k;
      return nullptr;
    }
  }
  // The effect state of pair slot k (nullptr without effects in the table).
  double* EffectState(std::size_t k) {
    return eff_stride > 0 ? &nl_eff[k * static_cast<std::size_t>(eff_stride)] : nullptr;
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
  void ReleasePair(std::size_t k, double* friction_loss) {
    ClearPair(k);
    if constexpr (kEnergy) {
      *friction_loss += nl_energy[k].e_tang;
      nl_energy[k].Clear();
    } else {
      (void)friction_loss;
    }
  }
  template <bool kEnergy>
  void GeometryForces(Simulation* s, double kick);
  template <bool kEnergy>
  void GeometryContacts(Simulation* s, std::size_t i, const std::vector<Eigen::Vector3d>& disp,
                        const std::vector<Eigen::Vector3d>& vel, double* loads);
  // Adds what particle i received as j (contiguous, in list order) to its own sum.
  void GatherReverse(ParticleArrays& p, std::size_t i) {
    const std::uint32_t rb = rev_offset[i], re = rev_offset[i + 1];
    if (rb == re) return;
    double fx = p.fx[i], fy = p.fy[i], fz = p.fz[i], tx = p.tx[i], ty = p.ty[i], tz = p.tz[i];
    int c = p.contacts[i];
    // Slots of pairs that do not act hold zeros (PairForces clears them), and adding +0 changes
    // no sum here (none of them is -0: each starts from +0), so no branch on rev_touch, which
    // would be mispredicted about every other slot.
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
  Status Advance(Simulation* s);
  Status CheckHealth(Simulation* s);
  EnergyBudget Energy(const Simulation* s) const;
  std::size_t Bytes(const Simulation* s) const;
  void Permute(Simulation* s, const std::vector<std::uint32_t>& order);
};

}  // namespace soilbin::dem

#endif  // SOILBIN_DEM_SRC_SIMULATION_IMPL_H_
