// The engine's inner loops: neighbour search, pair and geometry forces, integration, health.
#include "simulation_impl.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <utility>

#include "contact_law.h"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace soilbin::dem {

using internal::ContactEnergyOut;
using internal::ContactInput;
using internal::ContactOut;
using internal::ContactState;

namespace {

template <typename T>
void ApplyOrder(std::vector<T>& v, const std::vector<std::uint32_t>& order, std::size_t stride) {
  std::vector<T> out(v.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    std::copy_n(v.begin() + order[i] * stride, stride, out.begin() + i * stride);
  }
  v.swap(out);
}

int Threads(const SimulationOptions& o, std::size_t n) {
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

int ThreadId() {
#ifdef _OPENMP
  return omp_get_thread_num();
#else
  return 0;
#endif
}

int NumThreads() {
#ifdef _OPENMP
  return omp_get_num_threads();
#else
  return 1;
#endif
}

double WallSeconds() {
#ifdef _OPENMP
  return omp_get_wtime();
#else
  return 0.0;
#endif
}

// v += h (F/m + g), omega += h T/I: half a velocity-Verlet kick of particle i.
inline void HalfKick(ParticleArrays& p, std::size_t i, double h, double gx, double gy, double gz) {
  const double im = p.inv_mass[i], ii = p.inv_inertia[i];
  p.vx[i] += h * (p.fx[i] * im + gx);
  p.vy[i] += h * (p.fy[i] * im + gy);
  p.vz[i] += h * (p.fz[i] * im + gz);
  p.wx[i] += h * p.tx[i] * ii;
  p.wy[i] += h * p.ty[i] * ii;
  p.wz[i] += h * p.tz[i] * ii;
}

inline std::uint64_t WallKey(int geometry, MeshFeature f, int index) {
  return (static_cast<std::uint64_t>(geometry) << 40) |
         (static_cast<std::uint64_t>(static_cast<int>(f)) << 32) |
         static_cast<std::uint64_t>(index);
}

}  // namespace

Status Simulation::Impl::Setup(Simulation* s) {
  const std::size_t n = s->p_.size();
  r_max = 0;
  double r_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    r_max = std::max(r_max, s->p_.radius[i]);
    r_min = std::min(r_min, s->p_.radius[i]);
  }
  skin = s->options_.skin > 0 ? s->options_.skin : (n > 0 ? 0.6 * r_min : 1e-3);
  range_pad = 0;
  {
    // Effects acting before touching: the largest range at the largest radius, particle-particle
    // and particle-geometry.
    ContactFrame pp, pg;
    pp.n = pg.n = Eigen::Vector3d::UnitZ();
    pp.omega_rel = pg.omega_rel = Eigen::Vector3d::Zero();
    pp.r_i = pp.r_j = pg.r_i = r_max;
    pp.r_eff = 0.5 * r_max;
    pg.r_eff = r_max;
    const MaterialTable& mt = s->materials_;
    for (int a = 0; a < mt.num_materials(); ++a) {
      for (int b = 0; b < mt.num_materials(); ++b) {
        const PairModel& pm = mt.model(a, b);
        for (int k = 0; k < pm.num_effects; ++k) {
          const EffectBinding& e = pm.effects[k];
          range_pad = std::max({range_pad, e.effect->InteractionRange(e.params.data(), pp),
                                e.effect->InteractionRange(e.params.data(), pg)});
        }
      }
    }
  }
  const EffectCatalogue& cat = EffectCatalogue::Get();
  eff_slot.assign(cat.effects().size(), -1);
  num_active = 0;
  for (int idx : s->materials_.active_effects()) {
    if (num_active >= kMaxActiveEffects) {
      return InvalidArgumentError(
          fmt::format("more than {} distinct effects enabled", kMaxActiveEffects));
    }
    eff_slot[idx] = num_active++;
  }
  plane_ids.clear();
  mesh_ids.clear();
  for (std::size_t g = 0; g < s->geometries_.size(); ++g) {
    (s->geometries_[g].kind == Geometry::Kind::kPlane ? plane_ids : mesh_ids)
        .push_back(static_cast<int>(g));
  }
  // Effect state: the most doubles any pair model of the table needs.
  eff_stride = 0;
  {
    const MaterialTable& mt = s->materials_;
    for (int a = 0; a < mt.num_materials(); ++a) {
      for (int b = 0; b < mt.num_materials(); ++b) {
        const PairModel& pm = mt.model(a, b);
        for (int k = 0; k < pm.num_effects; ++k) {
          eff_stride = std::max(
              eff_stride, pm.effects[k].state_offset + pm.effects[k].effect->info().state_size);
        }
      }
    }
  }
  wall.assign(n * kMaxWallContacts, WallSlot{});
  wall_eff.assign(n * kMaxWallContacts * eff_stride, 0.0);
  wall_count.assign(n, 0);
  wall_energy.assign(s->options_.track_energy ? n * kMaxWallContacts : 0,
                     internal::ContactEnergyState{});
  for (auto* v : {&acc_damp, &acc_fric, &acc_wgeom, &st_norm, &st_tang}) v->assign(n, 0.0);
  acc_eff.assign(n * kMaxActiveEffects, 0.0);
  st_eff.assign(n * kMaxActiveEffects, 0.0);
  nl_offset.assign(n + 1, 0);
  mesh_disp_build.assign(s->geometries_.size(), Eigen::Vector3d::Zero());
  frozen.assign(n, 0);
  wake.assign(n, 0);
  num_frozen = 0;
  return BuildNeighbors(s, s->options_.sort_interval > 0);
}

void Simulation::Impl::Permute(Simulation* s, const std::vector<std::uint32_t>& order) {
  ParticleArrays& p = s->p_;
  ApplyOrder(p.id, order, 1);
  ApplyOrder(p.material, order, 1);
  for (auto* v : {&p.radius, &p.inv_mass, &p.inv_inertia, &p.x,     &p.y,    &p.z,  &p.vx,
                  &p.vy,     &p.vz,       &p.wx,          &p.wy,    &p.wz,   &p.fx, &p.fy,
                  &p.fz,     &p.tx,       &p.ty,          &p.tz,    &p.x0,   &p.y0, &p.z0,
                  &acc_damp, &acc_fric,   &acc_wgeom,     &st_norm, &st_tang}) {
    ApplyOrder(*v, order, 1);
  }
  ApplyOrder(p.contacts, order, 1);
  ApplyOrder(acc_eff, order, kMaxActiveEffects);
  ApplyOrder(st_eff, order, kMaxActiveEffects);
  ApplyOrder(wall, order, kMaxWallContacts);
  if (eff_stride > 0) ApplyOrder(wall_eff, order, kMaxWallContacts * eff_stride);
  ApplyOrder(wall_count, order, 1);
  if (!wall_energy.empty()) ApplyOrder(wall_energy, order, kMaxWallContacts);
  ApplyOrder(frozen, order, 1);
  ApplyOrder(wake, order, 1);
}

