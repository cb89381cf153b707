// Factories of the built-in effects, one per source file in this folder. Registering a new effect
// is one line here and one in effect_registry.cpp (docs/dem-adding-an-effect.md).
#ifndef SOILBIN_DEM_SRC_EFFECTS_BUILTIN_EFFECTS_H_
#define SOILBIN_DEM_SRC_EFFECTS_BUILTIN_EFFECTS_H_

#include <memory>

#include "soilbin/dem/effect.h"

namespace soilbin::dem::internal {

std::unique_ptr<ContactEffect> MakeEepaEffect();
std::unique_ptr<ContactEffect> MakeLinearCohesionEffect();
std::unique_ptr<ContactEffect> MakeRollingConstantTorqueEffect();
std::unique_ptr<ContactEffect> MakeRollingEpsdEffect();
std::unique_ptr<ContactEffect> MakeLiquidBridgeEffect();
std::unique_ptr<ContactEffect> MakeToolAdhesionEffect();
std::unique_ptr<ContactEffect> MakeHystereticSpringEffect();
std::unique_ptr<ContactEffect> MakeRateDampingEffect();

}  // namespace soilbin::dem::internal

#endif  // SOILBIN_DEM_SRC_EFFECTS_BUILTIN_EFFECTS_H_
