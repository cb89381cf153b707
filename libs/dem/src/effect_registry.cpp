#include <algorithm>

#include "effects/builtin_effects.h"
#include "soilbin/dem/effect.h"

// Generated at build time (libs/dem/CMakeLists.txt): the registered effects, in order.
#include "effect_list.inc"

namespace soilbin::dem {

const char* ToString(EffectStage stage) {
  return stage == EffectStage::kNormalLaw ? "normal_law" : "force";
}

EffectCatalogue::EffectCatalogue() {
  // The generated table is sorted by the effects' order keys (builtin_effects.h).
  int last_order = 0;
  for (const internal::RegisteredEffect& r : internal::kRegisteredEffects) {
    SOILBIN_CHECK_GT(r.order, last_order) << r.source << ": order keys must be distinct";
    last_order = r.order;
    effects_.push_back(r.make());
  }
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