Status Simulation::Impl::BuildNeighbors(Simulation* s, bool sort) {
  ParticleArrays& p = s->p_;
  const std::size_t n = p.size();
  const int threads = Threads(s->options_, s->p_.size());
  const Eigen::Vector3d& dmin = s->options_.domain_min;
  const Eigen::Vector3d& dmax = s->options_.domain_max;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d x(p.x[i], p.y[i], p.z[i]);
    if (!x.allFinite() || (x.array() < dmin.array()).any() || (x.array() > dmax.array()).any()) {
      return DataError(fmt::format(
          "step {}: particle {} at ({:.4g}, {:.4g}, {:.4g}) m left the domain [({}, {}, {}), ({}, "
          "{}, {})]",
          s->step_, p.id[i], x.x(), x.y(), x.z(), dmin.x(), dmin.y(), dmin.z(), dmax.x(), dmax.y(),
          dmax.z()));
    }
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  if (n == 0) lo = hi = Eigen::Vector3d::Zero();
  // Cells at least as large as the largest interaction distance; coarser if the box is sparse.
  cell = 2.0 * r_max + skin + range_pad;
  cell_min = lo - Eigen::Vector3d::Constant(1e-9);
  const Eigen::Vector3d ext = hi - cell_min + Eigen::Vector3d::Constant(1e-9);
  auto dims = [&](double h) {
    nx = std::max(1, static_cast<int>(std::ceil(ext.x() / h)));
    ny = std::max(1, static_cast<int>(std::ceil(ext.y() / h)));
    nz = std::max(1, static_cast<int>(std::ceil(ext.z() / h)));
  };
  dims(cell);
  while (static_cast<double>(nx) * ny * nz > 4.0 * static_cast<double>(n) + 64.0) {
    cell *= 1.26;
    dims(cell);
  }
  const std::size_t ncell = static_cast<std::size_t>(nx) * ny * nz;
  cell_of.resize(n);
  auto cell_index = [&](std::size_t i) {
    const int cx = std::min(nx - 1, static_cast<int>((p.x[i] - cell_min.x()) / cell));
    const int cy = std::min(ny - 1, static_cast<int>((p.y[i] - cell_min.y()) / cell));
    const int cz = std::min(nz - 1, static_cast<int>((p.z[i] - cell_min.z()) / cell));
    return static_cast<std::uint32_t>((static_cast<std::size_t>(cz) * ny + cy) * nx + cx);
  };
  for (std::size_t i = 0; i < n; ++i) cell_of[i] = cell_index(i);
  // Counting sort of the particles by cell (stable, so deterministic).
  cell_start.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < n; ++i) ++cell_start[cell_of[i] + 1];
  for (std::size_t c = 0; c < ncell; ++c) cell_start[c + 1] += cell_start[c];
  cell_list.resize(n);
  {
    std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      cell_list[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
  }
  // Old lists, indexed by the old order.
  std::vector<std::uint32_t> old_offset;
  std::vector<std::int64_t> old_jid;
  std::vector<ContactState> old_state;
  std::vector<double> old_eff;
  std::vector<std::uint8_t> old_touch;
  std::vector<internal::ContactEnergyState> old_energy;
  const bool energy = s->options_.track_energy;
  old_energy.swap(nl_energy);
  old_offset.swap(nl_offset);
  old_jid.swap(nl_jid);
  old_state.swap(nl_state);
  old_eff.swap(nl_eff);
  old_touch.swap(nl_touch);
  if (old_offset.size() != n + 1) old_offset.assign(n + 1, 0);
  perm.resize(n);
  for (std::size_t i = 0; i < n; ++i) perm[i] = static_cast<std::uint32_t>(i);
  if (sort && n > 0) {
    perm = cell_list;  // New particle k is old particle cell_list[k].
    Permute(s, perm);
    for (std::size_t k = 0; k < n; ++k) cell_list[k] = static_cast<std::uint32_t>(k);
    ApplyOrder(cell_of, perm, 1);
    s->stats_.resorts++;
    last_sort_step = s->step_;
  }
  // Candidate pairs: j in the 27 neighbouring cells with id[j] > id[i], within r_i + r_j + skin.
  nl_offset.assign(n + 1, 0);
  std::vector<std::uint32_t> counts(n, 0);
  auto scan = [&](std::size_t i, auto&& emit) {
    const std::uint32_t c = cell_of[i];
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
          const std::size_t cc = (static_cast<std::size_t>(z) * ny + y) * nx + x;
          for (std::uint32_t k = cell_start[cc]; k < cell_start[cc + 1]; ++k) {
            const std::uint32_t j = cell_list[k];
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
    const std::uint32_t oi = perm[i];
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
  // Reverse lists (serial, fixed order): slot k's contribution to its j is written at rev_pos[k],
  // so that each particle reads its j-side contributions contiguously, in list order.
  rev_offset.assign(n + 1, 0);
  for (std::size_t k = 0; k < m; ++k) ++rev_offset[nl_j[k] + 1];
  for (std::size_t i = 0; i < n; ++i) rev_offset[i + 1] += rev_offset[i];
  rev_pos.resize(m);
  rev_buf.assign(6 * m, 0.0);
  rev_touch.assign(m, 0);
  {
    std::vector<std::uint32_t> fill(rev_offset.begin(), rev_offset.end() - 1);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::uint32_t k = nl_offset[i]; k < nl_offset[i + 1]; ++k) rev_pos[k] = fill[nl_j[k]]++;
    }
  }
  // Mesh triangle candidates within r + skin of each particle.
  tri_offset.assign(n + 1, 0);
  tri_entry.clear();
  for (std::size_t g = 0; g < s->geometries_.size(); ++g) {
    mesh_disp_build[g] = s->geometries_[g].motion.Displacement(s->time_);
  }
  if (!mesh_ids.empty()) {
    std::vector<std::vector<std::uint64_t>> per(n);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::size_t i = 0; i < n; ++i) {
      for (int g : mesh_ids) {
        const TriangleMesh& mesh = *s->geometries_[g].mesh;
        const Eigen::Vector3d x = Eigen::Vector3d(p.x[i], p.y[i], p.z[i]) - mesh_disp_build[g];
        const double reach = p.radius[i] + skin + range_pad;
        if ((x.array() < mesh.min_corner().array() - reach).any() ||
            (x.array() > mesh.max_corner().array() + reach).any()) {
          continue;
        }
        for (int t = 0; t < mesh.num_triangles(); ++t) {
          const auto& v = mesh.triangle_vertices(t);
          MeshFeature f;
          int idx;
          const Eigen::Vector3d c = ClosestPointOnTriangle(x, mesh.vertex(v[0]), mesh.vertex(v[1]),
                                                           mesh.vertex(v[2]), &f, &idx);
          if ((x - c).squaredNorm() < reach * reach) {
            per[i].push_back((static_cast<std::uint64_t>(g) << 32) | static_cast<std::uint32_t>(t));
          }
        }
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      tri_offset[i + 1] = tri_offset[i] + static_cast<std::uint32_t>(per[i].size());
      tri_entry.insert(tri_entry.end(), per[i].begin(), per[i].end());
    }
  }
  // Particles that may touch geometry before the next build: a mesh candidate, or a plane
  // within r + skin (until the next build no particle moves more than skin / 2, and particle plus
  // geometry displacement stays below skin). The others skip the geometry contacts.
  near_geom.assign(n, 0);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t i = 0; i < n; ++i) {
    bool near = tri_offset[i + 1] > tri_offset[i];
    const Eigen::Vector3d x(p.x[i], p.y[i], p.z[i]);
    for (int g : plane_ids) {
      const Geometry& geo = s->geometries_[g];
      near |= (x - geo.point - mesh_disp_build[g]).dot(geo.normal) < p.radius[i] + skin;
    }
    near_geom[i] = near ? 1 : 0;
  }
  xr = p.x;
  yr = p.y;
  zr = p.z;
  pk_pos.resize(n);
  pk_vel.resize(n);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t i = 0; i < n; ++i) Pack(p, i);
  s->stats_.neighbor_rebuilds++;
  s->stats_.neighbor_pairs = m;
  return Status::Ok();
}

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

