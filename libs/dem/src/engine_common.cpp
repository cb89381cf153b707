// The balanced loop split (engine_common.h).
#include "engine_common.h"

#include <cmath>

namespace soilbin::dem::internal {

void LoopSplit::Prepare(std::size_t n, int threads) {
  const std::size_t nt = static_cast<std::size_t>(std::max(1, threads));
  if (bounds_.size() == nt + 1 && bounds_.back() == n) return;
  bounds_.resize(nt + 1);
  for (std::size_t k = 0; k <= nt; ++k) bounds_[k] = n * k / nt;
  seconds_.assign(nt, 0.0);
}

std::pair<std::size_t, std::size_t> LoopSplit::Range(int thread, int threads) const {
  const std::size_t t = static_cast<std::size_t>(thread), nt = static_cast<std::size_t>(threads);
  if (bounds_.size() == nt + 1) return {bounds_[t], bounds_[t + 1]};
  const std::size_t n = bounds_.empty() ? 0 : bounds_.back();
  return {n * t / nt, n * (t + 1) / nt};
}

void LoopSplit::Rebalance() {
  const std::size_t nt = seconds_.size();
  if (nt < 2 || bounds_.size() != nt + 1) return;
  double total = 0;
  for (double x : seconds_) total += x;
  if (!(total > 0)) return;
  std::vector<std::size_t>& next = next_;
  next = bounds_;  // Same size after the first pass: no allocation.
  std::size_t r = 0;
  double before = 0;  // Time of ranges 0 .. r - 1.
  for (std::size_t k = 1; k < nt; ++k) {
    const double goal = total * static_cast<double>(k) / static_cast<double>(nt);
    while (r + 1 < nt && before + seconds_[r] < goal) before += seconds_[r++];
    const double span = static_cast<double>(bounds_[r + 1] - bounds_[r]);
    const double frac = seconds_[r] > 0 ? std::clamp((goal - before) / seconds_[r], 0.0, 1.0) : 0.5;
    const double target = static_cast<double>(bounds_[r]) + frac * span;
    next[k] =
        static_cast<std::size_t>(std::llround(0.5 * (static_cast<double>(bounds_[k]) + target)));
  }
  for (std::size_t k = 1; k < nt; ++k) next[k] = std::clamp(next[k], next[k - 1], bounds_.back());
  bounds_.swap(next);
}

}  // namespace soilbin::dem::internal
