#include <algorithm>

#include "effects/builtin_effects.h"
#include "soilbin/dem/effect.h"

namespace soilbin::dem {

const char* ToString(EffectStage stage) {
  return stage == EffectStage::kNormalLaw ? "normal_law" : "force";
}

EffectCatalogue::EffectCatalogue() {
  // The catalogue order is the order effects run in within a contact (after normal laws), so it
  // is part of the results: append new effects at the end.
  effects_.push_back(internal::MakeRollingConstantTorqueEffect());
  effects_.push_back(internal::MakeRollingEpsdEffect());
  effects_.push_back(internal::MakeEepaEffect());
  effects_.push_back(internal::MakeLinearCohesionEffect());
  effects_.push_back(internal::MakeLiquidBridgeEffect());
  effects_.push_back(internal::MakeToolAdhesionEffect());
  effects_.push_back(internal::MakeHystereticSpringEffect());
  effects_.push_back(internal::MakeRateDampingEffect());
  for (const auto& e : effects_) {
    SOILBIN_CHECK_LE(e->info().state_size, kMaxEffectState) << e->info().name;
    SOILBIN_CHECK_LE(static_cast<int>(e->info().parameters.size()), kMaxEffectParams);
    if (!e->info().strength_parameter.empty()) {
      bool found = false;
      for (const auto& p : e->info().parameters) found |= p.name == e->info().strength_parameter;
      SOILBIN_CHECK(found) << e->info().name << ": strength parameter not among the parameters";
    }
  }
}

const EffectCatalogue& EffectCatalogue::Get() {
  static const EffectCatalogue* catalogue = new EffectCatalogue();
  return *catalogue;
}

int EffectCatalogue::IndexOf(std::string_view name) const {
  for (std::size_t i = 0; i < effects_.size(); ++i) {
    if (effects_[i]->info().name == name) return static_cast<int>(i);
  }
  return -1;
}

const ContactEffect* EffectCatalogue::Find(std::string_view name) const {
  const int i = IndexOf(name);
  return i < 0 ? nullptr : effects_[i].get();
}

}  // namespace soilbin::dem