template <bool kEnergy>
void Simulation::Impl::PairForces(Simulation* s) {
  ParticleArrays& p = s->p_;
  const std::size_t n = p.size();
  const double dt = s->dt_;
  const int threads = Threads(s->options_, s->p_.size());
  const MaterialTable& mt = s->materials_;
  const int nm = mt.num_materials();
  // Without an effect that acts before touching (range_pad = 0: rolling resistance, EEPA,
  // cohesion ... act only in contact) no pair interacts apart: the distance decides alone and the
  // pair model is looked up only for touching pairs. A pair that stays apart has a cleared history
  // already, so this skips only work whose result is discarded (bit-identical).
  const bool any_effects = num_active > 0 && range_pad > 0.0;
  const PackedPosition* const pos = pk_pos.data();
  const PackedVelocity* const vel = pk_vel.data();
  // Every array the loop reads or writes, hoisted: the stores to the histories and buffers would
  // otherwise make the compiler reload each vector's data pointer per pair.
  const int* const pmat = p.material.data();
  double* const pfx = p.fx.data();
  double* const pfy = p.fy.data();
  double* const pfz = p.fz.data();
  double* const ptx = p.tx.data();
  double* const pty = p.ty.data();
  double* const ptz = p.tz.data();
  int* const pcon = p.contacts.data();
  const std::uint32_t* const noff = nl_offset.data();
  const std::uint32_t* const nj = nl_j.data();
  const std::uint32_t* const rpos = rev_pos.data();
  std::uint8_t* const ntouch = nl_touch.data();
  std::uint8_t* const rtouch = rev_touch.data();
  double* const rbuf = rev_buf.data();
  ContactState* const nstate = nl_state.data();
  const PairModel& pm0 = mt.model(0, 0);
  // Active zone: pairs of two frozen particles are skipped (their history and reverse slot keep
  // what they held); a frozen owner's own sums are not written (it keeps the force it froze with).
  const bool zone = ZoneActive(s);
  const std::uint8_t* const fr = frozen.data();
  std::uint8_t* const wk = wake.data();
  const double rest2 = s->options_.active_zone.rest_speed * s->options_.active_zone.rest_speed;
  constexpr std::uint32_t kListBlock = 64;  // Pairs tested per block of i's list.
  std::size_t touching = 0;
  // Pass 1, each pair once (by the particle with the smaller id): the force and torque on i are
  // summed in list order right away; what j receives is written to j's reverse buffer.
  pair_split.Prepare(n, threads);
#pragma omp parallel num_threads(threads) reduction(+ : touching)
  {
    const double t0 = WallSeconds();
    const auto [i_begin, i_end] = pair_split.Range(ThreadId(), NumThreads());
    for (std::size_t i = i_begin; i < i_end; ++i) {
      const PackedPosition& qi = pos[i];
      const double xi = qi.x, yi = qi.y, zi = qi.z, ri = qi.r;
      const int mi = pmat[i];
      const PackedVelocity& ui = vel[i];
      const double imi = ui.inv_mass;
      const Eigen::Vector3d v_i(ui.vx, ui.vy, ui.vz);
      const Eigen::Vector3d w_i(ui.wx, ui.wy, ui.wz);
      const bool fi = zone && fr[i] != 0;
      double fx = 0, fy = 0, fz = 0, tx = 0, ty = 0, tz = 0;
      int c = 0;
      double e_norm = 0, e_tang = 0, e_damp = 0, e_fric = 0;
      double e_eff_w[kMaxActiveEffects] = {0, 0, 0, 0}, e_eff_s[kMaxActiveEffects] = {0, 0, 0, 0};
      const std::uint32_t kb = noff[i], ke = noff[i + 1];
      // In blocks of the list: first the distance test alone, which keeps the pairs that touch,
      // touched last step (to be released) or may interact apart (effects with a range); then
      // the contact law on those, in list order. Half the listed pairs of a bed touch, so a
      // branch on the distance inside the force loop is mispredicted about every other pair.
      for (std::uint32_t k0 = kb; k0 < ke; k0 += kListBlock) {
        const std::uint32_t k1 = std::min(ke, k0 + kListBlock);
        // The kept pairs' separations, so the contact law does not recompute them.
        std::uint32_t keep[kListBlock];
        double sep[kListBlock][4];  // dx, dy, dz, r_j.
        std::uint32_t nk = 0;
        for (std::uint32_t k = k0; k < k1; ++k) {
          const PackedPosition& qj = pos[nj[k]];
          const double dx = xi - qj.x, dy = yi - qj.y, dz = zi - qj.z;
          const double cut = ri + qj.r;
          keep[nk] = k;
          sep[nk][0] = dx;
          sep[nk][1] = dy;
          sep[nk][2] = dz;
          sep[nk][3] = qj.r;
          nk += static_cast<std::uint32_t>(
              ((dx * dx + dy * dy + dz * dz < cut * cut) | (ntouch[k] != 0) | any_effects) &
              !(fi && fr[nj[k]] != 0));
        }
        for (std::uint32_t a = 0; a < nk; ++a) {
          const std::uint32_t k = keep[a];
          const std::uint32_t j = nj[k];
          const double dx = sep[a][0], dy = sep[a][1], dz = sep[a][2], rj = sep[a][3];
          const double d2 = dx * dx + dy * dy + dz * dz;
          const double cut = ri + rj;
          if (d2 >= cut * cut && (!any_effects || mt.model(mi, pmat[j]).num_effects == 0)) {
            // A pair that stays apart writes nothing: its reverse slot is zero and rev_touch 0.
            if (ntouch[k]) {
              ReleasePair<kEnergy>(k, &e_fric);
              ntouch[k] = 0;
              rtouch[rpos[k]] = 0;
              std::fill_n(rbuf + 6 * static_cast<std::size_t>(rpos[k]), 6, 0.0);
            }
            continue;
          }
          const std::uint32_t rp = rpos[k];
          // One material (the usual bed): no per-pair lookup of j's material.
          const PairModel& pm = nm == 1 ? pm0 : mt.model(mi, pmat[j]);
          ContactInput in;
          in.d = Eigen::Vector3d(dx, dy, dz);
          in.dist = std::sqrt(d2);
          in.r_i = ri;
          in.r_j = rj;
          const PackedVelocity& uj = vel[j];
          in.m_eff = 1.0 / (imi + uj.inv_mass);
          in.r_eff = ri * rj / cut;
          in.v_i = v_i;
          in.v_j = Eigen::Vector3d(uj.vx, uj.vy, uj.vz);
          in.w_i = w_i;
          in.w_j = Eigen::Vector3d(uj.wx, uj.wy, uj.wz);
          in.dt = dt;
          ContactOut o;
          ContactEnergyOut eo;
          if (!internal::ComputeContact<kEnergy>(in, pm, &nstate[k], EffectState(k),
                                                 EnergySlot<kEnergy>(k), &o, &eo)) {
            if (ntouch[k]) ReleasePair<kEnergy>(k, &e_fric);
            ClearPair(k);
            ntouch[k] = 0;
            rtouch[rp] = 0;
            std::fill_n(rbuf + 6 * static_cast<std::size_t>(rp), 6, 0.0);
            continue;
          }
          const bool over = d2 < cut * cut;
          if (zone && over && fi != (fr[j] != 0)) {
            // A frozen particle touched by one that moves faster than the rest speed wakes.
            const double v2 = fi ? in.v_j.squaredNorm() : in.v_i.squaredNorm();
            if (v2 > rest2) {
              std::atomic_ref<std::uint8_t>(wk[fi ? i : j]).store(1, std::memory_order_relaxed);
            }
          }
          const std::uint8_t t = over ? 2 : 1;
          ntouch[k] = t;
          rtouch[rp] = t;
          touching += over ? 1 : 0;
          c += over ? 1 : 0;
          fx += o.force_i.x();
          fy += o.force_i.y();
          fz += o.force_i.z();
          tx += o.torque_i.x();
          ty += o.torque_i.y();
          tz += o.torque_i.z();
          double* rb = rbuf + 6 * static_cast<std::size_t>(rp);
          rb[0] = -o.force_i.x();
          rb[1] = -o.force_i.y();
          rb[2] = -o.force_i.z();
          rb[3] = o.torque_j.x();
          rb[4] = o.torque_j.y();
          rb[5] = o.torque_j.z();
          if constexpr (kEnergy) {
            e_norm += eo.stored_normal;
            e_tang += eo.stored_tangential;
            e_damp += eo.damping_loss;
            e_fric += eo.friction_loss;
            for (int e = 0; e < pm.num_effects; ++e) {
              const int slot = eff_slot[pm.effects[e].catalogue_index];
              e_eff_w[slot] += eo.effect_work[e];
              e_eff_s[slot] += eo.effect_stored[e];
            }
          }
        }
      }
      if (!fi) {
        pfx[i] = fx;
        pfy[i] = fy;
        pfz[i] = fz;
        ptx[i] = tx;
        pty[i] = ty;
        ptz[i] = tz;
        pcon[i] = c;
      }
      if constexpr (kEnergy) {
        // A frozen owner keeps the stored energy it froze with (its pairs with frozen particles
        // are not evaluated); what its pairs with moving ones dissipate is booked.
        if (!fi) {
          st_norm[i] = e_norm;
          st_tang[i] = e_tang;
        }
        acc_damp[i] += e_damp;
        acc_fric[i] += e_fric;
        for (int e = 0; e < num_active; ++e) {
          acc_eff[i * kMaxActiveEffects + e] += e_eff_w[e];
          if (!fi) st_eff[i * kMaxActiveEffects + e] = e_eff_s[e];
        }
      }
    }
    pair_split.Record(ThreadId(), WallSeconds() - t0);
  }
  pair_split.Rebalance();
  s->stats_.touching_pairs = touching;
  (void)nm;
}

