// The virtual soil column shared by the cone penetrometer and the confined compression tests, and
// the pieces every calibration virtual test uses: which materials of the soil model play soil and
// tool, the triangle meshes of the apparatus, and the quasi-static check.
//
// A soil model is a dem::Scenario used as a template: only its materials, pairs and
// options.damping are read (its particles, geometry, duration and outputs are ignored), so a
// calibration can change one pair property and call the tests again.
//
// Bed preparation (PrepareBed): spheres are placed on a loose lattice inside a vertical cylinder
// (diameter `container_diameter`, floor z = 0), staggered layer by layer and jittered from `seed`
// (SplitMix64), with diameters uniform in d (1 +/- diameter_spread). They settle under gravity
// until the mean speed is below `settle_speed` (after at least `settle_min_time`). The number of
// spheres is chosen so that the bed settles to about `bed_height` at an assumed solid fraction of
// 0.59 (the poured packing of frictional spheres); the reached height, solid fraction and bulk
// density are reported. The article compacted its column to 1.34 Mg/m3 (solid fraction 0.616 at
// 2177 kg/m3); `fill_friction_scale` < 1 lowers the soil-soil friction during the fill only, the
// usual way to pour a denser bed (frictionless spheres settle near random close packing, 0.64).
//
// The bed surface is the mean over square columns of side 2 d (those whose centre lies inside
// 0.8 R) of the highest particle top (z + r) in the column. Bulk density = particle mass /
// (pi R^2 surface). The result depends only on the soil model, the BedOptions and the seed, so a
// bed can be cached: with `cache_directory` set the settled particles are written to
// bed_<hash>.ckpt (a dem checkpoint carrying the hash of everything that shaped the bed) and read
// back by the next test that asks for the same bed.
#ifndef SOILBIN_CALIBRATION_TESTS_BED_H_
#define SOILBIN_CALIBRATION_TESTS_BED_H_

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/dem/geometry.h"
#include "soilbin/dem/scenario.h"
#include "soilbin/dem/simulation.h"

namespace soilbin::calibration_tests {

// Which materials of the soil model the virtual test uses.
struct MaterialRoles {
  std::string soil = "soil";   // The particles.
  std::string tool = "steel";  // Cone, plunger, lifted cylinder.
  std::string container = "";  // Container wall and floor; empty: the tool material.
  const std::string& ContainerMaterial() const { return container.empty() ? tool : container; }
};

// Numerical settings shared by every test.
struct NumericsOptions {
  // Time step = this x StiffnessStepFactor x the Rayleigh step of the particles.
  double rayleigh_fraction = 0.25;
  int num_threads = 0;    // 0: OpenMP's default. Results do not depend on it.
  int segments = 48;      // Facets around every cylinder and cone of the apparatus.
  bool progress = false;  // ProgressBar on stderr.
  bool IsValid(std::string* error) const;
};

struct BedOptions {
  double particle_diameter = 0.003;    // Mean sphere diameter d (m); the article's 3 mm.
  double diameter_spread = 0.1;        // Uniform in d (1 +/- spread).
  double container_diameter = 0.0765;  // The article's DEM column: 76.5 mm ...
  double bed_height = 0.206;           // ... by 206 mm (settled height aimed at, m).
  double fill_friction_scale = 1.0;    // Soil-soil friction multiplier during the fill.
  double settle_speed = 0.005;         // Mean particle speed that ends the settling (m/s).
  double settle_min_time = 0.05;       // s.
  double settle_max_time = 2.0;        // s; not settled by then is an error.
  std::uint64_t seed = 1;
  // When set: settled beds are cached here as bed_<hash>.ckpt and reused.
  std::filesystem::path cache_directory;
  bool IsValid(std::string* error) const;
};

struct PreparedBed {
  std::vector<dem::ParticleSpec> particles;  // Settled, at rest (velocities as they ended).
  double container_diameter = 0;             // m.
  double surface_height = 0;                 // m above the floor.
  double solid_fraction = 0;
  double bulk_density = 0;       // kg/m3.
  double particle_diameter = 0;  // Mean of the drawn diameters (m).
  double solid_density = 0;      // kg/m3 of the soil material.
  std::uint64_t hash = 0;        // Of the soil model's materials/pairs and the BedOptions.
  double settle_time = 0;        // Simulated s.
  std::int64_t steps = 0;
  double wall_seconds = 0;
  bool from_cache = false;
};

// Settles (or loads from the cache) the soil column.
Result<PreparedBed> PrepareBed(const dem::Scenario& soil_model, const MaterialRoles& roles,
                               const BedOptions& bed, const NumericsOptions& numerics);

// Surface height (m) of particles whose centres lie within `radius` of the axis (x = y = 0), by
// the column-maximum rule above with columns of side `cell`.
double SurfaceHeight(const std::vector<dem::ParticleSpec>& particles, double radius, double cell);

// --- Apparatus meshes (triangles in metres; the axis is z, x = y = 0) ---
// Open tube of `radius` from z0 to z1.
std::vector<dem::Triangle> CylinderTube(double radius, double z0, double z1, int segments);
// Closed flat cylinder (a plunger): bottom face at z = 0, top at z = thickness.
std::vector<dem::Triangle> ClosedCylinder(double radius, double thickness, int segments);
// ASABE S313 cone on a shaft: apex at z = 0, base of radius `base_radius` at z = h where
// h = base_radius / tan(apex_angle / 2), an annular shoulder to the shaft radius, the shaft up to
// z = h + shaft_length, closed by a cap. apex_angle is the included angle (30 degrees).
std::vector<dem::Triangle> ConeOnShaft(double base_radius, double apex_angle_deg,
                                       double shaft_radius, double shaft_length, int segments);

// The material table of the soil model (Finalize()d with its damping).
Result<dem::MaterialTable> MaterialsOf(const dem::Scenario& soil_model);

// The time-step factor for the stiffest contact branch: EEPA unloads with K2 = K1 / (1 - lambda_p)
// (13.5 K1 for the article's lambda_p = 0.926), so the stable step shrinks by sqrt(1 - lambda_p);
// returns the smallest sqrt(1 - lambda_p) over the pairs with eepa (1 without). The tests use
// rayleigh_fraction x this factor (the article's 6.67e-6 s is 6.7 % of its Rayleigh step).
double StiffnessStepFactor(const dem::Scenario& soil_model);

// Simulation options for the tests: the soil model's damping, the numerics, no gravity change,
// energy tracking off, and the domain given.
dem::SimulationOptions TestSimulationOptions(const dem::Scenario& soil_model,
                                             const NumericsOptions& numerics,
                                             const Eigen::Vector3d& domain_min,
                                             const Eigen::Vector3d& domain_max);

// Inertial number I = gamma_dot d sqrt(rho_s / p) with gamma_dot = v / L (tool speed over the
// tool's size), d the particle diameter, rho_s the solid density and p the mean contact stress
// on the tool. I < 1e-3 is the quasi-static regime (GDR MiDi 2004); up to about 1e-2 the stress
// is rate independent to a few per cent. Returns 0 when p <= 0.
double InertialNumber(double speed, double tool_size, double particle_diameter,
                      double solid_density, double pressure);

// Mean speed (m/s) of the particles of a simulation.
double MeanSpeed(const dem::Simulation& sim);

// Trapezoidal integral of y dx over the polyline (x_i, y_i).
double Trapezoid(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace soilbin::calibration_tests

#endif  // SOILBIN_CALIBRATION_TESTS_BED_H_
