// A worker pool for batches of independent items (frames, runs).
#ifndef SOILBIN_CORE_PARALLEL_H_
#define SOILBIN_CORE_PARALLEL_H_

#include <cstddef>
#include <functional>

namespace soilbin {

// Calls fn(i) once for every i in [0, n) on min(jobs, n) threads, handing out the indices in
// increasing order as threads come free; returns when all are done. With jobs <= 1 or n <= 1
// everything runs on the calling thread, in order. fn must be safe to call concurrently for
// different i: each call writes only its own slot, so the results do not depend on the timing.
void ParallelFor(std::size_t n, int jobs, const std::function<void(std::size_t)>& fn);

}  // namespace soilbin

#endif  // SOILBIN_CORE_PARALLEL_H_