template <bool kEnergy>
void Simulation::Impl::GeometryForces(Simulation* s, double kick) {
  ParticleArrays& p = s->p_;
  const std::size_t n = p.size();
  const std::size_t ng = s->geometries_.size();
  for (auto& l : s->loads_) l = GeometryLoad{};
  if (n == 0) return;
  const double gx = s->options_.gravity.x(), gy = s->options_.gravity.y(),
               gz = s->options_.gravity.z();
  const double t = s->time_;
  const int threads = Threads(s->options_, s->p_.size());
  // Geometry state: the position at this time, and the velocity at the half step before it, the
  // time of the particles' velocities here (velocity Verlet), so that the relative velocity at a
  // contact, and the trapezoidal work of a force over the step, use one time for both sides.
  std::vector<Eigen::Vector3d>& disp = geom_disp;
  std::vector<Eigen::Vector3d>& vel = geom_vel;
  disp.resize(ng);
  vel.resize(ng);
  const double t_half = std::max(0.0, t - 0.5 * s->dt_);
  for (std::size_t g = 0; g < ng; ++g) {
    disp[g] = s->geometries_[g].motion.Displacement(t);
    vel[g] = s->geometries_[g].motion.Velocity(t_half);
  }
  const std::size_t nchunks = (n + kChunk - 1) / kChunk;
  chunk_loads.assign(nchunks * ng * 8, 0.0);
  const bool zone = ZoneActive(s);
  chunk_split.Prepare(nchunks, threads);
#pragma omp parallel num_threads(threads)
  {
    const double t0 = WallSeconds();
    const auto [ch_begin, ch_end] = chunk_split.Range(ThreadId(), NumThreads());
    for (std::size_t ch = ch_begin; ch < ch_end; ++ch) {
      double* loads = chunk_loads.data() + ch * ng * 8;  // Empty without geometry.
      const std::size_t end = std::min(n, (ch + 1) * kChunk);
      for (std::size_t i = ch * kChunk; i < end; ++i) {
        if (zone && frozen[i]) {
          // Frozen: its geometry contacts still load the walls, but it keeps its own force.
          if (ng > 0 && (near_geom[i] || wall_count[i])) {
            const double f6[6] = {p.fx[i], p.fy[i], p.fz[i], p.tx[i], p.ty[i], p.tz[i]};
            const int c = p.contacts[i];
            GeometryContacts<kEnergy>(s, i, disp, vel, loads);
            p.fx[i] = f6[0];
            p.fy[i] = f6[1];
            p.fz[i] = f6[2];
            p.tx[i] = f6[3];
            p.ty[i] = f6[4];
            p.tz[i] = f6[5];
            p.contacts[i] = c;
          }
          continue;
        }
        GatherReverse(p, i);
        if (ng > 0 && (near_geom[i] || wall_count[i])) {
          GeometryContacts<kEnergy>(s, i, disp, vel, loads);
        }
        if (kick > 0.0) HalfKick(p, i, kick, gx, gy, gz);
      }
    }
    chunk_split.Record(ThreadId(), WallSeconds() - t0);
  }
  chunk_split.Rebalance();
  for (std::size_t ch = 0; ch < nchunks; ++ch) {
    for (std::size_t g = 0; g < ng; ++g) {
      const double* l = &chunk_loads[(ch * ng + g) * 8];
      GeometryLoad& L = s->loads_[g];
      L.force += Eigen::Vector3d(l[0], l[1], l[2]);
      L.torque += Eigen::Vector3d(l[3], l[4], l[5]);
      L.contacts += static_cast<int>(l[6]);
    }
  }
}

