// Internals shared by the soil-bin sources.
#ifndef SOILBIN_SOIL_BIN_SRC_INTERNAL_H_
#define SOILBIN_SOIL_BIN_SRC_INTERNAL_H_

#include <vector>

#include "soilbin/dem/geometry.h"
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

// The shank's parameters at its start position for condition `c`: the tip at start_x, width / 2,
// surface - depth (shank_carve.cpp).
dem::ShankParameters ShankAt(const BinSettings& s, const BedSummary& bed, const Condition& c);
// A bed particle that a run removes before it starts: its centre inside the closed convex shank
// mesh, or the sphere touching it.
bool InsideOrTouching(const std::vector<dem::Triangle>& tris, const Eigen::Vector3d& x,
                      double radius);

// The bin's walls up to `top`: the open box (bin.0 bottom, bin.1 back x = 0, bin.2 front end
// x = L, bin.3 side y = 0, bin.4 side y = W) in `material`; with the mirror plane the box's y = 0
// side is replaced by the plane "mirror" at y = W / 2 (normal +y) in the plane's own material,
// and bin.3 is absent (bin_walls.cpp). A run's walls are kWallMaterial (AddWallMaterial); the
// bed's preparation, which never has a variant, keeps the tool material (and so its bed hash).
std::vector<dem::GeometrySpec> BinWalls(const BinSettings& s, double top,
                                        const std::string& material);
// Adds kWallMaterial to `model`: a copy of the tool material, and a copy of every pair with the
// tool material in which the tool is replaced by the walls (the soil-walls pair is the soil-tool
// pair as `model` has it; a tool-tool pair gives tool-walls and walls-walls). Call it on the
// physics as written, before ApplyVariant, so that the walls keep the baseline contact.
void AddWallMaterial(const BinSettings& s, dem::Scenario* model);
// With the mirror plane: adds its material (the soil's density and Poisson's ratio, 1e6 x the
// stiffest material's shear modulus: rigid) and its pairs (with the soil: the soil-soil pair's
// restitution, no friction, no rolling resistance, no effects) to `model`. Nothing without it.
void AddMirrorMaterial(const BinSettings& s, dem::Scenario* model);

}  // namespace soilbin::soil_bin

#endif  // SOILBIN_SOIL_BIN_SRC_INTERNAL_H_
