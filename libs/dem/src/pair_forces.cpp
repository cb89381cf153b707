// The pair forces: the blocked distance test and the contact law over the half list
// (pair_forces.h).
#include "pair_forces.h"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "contact_law.h"
#include "pair_kernel.h"

namespace soilbin::dem::internal {

void PairForces::PackAll(const ParticleArrays& p, const NeighborList& nl, Precision precision,
                         int threads) {
  const std::size_t n = p.size();
  mixed_ = precision == Precision::kMixed;
  vel_.resize(n);
  // The array the other mode reads is released, so Bytes() counts what a run uses.
  if (mixed_) {
    std::vector<PackedPosition>().swap(pos_);
    off_.resize(n);
    sep0_.resize(nl.nl_j.size());
  } else {
    std::vector<PackedOffset>().swap(off_);
    std::vector<PairSeparation>().swap(sep0_);
    pos_.resize(n);
  }
  const double* const xr = nl.xr.data();
  const double* const yr = nl.yr.data();
  const double* const zr = nl.zr.data();
  const std::uint32_t* const noff = nl.nl_offset.data();
  const std::uint32_t* const nj = nl.nl_j.data();
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t i = 0; i < n; ++i) {
    PackVelocity(p, i);
    if (!mixed_) {
      pos_[i] = {p.x[i], p.y[i], p.z[i], p.radius[i]};
      continue;
    }
    // The same statements as the drift's (integrator.cpp), so a run loaded from a checkpoint
    // reads the bits an uninterrupted one does.
    const double dx = p.x[i] - xr[i], dy = p.y[i] - yr[i], dz = p.z[i] - zr[i];
    off_[i] = {static_cast<float>(dx), static_cast<float>(dy), static_cast<float>(dz),
               static_cast<float>(p.radius[i])};
    for (std::uint32_t k = noff[i]; k < noff[i + 1]; ++k) {
      const std::uint32_t j = nj[k];
      sep0_[k] = {static_cast<float>(xr[i] - xr[j]), static_cast<float>(yr[i] - yr[j]),
                  static_cast<float>(zr[i] - zr[j])};
    }
  }
}

template <bool kEnergy>
std::size_t PairForces::Compute(ParticleArrays& p, const MaterialTable& mt,
                                const SimulationOptions& options, double dt, double range_pad,
                                int threads, NeighborList* nl, ActiveZone* zone_state,
                                EnergyLedger* ledger) {
  // The active zone's tests compiled out when no particle is frozen (the usual case).
  const bool zone = zone_state->Active(options);
  if (mixed_) {
    return zone ? Loop<kEnergy, true, true>(p, mt, options, dt, range_pad, threads, nl, zone_state,
                                            ledger)
                : Loop<kEnergy, false, true>(p, mt, options, dt, range_pad, threads, nl, zone_state,
                                             ledger);
  }
  return zone ? Loop<kEnergy, true, false>(p, mt, options, dt, range_pad, threads, nl, zone_state,
                                           ledger)
              : Loop<kEnergy, false, false>(p, mt, options, dt, range_pad, threads, nl, zone_state,
                                            ledger);
}