template <bool kEnergy>
void Simulation::Impl::GeometryContacts(Simulation* s, std::size_t i,
                                        const std::vector<Eigen::Vector3d>& disp,
                                        const std::vector<Eigen::Vector3d>& vel, double* loads) {
  ParticleArrays& p = s->p_;
  const double dt = s->dt_;
  const MaterialTable& mt = s->materials_;
  struct Candidate {
    int g, tri;
    MeshFeature f;
    int id;  // Face: triangle; edge: edge id; vertex: vertex id.
    Eigen::Vector3d c;
    double d2;
  };
  Candidate cand[kMaxMeshCandidates];
  struct Accepted {
    int g;
    std::uint64_t key;
    Eigen::Vector3d c;
  };
  Accepted acc[kMaxWallContacts];
  WallSlot new_slots[kMaxWallContacts];
  double new_eff[kMaxWallContacts * kMaxEffectState];
  const int es = eff_stride;
  internal::ContactEnergyState new_energy[kMaxWallContacts];
  {
    {
      const Eigen::Vector3d x(p.x[i], p.y[i], p.z[i]);
      const double r = p.radius[i];
      int na = 0;
      for (int g : plane_ids) {
        const Geometry& geo = s->geometries_[g];
        const double dist = (x - geo.point - disp[g]).dot(geo.normal);
        if (dist < r + range_pad && na < kMaxWallContacts) {
          acc[na++] = {g, WallKey(g, MeshFeature::kFace, 0), x - dist * geo.normal};
        }
      }
      // Mesh candidates, then the face > edge > vertex acceptance rules (geometry.h).
      int nc = 0;
      for (std::uint32_t k = tri_offset[i]; k < tri_offset[i + 1]; ++k) {
        const int g = static_cast<int>(tri_entry[k] >> 32);
        const int tri = static_cast<int>(tri_entry[k] & 0xffffffffu);
        const TriangleMesh& mesh = *s->geometries_[g].mesh;
        const Eigen::Vector3d xl = x - disp[g];
        const auto& v = mesh.triangle_vertices(tri);
        MeshFeature f;
        int idx;
        const Eigen::Vector3d c = ClosestPointOnTriangle(xl, mesh.vertex(v[0]), mesh.vertex(v[1]),
                                                         mesh.vertex(v[2]), &f, &idx);
        const double d2 = (xl - c).squaredNorm();
        if (d2 >= (r + range_pad) * (r + range_pad) || nc >= kMaxMeshCandidates) continue;
        int id = tri;
        if (f == MeshFeature::kEdge) id = mesh.triangle_edges(tri)[idx];
        if (f == MeshFeature::kVertex) id = v[idx];
        cand[nc++] = {g, tri, f, id, c + disp[g], d2};
      }
      for (int pass = 0; pass < 3 && nc > 0; ++pass) {
        const MeshFeature want = static_cast<MeshFeature>(pass);
        for (int a = 0; a < nc; ++a) {
          const Candidate& cd = cand[a];
          if (cd.f != want) continue;
          const TriangleMesh& mesh = *s->geometries_[cd.g].mesh;
          bool ok = true;
          const std::uint64_t key = WallKey(cd.g, cd.f, cd.id);
          for (int q = 0; q < na && ok; ++q) ok = acc[q].key != key;
          // A flat (inactive) edge or vertex is contacted only when the sphere's centre projects
          // onto it exactly (the sphere sits on the seam): then both faces report the same point
          // and the key de-duplicates it; anything else near a flat feature belongs to a face.
          const bool on_normal = [&] {
            const Eigen::Vector3d d = x - cd.c;
            const double dn = std::fabs(d.dot(mesh.normal(cd.tri)));
            return dn * dn >= (1.0 - 1e-12) * d.squaredNorm();
          }();
          if (ok && cd.f == MeshFeature::kEdge) {
            ok = mesh.edge_active(cd.id) || on_normal;
            const auto ev = mesh.edge_vertices(cd.id);
            for (int b = 0; b < nc && ok; ++b) {
              if (cand[b].g != cd.g || cand[b].f != MeshFeature::kFace) continue;
              const auto& tv = mesh.triangle_vertices(cand[b].tri);
              const bool has0 = tv[0] == ev[0] || tv[1] == ev[0] || tv[2] == ev[0];
              const bool has1 = tv[0] == ev[1] || tv[1] == ev[1] || tv[2] == ev[1];
              if (has0 && has1) ok = false;
            }
          }
          if (ok && cd.f == MeshFeature::kVertex) {
            ok = mesh.vertex_active(cd.id) || on_normal;
            for (int b = 0; b < nc && ok; ++b) {
              if (cand[b].g != cd.g) continue;
              if (cand[b].f == MeshFeature::kFace) {
                const auto& tv = mesh.triangle_vertices(cand[b].tri);
                if (tv[0] == cd.id || tv[1] == cd.id || tv[2] == cd.id) ok = false;
              } else if (cand[b].f == MeshFeature::kEdge) {
                const auto ev = mesh.edge_vertices(cand[b].id);
                // Only edges that were accepted exclude the vertex.
                bool accepted = false;
                const std::uint64_t ek = WallKey(cand[b].g, MeshFeature::kEdge, cand[b].id);
                for (int q = 0; q < na; ++q) accepted |= acc[q].key == ek;
                if (accepted && (ev[0] == cd.id || ev[1] == cd.id)) ok = false;
              }
            }
          }
          if (ok && na < kMaxWallContacts) acc[na++] = {cd.g, key, cd.c};
        }
      }
      // Forces, with the history looked up by key among last step's contacts.
      const int old_n = wall_count[i];
      if (na == 0 && old_n == 0) return;  // Most particles touch no geometry.
      WallSlot* old = &wall[i * kMaxWallContacts];
      double* old_eff = es > 0 ? &wall_eff[i * kMaxWallContacts * es] : nullptr;
      internal::ContactEnergyState* old_e = kEnergy ? &wall_energy[i * kMaxWallContacts] : nullptr;
      bool matched[kMaxWallContacts] = {false, false, false, false, false, false, false, false};
      Eigen::Vector3d f_sum = Eigen::Vector3d::Zero(), t_sum = Eigen::Vector3d::Zero();
      int nn = 0, touching = 0;
      double e_norm = 0, e_tang = 0, e_damp = 0, e_fric = 0, e_wg = 0;
      double e_eff_w[kMaxActiveEffects] = {0, 0, 0, 0}, e_eff_s[kMaxActiveEffects] = {0, 0, 0, 0};
      const double m = 1.0 / p.inv_mass[i];
      for (int a = 0; a < na; ++a) {
        const Geometry& geo = s->geometries_[acc[a].g];
        WallSlot& ns = new_slots[nn];
        internal::ContactEnergyState* ne = kEnergy ? &new_energy[nn] : nullptr;
        double* neff = es > 0 ? &new_eff[nn * es] : nullptr;
        ns.key = acc[a].key;
        ns.state.Clear();
        if (es > 0) std::fill_n(neff, es, 0.0);
        if constexpr (kEnergy) ne->Clear();
        int from = -1;
        for (int q = 0; q < old_n; ++q) {
          if (old[q].key == ns.key) {
            ns.state = old[q].state;
            if (es > 0) std::copy_n(old_eff + q * es, es, neff);
            if constexpr (kEnergy) *ne = old_e[q];
            from = q;
            break;
          }
        }
        ContactInput in;
        in.d = x - acc[a].c;
        in.dist = std::max(in.d.norm(), 1e-9 * r);
        if (in.d.norm() < 1e-9 * r)
          in.d = (geo.kind == Geometry::Kind::kPlane ? geo.normal : Eigen::Vector3d::UnitZ()) *
                 in.dist;
        in.r_i = r;
        in.r_j = 0.0;
        in.m_eff = m;
        in.r_eff = r;
        in.v_i = Eigen::Vector3d(p.vx[i], p.vy[i], p.vz[i]);
        in.v_j = vel[acc[a].g];
        in.w_i = Eigen::Vector3d(p.wx[i], p.wy[i], p.wz[i]);
        in.w_j = Eigen::Vector3d::Zero();
        in.dt = dt;
        const PairModel& pm = mt.model(p.material[i], geo.material);
        ContactOut o;
        ContactEnergyOut eo;
        if (!internal::ComputeContact<kEnergy>(in, pm, &ns.state, neff, ne, &o, &eo)) continue;
        if (from >= 0) matched[from] = true;
        ++nn;
        if (in.dist < r) ++touching;
        f_sum += o.force_i;
        t_sum += o.torque_i;
        double* l = &loads[acc[a].g * 8];
        const Eigen::Vector3d ref = geo.reference_point + disp[acc[a].g];
        const Eigen::Vector3d tg = (acc[a].c - ref).cross(-o.force_i) + o.torque_j;
        l[0] -= o.force_i.x();
        l[1] -= o.force_i.y();
        l[2] -= o.force_i.z();
        l[3] += tg.x();
        l[4] += tg.y();
        l[5] += tg.z();
        l[6] += in.dist < r ? 1.0 : 0.0;  // Touching only (effects may act before).
        if constexpr (kEnergy) {
          e_norm += eo.stored_normal;
          e_tang += eo.stored_tangential;
          e_damp += eo.damping_loss;
          e_fric += eo.friction_loss;
          // Work done by the geometry on the particle: trapezoidal force times its displacement.
          const Eigen::Vector3d f_prev(ne->f[0], ne->f[1], ne->f[2]);
          e_wg += 0.5 * (f_prev + o.force_i).dot(in.v_j) * dt;
          ne->f[0] = o.force_i.x();
          ne->f[1] = o.force_i.y();
          ne->f[2] = o.force_i.z();
          for (int e = 0; e < pm.num_effects; ++e) {
            const int slot = eff_slot[pm.effects[e].catalogue_index];
            e_eff_w[slot] += eo.effect_work[e];
            e_eff_s[slot] += eo.effect_stored[e];
          }
        }
      }
      if constexpr (kEnergy) {
        // Contacts that ended: the work of last step's force during this step's geometry motion
        // (trapezoid, second half) and the energy left in the tangential spring.
        for (int q = 0; q < old_n; ++q) {
          if (matched[q]) continue;
          const internal::ContactEnergyState& oe = old_e[q];
          const int g = static_cast<int>(old[q].key >> 40);
          e_wg += 0.5 * Eigen::Vector3d(oe.f[0], oe.f[1], oe.f[2]).dot(vel[g]) * dt;
          e_fric += oe.e_tang;
        }
        for (int q = 0; q < nn; ++q) old_e[q] = new_energy[q];
      }
      for (int q = 0; q < nn; ++q) old[q] = new_slots[q];
      if (es > 0) std::copy_n(new_eff, nn * es, old_eff);
      wall_count[i] = static_cast<std::uint8_t>(nn);
      p.fx[i] += f_sum.x();
      p.fy[i] += f_sum.y();
      p.fz[i] += f_sum.z();
      p.tx[i] += t_sum.x();
      p.ty[i] += t_sum.y();
      p.tz[i] += t_sum.z();
      p.contacts[i] += touching;
      if constexpr (kEnergy) {
        st_norm[i] += e_norm;
        st_tang[i] += e_tang;
        acc_damp[i] += e_damp;
        acc_fric[i] += e_fric;
        acc_wgeom[i] += e_wg;
        for (int e = 0; e < num_active; ++e) {
          acc_eff[i * kMaxActiveEffects + e] += e_eff_w[e];
          st_eff[i * kMaxActiveEffects + e] += e_eff_s[e];
        }
      }
    }
  }
}

