// Registration of the built-in effects, one per source file in this folder.
//
// An effect's file ends with one line at namespace soilbin::dem::internal scope,
//   SOILBIN_REGISTER_EFFECT(RateDamping, 80);
// naming its class and its order key (a positive integer, distinct from every other effect's).
// The build (cmake/GenerateEffectList.cmake, run by libs/dem/CMakeLists.txt whenever a file here
// changes) reads these lines and writes effect_list.inc: the factories sorted by key, which
// effect_registry.cpp builds the catalogue from. The key is the order effects run in within a
// contact (after the normal laws), so it is part of the results: a new effect takes a key after
// the others, and adding one touches no other file (docs/dem-adding-an-effect.md).
#ifndef SOILBIN_DEM_SRC_EFFECTS_BUILTIN_EFFECTS_H_
#define SOILBIN_DEM_SRC_EFFECTS_BUILTIN_EFFECTS_H_

#include <memory>

#include "soilbin/dem/effect.h"

// The line must start the line and be written exactly so: the build reads it as text.
#define SOILBIN_REGISTER_EFFECT(Class, order)                    \
  std::unique_ptr<ContactEffect> MakeRegisteredEffect##Class() { \
    return std::make_unique<Class>();                            \
  }                                                              \
  static_assert((order) > 0, #Class ": the order key must be a positive integer")

namespace soilbin::dem::internal {

// One entry of the generated table.
struct RegisteredEffect {
  int order;
  const char* source;  // The effect's file, for messages.
  std::unique_ptr<ContactEffect> (*make)();
};

}  // namespace soilbin::dem::internal

#endif  // SOILBIN_DEM_SRC_EFFECTS_BUILTIN_EFFECTS_H_
