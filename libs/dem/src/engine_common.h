// What the engine's parts (neighbour list, wall contacts, pair forces, energy ledger,
// integrator, active zone; docs/dem-engine.md "Parts") share: the fixed sizes of their per-particle
// slots, the thread helpers, the permutation of per-particle arrays, and the balanced split of a
// parallel loop. Internal to libs/dem.
#ifndef SOILBIN_DEM_SRC_ENGINE_COMMON_H_
#define SOILBIN_DEM_SRC_ENGINE_COMMON_H_

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "soilbin/dem/simulation.h"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace soilbin::dem::internal {

inline constexpr int kMaxWallContacts = 8;   // Geometry contacts per particle.
inline constexpr int kMaxActiveEffects = 4;  // Distinct effects tracked in the energy budget.
inline constexpr int kChunk = 256;           // Particles per deterministic reduction chunk.
inline constexpr int kMaxMeshCandidates = 32;

// The reach of the contacts, fixed at Setup: the Verlet skin, the largest radius, the largest
// InteractionRange of the enabled effects at that radius (m; 0 without effects acting apart),
// and the doubles of effect state per contact slot (the most any pair model needs; 0 without
// effects).
struct ContactReach {
  double skin = 0, r_max = 0, range_pad = 0;
  int eff_stride = 0;
};

// Threads for a loop over n particles: num_threads (0: all), at least min_particles_per_thread
// particles each.
inline int Threads(const SimulationOptions& o, std::size_t n) {
#ifdef _OPENMP
  const int want = o.num_threads > 0 ? o.num_threads : omp_get_max_threads();
  const std::size_t per = static_cast<std::size_t>(std::max(1, o.min_particles_per_thread));
  return static_cast<int>(std::clamp<std::size_t>(n / per, 1, static_cast<std::size_t>(want)));
#else
  (void)o;
  (void)n;
  return 1;
#endif
}

inline int ThreadId() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}

inline int NumThreads() {
#ifdef _OPENMP
  return omp_get_num_threads();
#else
  return 1;
#endif
}

inline double WallSeconds() {
#ifdef _OPENMP
  return omp_get_wtime();
#else
  return 0.0;
#endif
}

// v[stride i ...] <- v[stride order[i] ...]: reorders a per-particle array (stride values per
// particle) into the new particle order.
template <typename T>
void ApplyOrder(std::vector<T>& v, const std::vector<std::uint32_t>& order, std::size_t stride) {
  std::vector<T> out(v.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    std::copy_n(v.begin() + order[i] * stride, stride, out.begin() + i * stride);
  }
  v.swap(out);
}

// Contiguous ranges of a parallel loop's items, one per thread, moved after every pass so that
// each thread's share of the measured time is equal: the time of each range is spread evenly
// over its items, the boundaries put where the cumulative time reaches t/T of the total, and
// half of that move made (damped against timing noise, e.g. a core shared with another job).
// Where the boundaries fall never changes a result: every loop split this way writes each
// item's result to that item alone.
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

}  // namespace soilbin::dem::internal

#endif  // SOILBIN_DEM_SRC_ENGINE_COMMON_H_
