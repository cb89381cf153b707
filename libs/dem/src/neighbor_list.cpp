// The neighbour list: cells, the Verlet half list with history carry-over, reverse lists
// (neighbor_list.h).
#include "neighbor_list.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace soilbin::dem::internal {

Status NeighborList::Bin(const ParticleArrays& p, const SimulationOptions& options,
                         std::int64_t step, const ContactReach& reach) {
  const std::size_t n = p.size();
  const Eigen::Vector3d& dmin = options.domain_min;
  const Eigen::Vector3d& dmax = options.domain_max;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d x(p.x[i], p.y[i], p.z[i]);
    if (!x.allFinite() || (x.array() < dmin.array()).any() || (x.array() > dmax.array()).any()) {
      return DataError(fmt::format(
          "step {}: particle {} at ({:.4g}, {:.4g}, {:.4g}) m left the domain [({}, {}, {}), ({}, "
          "{}, {})]",
          step, p.id[i], x.x(), x.y(), x.z(), dmin.x(), dmin.y(), dmin.z(), dmax.x(), dmax.y(),
          dmax.z()));
    }
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  if (n == 0) lo = hi = Eigen::Vector3d::Zero();
  // Cells at least as large as the largest interaction distance; coarser if the box is sparse.
  cell_ = 2.0 * reach.r_max + reach.skin + reach.range_pad;
  cell_min_ = lo - Eigen::Vector3d::Constant(1e-9);
  const Eigen::Vector3d ext = hi - cell_min_ + Eigen::Vector3d::Constant(1e-9);
  auto dims = [&](double h) {
    nx_ = std::max(1, static_cast<int>(std::ceil(ext.x() / h)));
    ny_ = std::max(1, static_cast<int>(std::ceil(ext.y() / h)));
    nz_ = std::max(1, static_cast<int>(std::ceil(ext.z() / h)));
  };
  dims(cell_);
  while (static_cast<double>(nx_) * ny_ * nz_ > 4.0 * static_cast<double>(n) + 64.0) {
    cell_ *= 1.26;
    dims(cell_);
  }
  const std::size_t ncell = static_cast<std::size_t>(nx_) * ny_ * nz_;
  cell_of_.resize(n);
  auto cell_index = [&](std::size_t i) {
    const int cx = std::min(nx_ - 1, static_cast<int>((p.x[i] - cell_min_.x()) / cell_));
    const int cy = std::min(ny_ - 1, static_cast<int>((p.y[i] - cell_min_.y()) / cell_));
    const int cz = std::min(nz_ - 1, static_cast<int>((p.z[i] - cell_min_.z()) / cell_));
    return static_cast<std::uint32_t>((static_cast<std::size_t>(cz) * ny_ + cy) * nx_ + cx);
  };
  for (std::size_t i = 0; i < n; ++i) cell_of_[i] = cell_index(i);
  // The cells' sort order: brick by brick, so that a run of particle indices (a scatter chunk of
  // the pair loop, neighbor_list.h) is a compact block of the bed rather than a few rows of one
  // layer of cells, and most of its pairs stay inside it.
  cell_rank_.resize(ncell);
  {
    std::uint32_t r = 0;
    for (int bz = 0; bz < nz_; bz += kBrick) {
      for (int by = 0; by < ny_; by += kBrick) {
        for (int bx = 0; bx < nx_; bx += kBrick) {
          for (int z = bz; z < std::min(nz_, bz + kBrick); ++z) {
            for (int y = by; y < std::min(ny_, by + kBrick); ++y) {
              for (int x = bx; x < std::min(nx_, bx + kBrick); ++x) {
                cell_rank_[(static_cast<std::size_t>(z) * ny_ + y) * nx_ + x] = r++;
              }
            }
          }
        }
      }
    }
  }
  // Counting sort of the particles by the cells' rank (stable, so deterministic).
  cell_start_.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_rank_[cell_of_[i]] + 1];
  for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_list_.resize(n);
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      cell_list_[fill[cell_rank_[cell_of_[i]]]++] = static_cast<std::uint32_t>(i);
  }
  return Status::Ok();
}

const std::vector<std::uint32_t>& NeighborList::Order(bool sort) {
  const std::size_t n = cell_of_.size();
  perm_.resize(n);
  for (std::size_t i = 0; i < n; ++i) perm_[i] = static_cast<std::uint32_t>(i);
  if (sort && n > 0) {
    perm_ = cell_list_;  // New particle k is old particle cell_list[k].
    for (std::size_t k = 0; k < n; ++k) cell_list_[k] = static_cast<std::uint32_t>(k);
    ApplyOrder(cell_of_, perm_, 1);
  }
  return perm_;
}

