// The pair forces: the blocked distance test and the contact law over the half list
// (pair_forces.h).
#include "pair_forces.h"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "contact_law.h"

namespace soilbin::dem::internal {

void PairForces::PackAll(const ParticleArrays& p, int threads) {
  const std::size_t n = p.size();
  pos_.resize(n);
  vel_.resize(n);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t i = 0; i < n; ++i) Pack(p, i);
}

template <bool kEnergy>
std::size_t PairForces::Compute(ParticleArrays& p, const MaterialTable& mt,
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
  ContactState* const nstate = nl->nl_state.data();
  const PairModel& pm0 = mt.model(0, 0);
  // Active zone: pairs of two frozen particles are skipped (their history and reverse slot keep
  // what they held); a frozen owner's own sums are not written (it keeps the force it froze with).
  const bool zone = zone_state->Active(options);
  const std::uint8_t* const fr = zone_state->frozen.data();
  std::uint8_t* const wk = zone_state->wake.data();
  const double rest2 = options.active_zone.rest_speed * options.active_zone.rest_speed;
  constexpr std::uint32_t kListBlock = 64;  // Pairs tested per block of i's list.
  std::size_t touching = 0;
  // Pass 1, each pair once (by the particle with the smaller id): the force and torque on i are
  // summed in list order right away; what j receives is written to j's reverse buffer.
  split_.Prepare(n, threads);
#pragma omp parallel num_threads(threads) reduction(+ : touching)
  {
    const double t0 = WallSeconds();
    const auto [i_begin, i_end] = split_.Range(ThreadId(), NumThreads());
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
      EnergyLedger::Tally tally;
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
              nl->ReleasePair<kEnergy>(k, &tally);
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
          if (!internal::ComputeContact<kEnergy>(in, pm, &nstate[k], nl->EffectState(k),
                                                 nl->EnergySlot<kEnergy>(k), &o, &eo)) {
            if (ntouch[k]) nl->ReleasePair<kEnergy>(k, &tally);
            nl->ClearPair(k);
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
            ledger->Add(eo, pm, &tally);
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
        ledger->BookPairs(i, tally, /*keep_stored=*/fi);
      }
    }
    split_.Record(ThreadId(), WallSeconds() - t0);
  }
  split_.Rebalance();
  (void)nm;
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