template <bool kEnergy, bool kZone, bool kMixed>
std::size_t PairForces::Loop(ParticleArrays& p, const MaterialTable& mt,
                             const SimulationOptions& options, double dt, double range_pad,
                             int threads, NeighborList* nl, ActiveZone* zone_state,
                             EnergyLedger* ledger) {
  const std::size_t n = p.size();
  const int nm = mt.num_materials();
  // Without an effect that acts before touching (range_pad = 0: rolling resistance, EEPA,
  // cohesion ... act only in contact) no pair interacts apart: the distance decides alone and the
  // pair model is looked up only for touching pairs. A pair that stays apart has a cleared history
  // already, so this skips only work whose result is discarded (bit-identical).
  const bool any_effects = !mt.active_effects().empty() && range_pad > 0.0;
  const PackedPosition* const pos = pos_.data();
  const PackedOffset* const off = off_.data();
  const PairSeparation* const sep0 = sep0_.data();
  const PackedVelocity* const vel = vel_.data();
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
  const std::uint32_t* const noff = nl->nl_offset.data();
  const std::uint32_t* const nj = nl->nl_j.data();
  const std::uint32_t* const rpos = nl->rev_pos.data();
  std::uint8_t* const ntouch = nl->nl_touch.data();
  std::uint8_t* const rtouch = nl->rev_touch.data();
  double* const rbuf = nl->rev_buf.data();
  LocalSums* const lsum = nl->local_sums.data();
  ContactState* const nstate = nl->nl_state.data();
  const PairModel& pm0 = mt.model(0, 0);
  // Active zone: pairs of two frozen particles are skipped (their history and reverse slot keep
  // what they held); a frozen owner's own sums are not written (it keeps the force it froze with).
  constexpr bool zone = kZone;
  const std::uint8_t* const fr = zone_state->frozen.data();
  std::uint8_t* const wk = zone_state->wake.data();
  const double rest2 = options.active_zone.rest_speed * options.active_zone.rest_speed;
  constexpr std::uint32_t kBlock = PairBlock::kLanes;  // Kept pairs per block, at most ...
  constexpr std::uint32_t kMinRoom = 8;  // ... and at least kBlock - kMinRoom (or the range's end).
  // The vectorised kernel (pair_kernel.h) takes the touching pairs whose model it covers, with
  // the ledger off: kVecHm (no effects) or kVecEpsd (rolling_epsd alone); the rest stay scalar.
  vec_kind_.assign(static_cast<std::size_t>(nm) * nm, kScalar);
  if constexpr (!kEnergy) {
    for (int a = 0; a < nm; ++a) {
      for (int b = 0; b < nm; ++b) vec_kind_[a * nm + b] = VectorKind(mt.model(a, b));
    }
  }
  const std::uint8_t* const vkind = vec_kind_.data();
  std::size_t touching = 0;
  // Each pair once (by the particle with the smaller id): the force and torque on i are summed
  // in list order; what j receives is added to j's local sums (a local pair: j in i's scatter
  // chunk) or written to j's reverse buffer (neighbor_list.h). The threads take whole scatter
  // chunks, so only the chunk's thread writes a particle's local sums.
  const std::size_t chunk = nl->scatter_chunk();
  const std::size_t nchunks = (n + chunk - 1) / chunk;
  split_.Prepare(nchunks, threads);
#pragma omp parallel num_threads(threads) reduction(+ : touching)
  {
    const double t0 = WallSeconds();
    const auto [ch_begin, ch_end] = split_.Range(ThreadId(), NumThreads());
    const std::size_t i_begin = std::min(n, ch_begin * chunk);
    const std::size_t i_end = std::min(n, ch_end * chunk);
    // The owners' pairs are contiguous in the list, so the thread walks its range of the list
    // in blocks of up to kBlock kept pairs, across owners: enough touching pairs per block for
    // the vector kernel (an owner lists about 6). The running sums of the owner `io`, written
    // (unless it is frozen) when the walk passes its last pair, so every owner's sum keeps its list
    // order.
    std::size_t io = i_begin;
    double fx = 0, fy = 0, fz = 0, tx = 0, ty = 0, tz = 0;
    int c = 0;
    EnergyLedger::Tally tally;
    const auto finish_owner = [&]() {
      const bool f = zone && fr[io] != 0;
      if (!f) {
        pfx[io] = fx;
        pfy[io] = fy;
        pfz[io] = fz;
        ptx[io] = tx;
        pty[io] = ty;
        ptz[io] = tz;
        pcon[io] = c;
      }
      if constexpr (kEnergy) {
        // A frozen owner keeps the stored energy it froze with (its pairs with frozen particles
        // are not evaluated); what its pairs with moving ones dissipate is booked.
        ledger->BookPairs(io, tally, /*keep_stored=*/f);
        tally = EnergyLedger::Tally();
      }
      fx = fy = fz = tx = ty = tz = 0;
      c = 0;
      ++io;
    };
    // A pair that no longer interacts: its history released (with what the ledger books for it),
    // its touch flags cleared and (a cross-chunk pair) j's reverse slot zeroed.
    const auto release = [&](std::uint32_t k, std::uint32_t rp) {
      if (ntouch[k]) nl->ReleasePair<kEnergy>(k, &tally);
      nl->ClearPair(k);
      ntouch[k] = 0;
      if (rp != kLocalPair) {
        rtouch[rp] = 0;
        std::fill_n(rbuf + 6 * static_cast<std::size_t>(rp), 6, 0.0);
      }
    };
    // What j receives of a pair that acts: added to j's local sums (a local pair; not while j
    // is frozen) or written to its reverse slot.
    const auto to_j = [&](std::uint32_t j, std::uint32_t rp, double fxj, double fyj, double fzj,
                          double txj, double tyj, double tzj, bool over) {
      if (rp == kLocalPair) {
        if (zone && fr[j] != 0) return;
        LocalSums& a = lsum[j];
        a.fx += fxj;
        a.fy += fyj;
        a.fz += fzj;
        a.tx += txj;
        a.ty += tyj;
        a.tz += tzj;
        a.contacts += over ? 1 : 0;
        return;
      }
      double* rb = rbuf + 6 * static_cast<std::size_t>(rp);
      rb[0] = fxj;
      rb[1] = fyj;
      rb[2] = fzj;
      rb[3] = txj;
      rb[4] = tyj;
      rb[5] = tzj;
    };
    PairBlock blk;
    if (nm == 1 && !kEnergy) {
      // One material (the usual bed): the model's lanes are set once, not per pair.
      const PairModel& pm = pm0;
      const bool epsd = VectorKind(pm) == kVecEpsd;
      for (int l = 0; l < PairBlock::kLanes; ++l) {
        blk.e_star[l] = pm.e_star;
        blk.g_star[l] = pm.g_star;
        blk.damping[l] = pm.damping;
        blk.friction[l] = pm.friction;
        if (epsd) {
          blk.mu_r[l] = pm.effects[0].params[rolling_epsd::kCoefficient];
          blk.stiffness_factor[l] = pm.effects[0].params[rolling_epsd::kStiffnessFactor];
        }
      }
    }
    const std::uint32_t k_begin = i_begin < i_end ? noff[i_begin] : 0;
    const std::uint32_t k_end = i_begin < i_end ? noff[i_end] : 0;
    std::uint32_t k = k_begin;  // The distance test's next pair ...
    std::size_t it = i_begin;   // ... and its owner.
    while (k < k_end) {
      // First the distance test alone, which keeps the pairs that touch, touched last step (to
      // be released) or may interact apart (effects with a range); then the contact law on
      // those, in list order. Half the listed pairs of a bed touch, so a branch on the distance
      // inside the force loop is mispredicted about every other pair. The block fills owner by
      // owner until it holds nearly kBlock kept pairs (a fixed count of listed pairs gave the
      // kernel about half that); where a block ends changes no result (each pair's arithmetic
      // is its own, and every sum keeps list order).
      std::uint32_t keep[kBlock];
      std::uint32_t owner[kBlock];
      double sep[kBlock][4];  // dx, dy, dz, r_j.
      std::uint32_t nk = 0;
      while (k < k_end && nk + kMinRoom <= kBlock) {
        while (noff[it + 1] <= k) ++it;
        // At most the lanes left: every tested pair may be kept.
        const std::uint32_t ke = std::min<std::uint32_t>(noff[it + 1], k + (kBlock - nk));
        // The owner's record: the positions in double, or (kMixed) its float offset.
        PackedPosition qi{};
        PackedOffset qo{};
        if constexpr (kMixed) {
          qo = off[it];
        } else {
          qi = pos[it];
        }
        const bool fi = kZone && fr[it] != 0;
        for (; k < ke; ++k) {
          const std::uint32_t j = nj[k];
          // The gather below reads j's velocity record after this block's distance tests:
          // requested now, the line is in cache by then (the misses on it were the pair loop's
          // largest cost). No effect on any result.
          __builtin_prefetch(&vel[j]);
          // With the ledger on there is no gather: j's reverse slot requested here, as the
          // energy-free path does in its gather below.
          if constexpr (kEnergy) {
            if (rpos[k] != kLocalPair) {
              __builtin_prefetch(rbuf + 6 * static_cast<std::size_t>(rpos[k]), 1);
            }
          }
          double dx, dy, dz, rj;
          bool overlap;
          if constexpr (kMixed) {
            // s_ij = (x_i^ref - x_j^ref) + (d_i - d_j), every term small (Precision): the test
            // in float; j's radius in double comes with its velocity record, for kept pairs.
            const PackedOffset& qj = off[j];
            const PairSeparation& s0 = sep0[k];
            const float ex = s0.x + (qo.dx - qj.dx), ey = s0.y + (qo.dy - qj.dy),
                        ez = s0.z + (qo.dz - qj.dz);
            const float cut = qo.r + qj.r;
            overlap = ex * ex + ey * ey + ez * ez < cut * cut;
            dx = ex;
            dy = ey;
            dz = ez;
            rj = 0.0;
          } else {
            const PackedPosition& qj = pos[j];
            dx = qi.x - qj.x;
            dy = qi.y - qj.y;
            dz = qi.z - qj.z;
            const double cut = qi.r + qj.r;
            overlap = dx * dx + dy * dy + dz * dz < cut * cut;
            rj = qj.r;
          }
          keep[nk] = k;
          owner[nk] = static_cast<std::uint32_t>(it);
          sep[nk][0] = dx;
          sep[nk][1] = dy;
          sep[nk][2] = dz;
          sep[nk][3] = rj;
          bool kept = overlap | (ntouch[k] != 0) | any_effects;
          if constexpr (kZone) kept &= !(fi && fr[j] != 0);
          nk += static_cast<std::uint32_t>(kept);
        }
      }
      // The kernel's lanes: HM pairs from the front of the block, EPSD pairs from the back;
      // lane[a] < 0 for a pair the scalar law computes.
      int lane[kBlock];
      int n_hm = 0, e_begin = static_cast<int>(kBlock);
      if constexpr (!kEnergy) {
        for (std::uint32_t a = 0; a < nk; ++a) {
          const std::uint32_t k = keep[a], i = owner[a], j = nj[k];
          // The scatter writes a cross-chunk pair's reverse slot after the kernel: requested
          // now (kept pairs only; the others write nothing).
          if (rpos[k] != kLocalPair) {
            __builtin_prefetch(rbuf + 6 * static_cast<std::size_t>(rpos[k]), 1);
          }
          const double dx = sep[a][0], dy = sep[a][1], dz = sep[a][2];
          const double rj = kMixed ? vel[j].r : sep[a][3];
          const double ri = kMixed ? vel[i].r : pos[i].r;
          const double d2 = dx * dx + dy * dy + dz * dz;
          const double cut = ri + rj;
          const std::uint8_t kind = vkind[nm == 1 ? 0 : pmat[i] * nm + pmat[j]];
          if (kind == kScalar || !(d2 < cut * cut)) {
            lane[a] = -1;
            continue;
          }
          const int l = kind == kVecHm ? n_hm++ : --e_begin;
          lane[a] = l;
          const PackedVelocity& ui = vel[i];
          const PackedVelocity& uj = vel[j];
          blk.dx[l] = dx;
          blk.dy[l] = dy;
          blk.dz[l] = dz;
          blk.d2[l] = d2;
          blk.ri[l] = ri;
          blk.rj[l] = rj;
          blk.imi[l] = ui.inv_mass;
          blk.imj[l] = uj.inv_mass;
          blk.vix[l] = ui.vx;
          blk.viy[l] = ui.vy;
          blk.viz[l] = ui.vz;
          blk.wix[l] = ui.wx;
          blk.wiy[l] = ui.wy;
          blk.wiz[l] = ui.wz;
          blk.vjx[l] = uj.vx;
          blk.vjy[l] = uj.vy;
          blk.vjz[l] = uj.vz;
          blk.wjx[l] = uj.wx;
          blk.wjy[l] = uj.wy;
          blk.wjz[l] = uj.wz;
          if (nm != 1) {
            const PairModel& pm = mt.model(pmat[i], pmat[j]);
            blk.e_star[l] = pm.e_star;
            blk.g_star[l] = pm.g_star;
            blk.damping[l] = pm.damping;
            blk.friction[l] = pm.friction;
            if (kind == kVecEpsd) {
              const double* prm = pm.effects[0].params.data();
              blk.mu_r[l] = prm[rolling_epsd::kCoefficient];
              blk.stiffness_factor[l] = prm[rolling_epsd::kStiffnessFactor];
            }
          }
          const double* sh = nstate[k].shear;
          blk.sx[l] = sh[0];
          blk.sy[l] = sh[1];
          blk.sz[l] = sh[2];
          if (kind == kVecEpsd) {
            const double* m = nl->EffectState(k);
            blk.mx[l] = m[rolling_epsd::kTorqueX];
            blk.my[l] = m[rolling_epsd::kTorqueY];
            blk.mz[l] = m[rolling_epsd::kTorqueZ];
          }
        }
        if (n_hm > 0) PairKernel(&blk, 0, n_hm, dt, /*epsd=*/false);
        if (e_begin < static_cast<int>(kBlock)) {
          PairKernel(&blk, e_begin, static_cast<int>(kBlock), dt, /*epsd=*/true);
        }
      }
      for (std::uint32_t a = 0; a < nk; ++a) {
        const std::uint32_t k = keep[a];
        const std::uint32_t j = nj[k];
        while (io < owner[a]) finish_owner();
        const std::size_t i = io;
        const bool fi = zone && fr[i] != 0;
        const std::uint32_t rp = rpos[k];
        if (!kEnergy && lane[a] >= 0) {
          // The kernel's result for this pair, applied exactly as the scalar one below.
          const int l = lane[a];
          if (blk.act[l] == 0) {
            release(k, rp);
            continue;
          }
          double* sh = nstate[k].shear;
          sh[0] = blk.sx[l];
          sh[1] = blk.sy[l];
          sh[2] = blk.sz[l];
          if (l >= e_begin) {
            double* m = nl->EffectState(k);
            m[rolling_epsd::kTorqueX] = blk.mx[l];
            m[rolling_epsd::kTorqueY] = blk.my[l];
            m[rolling_epsd::kTorqueZ] = blk.mz[l];
          }
          if (zone && fi != (fr[j] != 0)) {
            const PackedVelocity& u = vel[fi ? j : i];
            if (Eigen::Vector3d(u.vx, u.vy, u.vz).squaredNorm() > rest2) {
              std::atomic_ref<std::uint8_t>(wk[fi ? i : j]).store(1, std::memory_order_relaxed);
            }
          }
          ntouch[k] = 2;
          if (rp != kLocalPair) rtouch[rp] = 2;
          ++touching;
          ++c;
          fx += blk.fx[l];
          fy += blk.fy[l];
          fz += blk.fz[l];
          tx += blk.tix[l];
          ty += blk.tiy[l];
          tz += blk.tiz[l];
          to_j(j, rp, -blk.fx[l], -blk.fy[l], -blk.fz[l], blk.tjx[l], blk.tjy[l], blk.tjz[l],
               /*over=*/true);
          continue;
        }
        const double dx = sep[a][0], dy = sep[a][1], dz = sep[a][2];
        const double rj = kMixed ? vel[j].r : sep[a][3];
        const double d2 = dx * dx + dy * dy + dz * dz;
        const double ri = kMixed ? vel[i].r : pos[i].r;
        const int mi = pmat[i];
        const double cut = ri + rj;
        if (d2 >= cut * cut && (!any_effects || mt.model(mi, pmat[j]).num_effects == 0)) {
          // A pair that stays apart writes nothing: its reverse slot is zero and rev_touch 0.
          if (ntouch[k]) {
            nl->ReleasePair<kEnergy>(k, &tally);
            ntouch[k] = 0;
            if (rp != kLocalPair) {
              rtouch[rp] = 0;
              std::fill_n(rbuf + 6 * static_cast<std::size_t>(rp), 6, 0.0);
            }
          }
          continue;
        }
        // One material (the usual bed): no per-pair lookup of j's material.
        const PairModel& pm = nm == 1 ? pm0 : mt.model(mi, pmat[j]);
        const PackedVelocity& ui = vel[i];
        const PackedVelocity& uj = vel[j];
        ContactInput in;
        in.d = Eigen::Vector3d(dx, dy, dz);
        in.dist = std::sqrt(d2);
        in.r_i = ri;
        in.r_j = rj;
        in.m_eff = 1.0 / (ui.inv_mass + uj.inv_mass);
        in.r_eff = ri * rj / cut;
        in.v_i = Eigen::Vector3d(ui.vx, ui.vy, ui.vz);
        in.v_j = Eigen::Vector3d(uj.vx, uj.vy, uj.vz);
        in.w_i = Eigen::Vector3d(ui.wx, ui.wy, ui.wz);
        in.w_j = Eigen::Vector3d(uj.wx, uj.wy, uj.wz);
        in.dt = dt;
        ContactOut o;
        ContactEnergyOut eo;
        if (!internal::ComputeContact<kEnergy>(in, pm, &nstate[k], nl->EffectState(k),
                                               nl->EnergySlot<kEnergy>(k), &o, &eo)) {
          release(k, rp);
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
        if (rp != kLocalPair) rtouch[rp] = t;
        touching += over ? 1 : 0;
        c += over ? 1 : 0;
        fx += o.force_i.x();
        fy += o.force_i.y();
        fz += o.force_i.z();
        tx += o.torque_i.x();
        ty += o.torque_i.y();
        tz += o.torque_i.z();
        to_j(j, rp, -o.force_i.x(), -o.force_i.y(), -o.force_i.z(), o.torque_j.x(), o.torque_j.y(),
             o.torque_j.z(), over);
        if constexpr (kEnergy) {
          ledger->Add(eo, pm, &tally);
        }
      }
    }
    while (io < i_end) finish_owner();
    split_.Record(ThreadId(), WallSeconds() - t0);
  }
  split_.Rebalance();
  (void)ledger;
  return touching;
}

template std::size_t PairForces::Compute<false>(ParticleArrays&, const MaterialTable&,
                                                const SimulationOptions&, double, double, int,
                                                NeighborList*, ActiveZone*, EnergyLedger*);
template std::size_t PairForces::Compute<true>(ParticleArrays&, const MaterialTable&,
                                               const SimulationOptions&, double, double, int,
                                               NeighborList*, ActiveZone*, EnergyLedger*);

}  // namespace soilbin::dem::internal