void NeighborList::BuildPairs(const ParticleArrays& p, const ContactReach& reach, bool track_energy,
                              int threads) {
  const std::size_t n = p.size();
  const double skin = reach.skin, range_pad = reach.range_pad;
  // Old lists, indexed by the old order (perm_ maps the new order to it).
  std::vector<std::uint32_t> old_offset;
  std::vector<std::int64_t> old_jid;
  std::vector<ContactState> old_state;
  std::vector<double> old_eff;
  std::vector<std::uint8_t> old_touch;
  std::vector<ContactEnergyState> old_energy;
  const bool energy = track_energy;
  old_energy.swap(nl_energy);
  old_offset.swap(nl_offset);
  old_jid.swap(nl_jid);
  old_state.swap(nl_state);
  old_eff.swap(nl_eff);
  old_touch.swap(nl_touch);
  if (old_offset.size() != n + 1) old_offset.assign(n + 1, 0);
  // Candidate pairs: j in the 27 neighbouring cells with id[j] > id[i], within r_i + r_j + skin.
  nl_offset.assign(n + 1, 0);
  std::vector<std::uint32_t> counts(n, 0);
  const int nx = nx_, ny = ny_, nz = nz_;
  auto scan = [&](std::size_t i, auto&& emit) {
    const std::uint32_t c = cell_of_[i];
    const int cx = static_cast<int>(c % nx), cy = static_cast<int>((c / nx) % ny),
              cz = static_cast<int>(c / (static_cast<std::size_t>(nx) * ny));
    const double xi = p.x[i], yi = p.y[i], zi = p.z[i], ri = p.radius[i];
    const std::int64_t idi = p.id[i];
    for (int dz = -1; dz <= 1; ++dz) {
      const int z = cz + dz;
      if (z < 0 || z >= nz) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int y = cy + dy;
        if (y < 0 || y >= ny) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int x = cx + dx;
          if (x < 0 || x >= nx) continue;
          const std::uint32_t cc = cell_rank_[(static_cast<std::size_t>(z) * ny + y) * nx + x];
          for (std::uint32_t k = cell_start_[cc]; k < cell_start_[cc + 1]; ++k) {
            const std::uint32_t j = cell_list_[k];
            if (p.id[j] <= idi) continue;
            const double ddx = xi - p.x[j], ddy = yi - p.y[j], ddz = zi - p.z[j];
            const double cut = ri + p.radius[j] + skin + range_pad;
            if (ddx * ddx + ddy * ddy + ddz * ddz < cut * cut) emit(j);
          }
        }
      }
    }
  };
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t c = 0;
    scan(i, [&](std::uint32_t) { ++c; });
    counts[i] = c;
  }
  for (std::size_t i = 0; i < n; ++i) nl_offset[i + 1] = nl_offset[i] + counts[i];
  const std::size_t m = nl_offset[n];
  nl_j.resize(m);
  nl_jid.resize(m);
  nl_state.resize(m);
  nl_eff.resize(m * eff_stride);
  nl_touch.resize(m);
  nl_energy.resize(energy ? m : 0);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t k = nl_offset[i];
    scan(i, [&](std::uint32_t j) { nl_j[k++] = j; });
    // Carry each pair's history over from the old list of the same owner (looked up by id).
    const std::uint32_t oi = perm_[i];
    const std::uint32_t ob = old_offset[oi], oe = old_offset[oi + 1];
    for (std::uint32_t s2 = nl_offset[i]; s2 < nl_offset[i + 1]; ++s2) {
      const std::int64_t jid = p.id[nl_j[s2]];
      nl_jid[s2] = jid;
      nl_touch[s2] = 0;
      ClearPair(s2);
      if (energy) nl_energy[s2].Clear();
      for (std::uint32_t o = ob; o < oe; ++o) {
        if (old_jid[o] == jid) {
          nl_state[s2] = old_state[o];
          if (eff_stride > 0) {
            std::copy_n(old_eff.begin() + static_cast<std::ptrdiff_t>(o) * eff_stride, eff_stride,
                        nl_eff.begin() + static_cast<std::ptrdiff_t>(s2) * eff_stride);
          }
          nl_touch[s2] = old_touch[o];
          if (energy && o < old_energy.size()) nl_energy[s2] = old_energy[o];
          break;
        }
      }
    }
  }
}

void NeighborList::ReverseLists(std::size_t n, std::uint32_t chunk,
                                const std::vector<std::uint32_t>& offset,
                                const std::vector<std::uint32_t>& j,
                                std::vector<std::uint32_t>* rev_offset,
                                std::vector<std::uint32_t>* rev_pos) {
  // Serial, fixed order: a cross-chunk slot k's contribution to its j is written at rev_pos[k],
  // so that each particle reads its j-side contributions contiguously, in list order.
  const std::size_t m = offset[n];
  rev_offset->assign(n + 1, 0);
  rev_pos->assign(m, kLocalPair);
  const auto local = [chunk](std::size_t a, std::size_t b) { return a / chunk == b / chunk; };
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t k = offset[i]; k < offset[i + 1]; ++k) {
      if (!local(i, j[k])) ++(*rev_offset)[j[k] + 1];
    }
  }
  for (std::size_t i = 0; i < n; ++i) (*rev_offset)[i + 1] += (*rev_offset)[i];
  std::vector<std::uint32_t> fill(rev_offset->begin(), rev_offset->end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t k = offset[i]; k < offset[i + 1]; ++k) {
      if (!local(i, j[k])) (*rev_pos)[k] = fill[j[k]]++;
    }
  }
}

void NeighborList::BuildReverse(std::size_t n, std::uint32_t chunk) {
  scatter_chunk_ = chunk;
  ReverseLists(n, chunk, nl_offset, nl_j, &rev_offset, &rev_pos);
  rev_buf.assign(6 * static_cast<std::size_t>(rev_offset[n]), 0.0);
  rev_touch.assign(rev_offset[n], 0);
  local_sums.assign(n, LocalSums());
}

std::size_t NeighborList::Bytes() const {
  return nl_offset.capacity() * 4 + nl_j.capacity() * 4 + nl_jid.capacity() * 8 +
         nl_state.capacity() * sizeof(ContactState) + nl_eff.capacity() * 8 + nl_touch.capacity() +
         nl_energy.capacity() * sizeof(ContactEnergyState) + rev_offset.capacity() * 4 +
         rev_pos.capacity() * 4 + rev_buf.capacity() * 8 + rev_touch.capacity() +
         local_sums.capacity() * sizeof(LocalSums) +
         (xr.capacity() + yr.capacity() + zr.capacity()) * 8 +
         (cell_start_.capacity() + cell_list_.capacity() + cell_of_.capacity() +
          cell_rank_.capacity() + perm_.capacity()) *
             4;
}

}  // namespace soilbin::dem::internal