void Simulation::Impl::ComputeForces(Simulation* s, bool accumulate, double kick) {
  if (s->options_.track_energy) {
    PairForces<true>(s);
    GeometryForces<true>(s, kick);
  } else {
    PairForces<false>(s);
    GeometryForces<false>(s, kick);
  }
  if (!accumulate) {
    std::fill(acc_damp.begin(), acc_damp.end(), 0.0);
    std::fill(acc_fric.begin(), acc_fric.end(), 0.0);
    std::fill(acc_wgeom.begin(), acc_wgeom.end(), 0.0);
    std::fill(acc_eff.begin(), acc_eff.end(), 0.0);
  }
}

Status Simulation::Impl::Advance(Simulation* s) {
  ParticleArrays& p = s->p_;
  const std::size_t n = p.size();
  const double dt = s->dt_, h = 0.5 * s->dt_;
  const double gx = s->options_.gravity.x(), gy = s->options_.gravity.y(),
               gz = s->options_.gravity.z();
  const int threads = Threads(s->options_, s->p_.size());
  double max_d2 = 0.0;
  const bool zone = ZoneActive(s);
#pragma omp parallel for schedule(static) num_threads(threads) reduction(max : max_d2)
  for (std::size_t i = 0; i < n; ++i) {
    if (zone && frozen[i]) continue;  // Not integrated (at rest, at its frozen position).
    HalfKick(p, i, h, gx, gy, gz);
    p.x[i] += dt * p.vx[i];
    p.y[i] += dt * p.vy[i];
    p.z[i] += dt * p.vz[i];
    Pack(p, i);
    const double dx = p.x[i] - xr[i], dy = p.y[i] - yr[i], dz = p.z[i] - zr[i];
    max_d2 = std::max(max_d2, dx * dx + dy * dy + dz * dz);
  }
  s->time_ = static_cast<double>(s->step_ + 1) * dt;
  double mesh_move = 0.0;
  for (std::size_t g = 0; g < s->geometries_.size(); ++g) {
    mesh_move = std::max(
        mesh_move, (s->geometries_[g].motion.Displacement(s->time_) - mesh_disp_build[g]).norm());
  }
  const double max_d = std::sqrt(max_d2);
  if (2.0 * max_d > skin || max_d + mesh_move > skin) {
    const bool sort =
        s->options_.sort_interval > 0 && s->step_ + 1 - last_sort_step >= s->options_.sort_interval;
    SOILBIN_RETURN_IF_ERROR(BuildNeighbors(s, sort));
  }
  // Forces, then the second half kick, fused into the particle loop that gathers them.
  ComputeForces(s, /*accumulate=*/true, /*kick=*/h);
  if (s->options_.active_zone.enabled) {
    UpdateZone(s, (s->step_ + 1) % s->options_.active_zone.interval == 0);
  }
  return Status::Ok();
}

