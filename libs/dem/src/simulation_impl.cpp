// The engine's step: set-up, the neighbour build across the parts, the per-particle pass,
// integration and health checks (simulation_impl.h). The parts' loops are in their own files.
#include "simulation_impl.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "contact_law.h"
#include "integrator.h"

namespace soilbin::dem {

using internal::ApplyOrder;
using internal::HalfKick;
using internal::kChunk;
using internal::NumThreads;
using internal::ThreadId;
using internal::Threads;
using internal::WallSeconds;

Status Simulation::Impl::Setup(Simulation* s) {
  const std::size_t n = s->p_.size();
  reach.r_max = 0;
  double r_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    reach.r_max = std::max(reach.r_max, s->p_.radius[i]);
    r_min = std::min(r_min, s->p_.radius[i]);
  }
  const double r_max = reach.r_max;
  reach.skin = s->options_.skin > 0 ? s->options_.skin : (n > 0 ? 0.6 * r_min : 1e-3);
  double range_pad = 0;
  const MaterialTable& mt = s->materials_;
  {
    // Effects acting before touching: the largest range at the largest radius, particle-particle
    // and particle-geometry.
    ContactFrame pp, pg;
    pp.n = pg.n = Eigen::Vector3d::UnitZ();
    pp.omega_rel = pg.omega_rel = Eigen::Vector3d::Zero();
    pp.r_i = pp.r_j = pg.r_i = r_max;
    pp.r_eff = 0.5 * r_max;
    pg.r_eff = r_max;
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
  reach.range_pad = range_pad;
  SOILBIN_RETURN_IF_ERROR(ledger.Setup(n, mt));
  // Effect state: the most doubles any pair model of the table needs.
  int eff_stride = 0;
  for (int a = 0; a < mt.num_materials(); ++a) {
    for (int b = 0; b < mt.num_materials(); ++b) {
      const PairModel& pm = mt.model(a, b);
      for (int k = 0; k < pm.num_effects; ++k) {
        eff_stride = std::max(eff_stride,
                              pm.effects[k].state_offset + pm.effects[k].effect->info().state_size);
      }
    }
  }
  reach.eff_stride = eff_stride;
  neighbors.eff_stride = eff_stride;
  walls.Setup(n, s->geometries_, eff_stride, s->options_.track_energy);
  neighbors.nl_offset.assign(n + 1, 0);
  zone.Setup(n);
  return BuildNeighbors(s, s->options_.sort_interval > 0);
}

void Simulation::Impl::Permute(Simulation* s, const std::vector<std::uint32_t>& order) {
  ParticleArrays& p = s->p_;
  ApplyOrder(p.id, order, 1);
  ApplyOrder(p.material, order, 1);
  for (auto* v : {&p.radius, &p.inv_mass, &p.inv_inertia, &p.x,  &p.y,  &p.z,  &p.vx,
                  &p.vy,     &p.vz,       &p.wx,          &p.wy, &p.wz, &p.fx, &p.fy,
                  &p.fz,     &p.tx,       &p.ty,          &p.tz, &p.x0, &p.y0, &p.z0}) {
    ApplyOrder(*v, order, 1);
  }
  ApplyOrder(p.contacts, order, 1);
  ledger.Permute(order);
  walls.Permute(order);
  zone.Permute(order);
}

Status Simulation::Impl::BuildNeighbors(Simulation* s, bool sort) {
  ParticleArrays& p = s->p_;
  const std::size_t n = p.size();
  const int threads = Threads(s->options_, n);
  SOILBIN_RETURN_IF_ERROR(neighbors.Bin(p, s->options_, s->step_, reach));
  const std::vector<std::uint32_t>& order = neighbors.Order(sort);
  if (sort && n > 0) {
    Permute(s, order);
    s->stats_.resorts++;
    neighbors.last_sort_step = s->step_;
  }
  neighbors.BuildPairs(p, reach, s->options_.track_energy, threads);
  neighbors.BuildReverse(n, static_cast<std::uint32_t>(s->options_.scatter_chunk));
  walls.BuildCandidates(p, s->geometries_, s->time_, reach, threads);
  neighbors.SetReference(p);
  pairs.PackAll(p, neighbors, s->options_.precision, threads);
  s->stats_.neighbor_rebuilds++;
  s->stats_.neighbor_pairs = neighbors.nl_offset[n];
  return Status::Ok();
}

template <bool kEnergy>
void Simulation::Impl::ParticlePass(Simulation* s, double kick) {
  ParticleArrays& p = s->p_;
  const std::size_t n = p.size();
  const std::size_t ng = s->geometries_.size();
  for (auto& l : s->loads_) l = GeometryLoad{};
  if (n == 0) return;
  const double gx = s->options_.gravity.x(), gy = s->options_.gravity.y(),
               gz = s->options_.gravity.z();
  const double t = s->time_;
  const int threads = Threads(s->options_, s->p_.size());
  walls.BeginStep(s->geometries_, t, s->dt_, n);
  const std::size_t nchunks = (n + kChunk - 1) / kChunk;
  const bool zone_on = zone.Active(s->options_);
  const double dt = s->dt_, range_pad = reach.range_pad;
  const std::uint8_t* const frozen = zone.frozen.data();
  chunk_split.Prepare(nchunks, threads);
#pragma omp parallel num_threads(threads)
  {
    const double t0 = WallSeconds();
    const internal::KickArrays ka(p);
    const auto [ch_begin, ch_end] = chunk_split.Range(ThreadId(), NumThreads());
    for (std::size_t ch = ch_begin; ch < ch_end; ++ch) {
      double* loads = walls.ChunkLoads(ch, ng);  // Empty without geometry.
      const std::size_t end = std::min(n, (ch + 1) * kChunk);
      for (std::size_t i = ch * kChunk; i < end; ++i) {
        if (zone_on && frozen[i]) {
          // Frozen: its geometry contacts still load the walls, but it keeps its own force.
          if (ng > 0 && walls.Needed(i)) {
            const double f6[6] = {p.fx[i], p.fy[i], p.fz[i], p.tx[i], p.ty[i], p.tz[i]};
            const int c = p.contacts[i];
            walls.Contacts<kEnergy>(p, i, s->geometries_, s->materials_, dt, range_pad, &ledger,
                                    loads);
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
        neighbors.GatherReverse(p, i);
        if (ng > 0 && walls.Needed(i)) {
          walls.Contacts<kEnergy>(p, i, s->geometries_, s->materials_, dt, range_pad, &ledger,
                                  loads);
        }
        if (kick > 0.0) HalfKick(ka, i, kick, gx, gy, gz);
      }
    }
    chunk_split.Record(ThreadId(), WallSeconds() - t0);
  }
  chunk_split.Rebalance();
  walls.ReduceLoads(nchunks, &s->loads_);
}

void Simulation::Impl::ComputeForces(Simulation* s, bool accumulate, double kick) {
  const int threads = Threads(s->options_, s->p_.size());
  if (s->options_.track_energy) {
    s->stats_.touching_pairs =
        pairs.Compute<true>(s->p_, s->materials_, s->options_, s->dt_, reach.range_pad, threads,
                            &neighbors, &zone, &ledger);
    ParticlePass<true>(s, kick);
  } else {
    s->stats_.touching_pairs =
        pairs.Compute<false>(s->p_, s->materials_, s->options_, s->dt_, reach.range_pad, threads,
                             &neighbors, &zone, &ledger);
    ParticlePass<false>(s, kick);
  }
  if (!accumulate) ledger.ClearDissipation();
}

Status Simulation::Impl::Advance(Simulation* s) {
  const double dt = s->dt_, h = 0.5 * s->dt_;
  const double max_d2 = internal::KickDrift(s->p_, s->options_, dt, neighbors, zone, &pairs);
  s->time_ = static_cast<double>(s->step_ + 1) * dt;
  double mesh_move = 0.0;
  for (std::size_t g = 0; g < s->geometries_.size(); ++g) {
    mesh_move = std::max(
        mesh_move,
        (s->geometries_[g].motion.Displacement(s->time_) - walls.mesh_disp_build[g]).norm());
  }
  const double max_d = std::sqrt(max_d2);
  if (internal::NeedsRebuild(max_d, mesh_move, reach.skin)) {
    const bool sort = s->options_.sort_interval > 0 &&
                      s->step_ + 1 - neighbors.last_sort_step >= s->options_.sort_interval;
    SOILBIN_RETURN_IF_ERROR(BuildNeighbors(s, sort));
  }
  // Forces, then the second half kick, fused into the particle loop that gathers them.
  ComputeForces(s, /*accumulate=*/true, /*kick=*/h);
  if (s->options_.active_zone.enabled) {
    zone.Update(s->p_, s->options_, s->geometries_, walls.mesh_ids(), s->time_, s->dt_,
                (s->step_ + 1) % s->options_.active_zone.interval == 0, &pairs, &s->stats_);
  }
  return Status::Ok();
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
  return ledger.Sum(s->p_, s->options_.gravity, s->time_);
}

std::size_t Simulation::Impl::Bytes(const Simulation* s) const {
  const ParticleArrays& p = s->p_;
  std::size_t b = p.size() * (sizeof(std::int64_t) + 2 * sizeof(int) + 21 * sizeof(double));
  b += neighbors.Bytes() + pairs.Bytes() + walls.Bytes() + ledger.Bytes() + zone.Bytes();
  return b;
}

}  // namespace soilbin::dem
