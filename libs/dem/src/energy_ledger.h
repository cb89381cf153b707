// The energy ledger (docs/dem-engine.md "Energy ledger"): per particle, what its contacts store
// now and what they have dissipated or received from the geometry since the start, written by
// the pair and wall-contact loops (only with track_energy; without it every array is empty of
// meaning and nothing is written) and summed over the particles by Sum.
//
// Contract: each particle's entries are written only by the loop iteration that owns the
// particle (the pair loop's owner i, the wall loop's particle i), so the sums are independent of
// the thread count. Stored energies are replaced every step (st_*), dissipated ones accumulate
// (acc_*). Per contact, the pieces come from ContactEnergyOut (contact_law.h); a Tally collects one
// particle's contacts in list order and is booked once.
#ifndef SOILBIN_DEM_SRC_ENERGY_LEDGER_H_
#define SOILBIN_DEM_SRC_ENERGY_LEDGER_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "contact_law.h"
#include "engine_common.h"
#include "soilbin/core/status.h"
#include "soilbin/dem/material.h"
#include "soilbin/dem/simulation.h"

namespace soilbin::dem::internal {

class EnergyLedger {
 public:
  // One particle's contacts this step, summed in the order they are evaluated.
  struct Tally {
    double norm = 0, tang = 0, damp = 0, fric = 0, wgeom = 0;
    double eff_w[kMaxActiveEffects] = {0, 0, 0, 0}, eff_s[kMaxActiveEffects] = {0, 0, 0, 0};
  };

  // Sizes the arrays for n particles and gives each enabled effect (the table's active
  // effects) an energy slot; an error when more than kMaxActiveEffects are enabled.
  Status Setup(std::size_t n, const MaterialTable& materials);
  // Adds one contact's energy pieces (pm: its pair model, for the effects' slots).
  void Add(const ContactEnergyOut& eo, const PairModel& pm, Tally* t) const {
    t->norm += eo.stored_normal;
    t->tang += eo.stored_tangential;
    t->damp += eo.damping_loss;
    t->fric += eo.friction_loss;
    for (int e = 0; e < pm.num_effects; ++e) {
      const int slot = eff_slot_[pm.effects[e].catalogue_index];
      t->eff_w[slot] += eo.effect_work[e];
      t->eff_s[slot] += eo.effect_stored[e];
    }
  }
  // Books particle i's pair tally: stored energies replaced (unless `keep_stored`: a frozen
  // owner keeps what it froze with), dissipation added.
  void BookPairs(std::size_t i, const Tally& t, bool keep_stored) {
    if (!keep_stored) {
      st_norm[i] = t.norm;
      st_tang[i] = t.tang;
    }
    acc_damp[i] += t.damp;
    acc_fric[i] += t.fric;
    for (int e = 0; e < num_active_; ++e) {
      acc_eff[i * kMaxActiveEffects + e] += t.eff_w[e];
      if (!keep_stored) st_eff[i * kMaxActiveEffects + e] = t.eff_s[e];
    }
  }
  // Books particle i's wall tally (after its pairs): everything added.
  void BookWalls(std::size_t i, const Tally& t) {
    st_norm[i] += t.norm;
    st_tang[i] += t.tang;
    acc_damp[i] += t.damp;
    acc_fric[i] += t.fric;
    acc_wgeom[i] += t.wgeom;
    for (int e = 0; e < num_active_; ++e) {
      acc_eff[i * kMaxActiveEffects + e] += t.eff_w[e];
      st_eff[i * kMaxActiveEffects + e] += t.eff_s[e];
    }
  }
  // Zeroes the accumulated dissipation (the forces at Initialize are not a step).
  void ClearDissipation();
  // Moves every particle's entries into the new order (new i is old order[i]).
  void Permute(const std::vector<std::uint32_t>& order);
  // The budget at `time`: kinetic and gravitational energy from the particles, the contacts'
  // terms from the ledger (zero when it is empty).
  EnergyBudget Sum(const ParticleArrays& p, const Eigen::Vector3d& gravity, double time) const;
  std::size_t Bytes() const;
  int num_active() const { return num_active_; }

  // Per particle (checkpointed): accumulated dissipation and geometry work, stored now; acc_eff
  // and st_eff hold kMaxActiveEffects slots per particle.
  std::vector<double> acc_damp, acc_fric, acc_wgeom, acc_eff;
  std::vector<double> st_norm, st_tang, st_eff;

 private:
  std::vector<int> eff_slot_;  // Catalogue index -> energy slot (or -1).
  int num_active_ = 0;
};

}  // namespace soilbin::dem::internal

#endif  // SOILBIN_DEM_SRC_ENERGY_LEDGER_H_