void Simulation::Impl::UpdateZone(Simulation* s, bool check) {
  ParticleArrays& p = s->p_;
  const std::size_t n = p.size();
  const ActiveZoneOptions& az = s->options_.active_zone;
  const double rest2 = az.rest_speed * az.rest_speed;
  // The moving meshes now: displacement and bounding box grown by the wake distance (a quick
  // reject before the distance to the mesh's triangles).
  struct Moving {
    const TriangleMesh* mesh;
    Eigen::Vector3d disp, lo, hi;
  };
  std::vector<Moving> moving;
  if (check) {
    for (int g : mesh_ids) {
      const Geometry& geo = s->geometries_[g];
      if (geo.motion.is_static()) continue;
      const Eigen::Vector3d d = geo.motion.Displacement(s->time_);
      const Eigen::Vector3d pad = Eigen::Vector3d::Constant(az.wake_distance);
      moving.push_back(
          {geo.mesh.get(), d, geo.mesh->min_corner() + d - pad, geo.mesh->max_corner() + d + pad});
    }
  }
  const double wake2 = az.wake_distance * az.wake_distance;
  // Within the wake distance of a moving mesh's surface (or inside its box when it is closer).
  auto near_mesh = [&](const Eigen::Vector3d& x) {
    for (const Moving& m : moving) {
      if ((x.array() < m.lo.array()).any() || (x.array() > m.hi.array()).any()) continue;
      const Eigen::Vector3d xl = x - m.disp;
      for (int t = 0; t < m.mesh->num_triangles(); ++t) {
        const auto& v = m.mesh->triangle_vertices(t);
        MeshFeature f;
        int idx;
        const Eigen::Vector3d c = ClosestPointOnTriangle(
            xl, m.mesh->vertex(v[0]), m.mesh->vertex(v[1]), m.mesh->vertex(v[2]), &f, &idx);
        if ((xl - c).squaredNorm() < wake2) return true;
      }
    }
    return false;
  };
  const double gx = s->options_.gravity.x(), gy = s->options_.gravity.y(),
               gz = s->options_.gravity.z();
  const double g2 = s->options_.gravity.squaredNorm();
  const double a_rest = g2 > 0 ? 0.1 * std::sqrt(g2) : az.rest_speed / (az.interval * s->dt_);
  const double a_rest2 = a_rest * a_rest;
  const int threads = Threads(s->options_, n);
  std::size_t count = 0;
#pragma omp parallel for schedule(static) num_threads(threads) reduction(+ : count)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint8_t f = frozen[i];
    if (f && wake[i]) f = 0;
    wake[i] = 0;
    if (check) {
      const bool near = near_mesh(Eigen::Vector3d(p.x[i], p.y[i], p.z[i]));
      if (f && near) {
        f = 0;
      } else if (!f && !near) {
        const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
        const double w2 =
            (p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i]) * p.radius[i] * p.radius[i];
        // In equilibrium too (a particle released at rest is not at rest): the net acceleration
        // below a tenth of gravity (without gravity: below rest_speed per check interval).
        const double im = p.inv_mass[i];
        const double ax = p.fx[i] * im + gx, ay = p.fy[i] * im + gy, az2 = p.fz[i] * im + gz;
        const double a2 = ax * ax + ay * ay + az2 * az2;
        if (v2 < rest2 && w2 < rest2 && a2 < a_rest2) {
          f = 1;
          p.vx[i] = p.vy[i] = p.vz[i] = 0.0;
          p.wx[i] = p.wy[i] = p.wz[i] = 0.0;
          Pack(p, i);
        }
      }
    }
    frozen[i] = f;
    count += f;
  }
  num_frozen = count;
  s->stats_.frozen_particles = count;
  s->stats_.frozen_particle_steps += static_cast<std::int64_t>(count);
}

