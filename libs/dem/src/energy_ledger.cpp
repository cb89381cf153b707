// The energy ledger's set-up and sums (energy_ledger.h).
#include "energy_ledger.h"

#include <fmt/format.h>

#include <algorithm>

namespace soilbin::dem::internal {

Status EnergyLedger::Setup(std::size_t n, const MaterialTable& materials) {
  const EffectCatalogue& cat = EffectCatalogue::Get();
  eff_slot_.assign(cat.effects().size(), -1);
  num_active_ = 0;
  for (int idx : materials.active_effects()) {
    if (num_active_ >= kMaxActiveEffects) {
      return InvalidArgumentError(
          fmt::format("more than {} distinct effects enabled", kMaxActiveEffects));
    }
    eff_slot_[idx] = num_active_++;
  }
  for (auto* v : {&acc_damp, &acc_fric, &acc_wgeom, &st_norm, &st_tang}) v->assign(n, 0.0);
  acc_eff.assign(n * kMaxActiveEffects, 0.0);
  st_eff.assign(n * kMaxActiveEffects, 0.0);
  return Status::Ok();
}

void EnergyLedger::ClearDissipation() {
  std::fill(acc_damp.begin(), acc_damp.end(), 0.0);
  std::fill(acc_fric.begin(), acc_fric.end(), 0.0);
  std::fill(acc_wgeom.begin(), acc_wgeom.end(), 0.0);
  std::fill(acc_eff.begin(), acc_eff.end(), 0.0);
}

void EnergyLedger::Permute(const std::vector<std::uint32_t>& order) {
  for (auto* v : {&acc_damp, &acc_fric, &acc_wgeom, &st_norm, &st_tang}) ApplyOrder(*v, order, 1);
  ApplyOrder(acc_eff, order, kMaxActiveEffects);
  ApplyOrder(st_eff, order, kMaxActiveEffects);
}

EnergyBudget EnergyLedger::Sum(const ParticleArrays& p, const Eigen::Vector3d& g,
                               double time) const {
  EnergyBudget e;
  e.time = time;
  e.effect_stored.assign(num_active_, 0.0);
  e.effect_dissipated.assign(num_active_, 0.0);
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
      for (int k = 0; k < num_active_; ++k) {
        e.effect_stored[k] += st_eff[i * kMaxActiveEffects + k];
        e.effect_dissipated[k] += acc_eff[i * kMaxActiveEffects + k];
      }
    }
  }
  for (int k = 0; k < num_active_; ++k) e.effect_dissipated[k] -= e.effect_stored[k];
  return e;
}

std::size_t EnergyLedger::Bytes() const {
  return (acc_damp.capacity() + acc_fric.capacity() + acc_wgeom.capacity() + acc_eff.capacity() +
          st_norm.capacity() + st_tang.capacity() + st_eff.capacity()) *
         8;
}

}  // namespace soilbin::dem::internal
