// A scenario: everything one DEM run needs, as typed values (the YAML front end in
// libs/dem_scenario fills it; a sweep runner may build or modify it in code), and the run API
// that is one unit of work per condition.
//
// Common random numbers: the particle bed is generated from `seed` alone (and the scenario's
// geometry of the fill), so two scenarios that differ only in an effect or a tool speed start
// from the same bed; a bed loaded from a checkpoint is the same bytes for every run.
#ifndef SOILBIN_DEM_SCENARIO_H_
#define SOILBIN_DEM_SCENARIO_H_

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/dem/geometry.h"
#include "soilbin/dem/material.h"
#include "soilbin/dem/simulation.h"

namespace soilbin::dem {

enum class SizeDistribution { kFixed, kUniform, kNormal };
const char* ToString(SizeDistribution d);
Result<SizeDistribution> SizeDistributionFromString(std::string_view s);

struct DiameterSpec {
  SizeDistribution distribution = SizeDistribution::kFixed;
  double value = 0.003;               // kFixed (m).
  double min = 0.0027, max = 0.0033;  // kUniform; also the truncation of kNormal (m).
  double mean = 0.003, sd = 0.0003;   // kNormal (m).
  // Draws a diameter from `u1`, `u2` uniform in [0, 1).
  double Draw(double u1, double u2) const;
  double Largest() const;
};

struct ParticleSourceSpec {
  enum class Kind { kLattice, kLiggghtsDump, kCheckpoint };
  Kind kind = Kind::kLattice;
  std::string material;
  // kLattice: a simple-cubic lattice (spacing 1.13 x the largest diameter) filling [min, max]
  // with up to `count` particles (0: as many as fit), each jittered by up to `jitter` (m).
  Eigen::Vector3d min = Eigen::Vector3d::Zero(), max = Eigen::Vector3d::Zero();
  int count = 0;
  DiameterSpec diameter;
  double jitter = 1e-5;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  // kLiggghtsDump / kCheckpoint: the file (text "ITEM: ATOMS id type radius x y z" dump, or a
  // soilbin checkpoint whose particles are imported; history is not carried over).
  std::filesystem::path file;
};

struct GeometrySpec {
  enum class Kind { kPlane, kBox, kStl, kShank };
  std::string name;
  Kind kind = Kind::kPlane;
  std::string material;
  Eigen::Vector3d point = Eigen::Vector3d::Zero(), normal = Eigen::Vector3d::UnitZ();    // kPlane.
  Eigen::Vector3d box_min = Eigen::Vector3d::Zero(), box_max = Eigen::Vector3d::Ones();  // kBox.
  bool open_top = true;
  std::filesystem::path stl;  // kStl.
  double scale = 1.0;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  ShankParameters shank;  // kShank.
  // Optional: write the mesh used (kStl, kShank); relative to the output directory in a run.
  std::filesystem::path write_stl;
  // Motion: velocity knots (time s, velocity m/s); empty = static.
  std::vector<double> motion_times;
  std::vector<Eigen::Vector3d> motion_velocities;
  Eigen::Vector3d reference_point = Eigen::Vector3d::Zero();
  // Remove particles whose centre is closer than this to the (mesh) geometry at t = 0 (m).
  double carve_distance = 0.0;
};

struct OutputSpec {
  std::filesystem::path directory = "dem_out";
  std::int64_t energy_interval = 0;  // Steps between rows of energy.csv (0: none).
  std::int64_t force_interval = 0;   // Steps between rows of geometry_forces.csv (0: none).
  std::int64_t vtk_interval = 0;     // Steps between particle snapshots (0: first and last).
  bool vtk = true;
  std::filesystem::path checkpoint;  // Written at the end when set.
};

struct Scenario {
  std::string name = "scenario";
  std::filesystem::path source;  // File it came from (for relative paths in messages).
  std::vector<Material> materials;
  struct Pair {
    std::string a, b;
    PairProperties properties;
  };
  std::vector<Pair> pairs;
  SimulationOptions options;
  std::uint64_t seed = 1;
  std::vector<ParticleSourceSpec> particles;
  std::vector<GeometrySpec> geometry;
  double duration = 0.0;   // s (steps = round(duration / dt)); or:
  std::int64_t steps = 0;  // when > 0, overrides duration.
  OutputSpec output;

  // Canonical text of everything that affects the dynamics (not the outputs or thread count).
  std::string CanonicalText() const;
  // FNV-1a 64 of CanonicalText(): carried by checkpoints.
  std::uint64_t Hash() const;
};

// Builds the material table, particles and geometry of `s` into a ready (Initialize()d)
// simulation. Errors name the scenario item.
Result<std::unique_ptr<Simulation>> BuildSimulation(const Scenario& s);

struct RunOptions {
  int num_threads = -1;                    // -1: the scenario's.
  std::filesystem::path output_directory;  // Empty: the scenario's.
  std::filesystem::path restart;           // Checkpoint of this scenario to continue from.
  bool progress = true;                    // ProgressBar on stderr.
  std::int64_t steps_override = 0;         // > 0: run this many steps instead.
};

struct RunSummary {
  std::int64_t steps = 0;
  std::size_t particles = 0;
  double time_step = 0, rayleigh_time_step = 0;
  double stable_time_step = 0;  // Rayleigh step scaled for effects' dashpots (simulation.h).
  double wall_seconds = 0;      // Loop time (setup and output excluded).
  double particle_steps_per_second = 0;
  double bytes_per_particle = 0;
  SimulationStats stats;  // Neighbour rebuilds, re-sorts, listed and touching pairs at the end.
  EnergyBudget final_energy;
  double energy_balance_error = 0;  // (Total - work - initial) / max(|initial|, released).
  std::vector<std::filesystem::path> outputs;
  std::uint64_t scenario_hash = 0;
  std::string ToString() const;
};

// Runs one scenario (one condition) and writes its outputs atomically.
Result<RunSummary> RunScenario(const Scenario& s, const RunOptions& options);

// Outputs (all written with WriteFileAtomically).
Status WriteVtk(const std::filesystem::path& path, const Simulation& sim);
std::string EnergyCsvHeader(const Simulation& sim);
std::string EnergyCsvRow(const EnergyBudget& e);
std::string ForcesCsvHeader(const Simulation& sim);
std::string ForcesCsvRow(const Simulation& sim);

// Reads "ITEM: ATOMS id type radius x y z" (LIGGGHTS write_dump custom) particles.
Result<std::vector<ParticleSpec>> ReadLiggghtsDump(const std::filesystem::path& path, int material);
// Reads the particles of a checkpoint (radius, position, velocity, angular velocity, material).
Result<std::vector<ParticleSpec>> ReadCheckpointParticles(const std::filesystem::path& path);

}  // namespace soilbin::dem

#endif  // SOILBIN_DEM_SCENARIO_H_