Status Simulation::Impl::CheckHealth(Simulation* s) {
  const ParticleArrays& p = s->p_;
  const double vmax2 = s->options_.max_speed * s->options_.max_speed;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool finite = std::isfinite(p.x[i]) && std::isfinite(p.y[i]) && std::isfinite(p.z[i]) &&
                        std::isfinite(p.vx[i]) && std::isfinite(p.vy[i]) &&
                        std::isfinite(p.vz[i]) && std::isfinite(p.wx[i]) &&
                        std::isfinite(p.wy[i]) && std::isfinite(p.wz[i]);
    if (!finite) {
      return DataError(fmt::format(
          "step {}: particle {}: non-finite position or velocity (NaN/Inf)", s->step_, p.id[i]));
    }
    const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
    if (v2 > vmax2) {
      return DataError(fmt::format(
          "step {}: particle {}: speed {:.4g} m/s exceeds max_speed {:.4g} m/s (time step too "
          "large or overlapping start?)",
          s->step_, p.id[i], std::sqrt(v2), s->options_.max_speed));
    }
  }
  if (s->options_.track_energy) {
    const EnergyBudget e = Energy(s);
    const double kin = e.kinetic_translational + e.kinetic_rotational;
    // Kinetic energy can only come from the start, from falling, from moving geometry and from
    // energy stored in contacts; far more than that means the integration is running away.
    // An upper bound that ignores dissipation: the initial energy, what falling released and
    // what the geometry put in.
    const double available =
        std::max(0.0, s->initial_energy_ - e.potential_gravity) + std::max(0.0, e.work_geometry);
    double stored = std::fabs(e.elastic_normal) + e.elastic_tangential;
    for (double x : e.effect_stored) stored += std::fabs(x);
    const double bound = s->options_.runaway_factor * (available + stored) + 1e-12;
    if (kin > bound) {
      std::size_t worst = 0;
      double wv = -1;
      for (std::size_t i = 0; i < p.size(); ++i) {
        const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
        if (v2 > wv) {
          wv = v2;
          worst = i;
        }
      }
      return DataError(fmt::format(
          "step {}: runaway energy: kinetic energy {:.4g} J exceeds {:.0f}x the energy available "
          "({:.4g} J); fastest particle {} at {:.4g} m/s",
          s->step_, kin, s->options_.runaway_factor, available + stored,
          p.size() ? p.id[worst] : -1, std::sqrt(std::max(0.0, wv))));
    }
  }
  return Status::Ok();
}

EnergyBudget Simulation::Impl::Energy(const Simulation* s) const {
  const ParticleArrays& p = s->p_;
  EnergyBudget e;
  e.time = s->time_;
  e.effect_stored.assign(num_active, 0.0);
  e.effect_dissipated.assign(num_active, 0.0);
  const Eigen::Vector3d& g = s->options_.gravity;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double m = 1.0 / p.inv_mass[i], I = 1.0 / p.inv_inertia[i];
    e.kinetic_translational +=
        0.5 * m * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
    e.kinetic_rotational += 0.5 * I * (p.wx[i] * p.wx[i] + p.wy[i] * p.wy[i] + p.wz[i] * p.wz[i]);
    e.potential_gravity -= m * (g.x() * p.x[i] + g.y() * p.y[i] + g.z() * p.z[i]);
    if (!st_norm.empty()) {
      e.elastic_normal += st_norm[i];
      e.elastic_tangential += st_tang[i];
      e.dissipated_damping += acc_damp[i];
      e.dissipated_friction += acc_fric[i];
      e.work_geometry += acc_wgeom[i];
      for (int k = 0; k < num_active; ++k) {
        e.effect_stored[k] += st_eff[i * kMaxActiveEffects + k];
        e.effect_dissipated[k] += acc_eff[i * kMaxActiveEffects + k];
      }
    }
  }
  for (int k = 0; k < num_active; ++k) e.effect_dissipated[k] -= e.effect_stored[k];
  return e;
}

std::size_t Simulation::Impl::Bytes(const Simulation* s) const {
  const ParticleArrays& p = s->p_;
  std::size_t b = p.size() * (sizeof(std::int64_t) + 2 * sizeof(int) + 21 * sizeof(double));
  b += nl_offset.capacity() * 4 + nl_j.capacity() * 4 + nl_jid.capacity() * 8 +
       nl_state.capacity() * sizeof(ContactState) + nl_eff.capacity() * 8 + nl_touch.capacity() +
       nl_energy.capacity() * sizeof(internal::ContactEnergyState) + rev_offset.capacity() * 4 +
       rev_pos.capacity() * 4 + rev_buf.capacity() * 8 + rev_touch.capacity();
  b += pk_pos.capacity() * sizeof(PackedPosition) + pk_vel.capacity() * sizeof(PackedVelocity);
  b += (xr.capacity() + yr.capacity() + zr.capacity()) * 8;
  b += wall.capacity() * sizeof(WallSlot) + wall_eff.capacity() * 8 + wall_count.capacity() +
       wall_energy.capacity() * sizeof(internal::ContactEnergyState);
  b += (acc_damp.capacity() + acc_fric.capacity() + acc_wgeom.capacity() + acc_eff.capacity() +
        st_norm.capacity() + st_tang.capacity() + st_eff.capacity()) *
       8;
  b += near_geom.capacity() + frozen.capacity() + wake.capacity();
  b += (cell_start.capacity() + cell_list.capacity() + cell_of.capacity() + perm.capacity()) * 4;
  b += tri_offset.capacity() * 4 + tri_entry.capacity() * 8;
  return b;
}

}  // namespace soilbin::dem
