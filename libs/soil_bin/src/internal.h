// Internals shared by the soil-bin sources.
#ifndef SOILBIN_SOIL_BIN_SRC_INTERNAL_H_
#define SOILBIN_SOIL_BIN_SRC_INTERNAL_H_

#include "soilbin/dem/simulation.h"
#include "soilbin/soil_bin/soil_bin.h"

namespace soilbin::soil_bin {

struct BedMeasure {
  double mass = 0;               // kg.
  double surface_height = 0;     // m.
  double bulk_density = 0;       // kg/m3.
  double core_bulk_density = 0;  // kg/m3.
};
BedMeasure MeasureBed(const dem::ParticleArrays& p, const BinSettings& s, double solid_density);
double SolidDensity(const BinSettings& s);

}  // namespace soilbin::soil_bin

#endif  // SOILBIN_SOIL_BIN_SRC_INTERNAL_H_
