// The DEM engine: spheres with Hertz-Mindlin contacts and the effect catalogue, walls and moving
// meshes, gravity, velocity-Verlet integration with rotation.
//
// Contract
//  - Units SI. Particles are spheres (radius r, mass m = rho 4/3 pi r^3, inertia 2/5 m r^2).
//  - Integration (the standard DEM half-step, as LIGGGHTS nve/sphere):
//      v += dt/2 F/m, w += dt/2 T/I;  x += dt v;  F, T = forces(x, v, w);  v += dt/2 F/m, ...
//    so forces see the positions at t + dt and the half-step velocities.
//  - Contact law (contact_law.h): Hertz normal F = 4/3 E* sqrt(R*) delta^3/2, incremental Mindlin
//    no-slip tangential spring F_s <- R F_s - S_t v_t dt, S_t = 8 G* sqrt(R* delta) (R rotates
//    it into the current tangent plane), damping -c sqrt(S m*) v on both, and the Coulomb limit
//    |F_t| <= mu |F_n| with the spring set to the limit while sliding.
//  - Neighbours: cell list (cell >= largest diameter + skin), Verlet half list with a skin; the
//    list is rebuilt when a particle has moved more than skin/2 (or a mesh more than skin minus
//    the largest particle displacement), and particles are re-sorted along the cells every
//    `sort_interval` steps (at a rebuild) for memory locality.
//  - Determinism: each pair is computed once, by the particle with the smaller id, which sums its
//    own share in list order and writes the other's into that particle's reverse buffer; each
//    particle then adds its reverse buffer in a fixed order (no atomics, no reductions whose
//    order depends on the thread count). Sums over particles (energies, geometry forces) use
//    fixed chunks. Output is bit-identical for any number of threads and across a checkpoint.
//  - Energy ledger (track_energy): every force's work is booked with the trapezoidal rule on the
//    half-step velocities, the work velocity Verlet gives the particles (docs/dem-engine.md).
//  - Health: every `health_interval` steps positions and velocities are checked; non-finite
//    values, speeds above max_speed, or kinetic energy above the runaway bound stop the run with
//    a DataError naming the step, the particle (id) and the cause.
#ifndef SOILBIN_DEM_SIMULATION_H_
#define SOILBIN_DEM_SIMULATION_H_

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/dem/geometry.h"
#include "soilbin/dem/material.h"

namespace soilbin::dem {

// Structure-of-arrays particle state (one array per component, ready for a GPU back end).
struct ParticleArrays {
  std::vector<std::int64_t> id;  // Permanent identity (survives re-sorting).
  std::vector<int> material;
  std::vector<double> radius, inv_mass, inv_inertia;
  std::vector<double> x, y, z;     // Position (m).
  std::vector<double> vx, vy, vz;  // Velocity (m/s).
  std::vector<double> wx, wy, wz;  // Angular velocity (rad/s).
  std::vector<double> fx, fy, fz;  // Force (N) from the last evaluation.
  std::vector<double> tx, ty, tz;  // Torque (N m).
  std::vector<double> x0, y0, z0;  // Position at the start (for displacement output).
  std::vector<int> contacts;       // Touching contacts in the last evaluation.
  std::size_t size() const { return id.size(); }
  void Resize(std::size_t n);
};

// One particle to add.
struct ParticleSpec {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
  double radius = 0.0015;
  int material = 0;
};

struct Geometry {
  enum class Kind { kPlane, kMesh };
  std::string name;
  Kind kind = Kind::kPlane;
  int material = 0;
  // Plane: a point on it and the unit normal toward the particles.
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  // Mesh, in its reference position (the position at t = 0).
  std::shared_ptr<const TriangleMesh> mesh;
  MotionProfile motion;
  // Torque is reported about reference_point + displacement(t).
  Eigen::Vector3d reference_point = Eigen::Vector3d::Zero();
};

// The active zone (docs/dem-engine.md, "Active zone"): particles at rest far from every moving
// mesh are frozen: not integrated (position fixed, velocity and spin zero), their contacts with
// other frozen particles not computed (the history and the stored energy kept as they were), their
// geometry contacts still computed (so the loads on walls stay whole) but not applied. A frozen
// particle keeps the force it had when it froze (at rest: its weight's reaction). It wakes when a
// particle moving faster than rest_speed touches it (applied at the end of that step), or, at each
// check, when its centre lies within wake_distance of a moving mesh's surface. Every `interval`
// steps an active particle freezes when its speed and its spin times its radius are below
// rest_speed, its net acceleration |F/m + g| below a tenth of gravity (in equilibrium: a particle
// released at rest is not at rest) and it lies farther than wake_distance from every moving
// mesh. Decisions are
// per particle from this step's state (the contact wakes are a set), so results stay
// bit-identical for any thread count; the frozen flags are checkpointed.
struct ActiveZoneOptions {
  bool enabled = false;
  double rest_speed = 0.005;   // m/s, > 0.
  double wake_distance = 0.1;  // m, >= 0.
  int interval = 50;           // Steps between freeze checks, >= 1.
};

// The arithmetic of the pair loop's distance test (docs/dem-engine.md "Precision").
// kDouble: positions in double, as integrated. kMixed: each pair's separation in single
// precision, formed from small numbers only, s_ij = (x_i^ref - x_j^ref) + (d_i - d_j), with the
// separation of the two reference positions (where the particles were at the last neighbour
// build) rounded to float once per build and d = x - x^ref the displacement since then (at most
// half the skin), so its error is about 2^-24 |s_ij| (a nanometre at a 12 mm separation) wherever
// the bed lies in the domain; the contact law, the forces and their sums stay in double. It halves
// the bytes the distance test reads per neighbour and is not bit-identical to kDouble (a pair
// within a float's rounding of touching may be kept or not); results stay bit-identical between
// thread counts and across restarts in either mode.
enum class Precision { kDouble, kMixed };
const char* ToString(Precision p);
Result<Precision> PrecisionFromString(std::string_view s);

struct SimulationOptions {
  double time_step = 0;                // s; 0 means rayleigh_fraction x the Rayleigh step.
  double rayleigh_fraction = 0.2;      // Used when time_step = 0.
  double max_rayleigh_fraction = 0.5;  // A time step above this fraction is refused.
  // Effects with a normal dashpot (ContactEffect::NormalDashpot, e.g. rate_damping) shrink the
  // stable step below the Rayleigh one. The engine evaluates each enabled pair with a dashpot at
  // the smallest particles, an overlap of dashpot_overlap x the smaller radius and a normal speed
  // of dashpot_speed, and scales the Rayleigh step (for the fraction and the refusal above) by
  // (sqrt(1 + z^2) - z) / (sqrt(1 + z0^2) - z0), z0 the base law's damping ratio and z that
  // plus the effects' c / (2 sqrt(S m*)), S = 2 E* sqrt(R* delta) the Hertz stiffness there.
  double dashpot_overlap = 0.05;  // Fraction of the smaller radius (0, 1].
  double dashpot_speed = 1.0;     // m/s, > 0.
  Eigen::Vector3d gravity{0, 0, -9.81};
  double skin = 0;           // Verlet skin (m); 0 means 0.3 x the smallest diameter.
  int sort_interval = 1000;  // Re-sort particles along the cells (steps; 0 = never).
  DampingCalibration damping = DampingCalibration::kEdem;
  int num_threads = 0;  // 0: OpenMP's default.
  // Fewer particles than this per thread run on fewer threads (tiny systems lose to the OpenMP
  // barriers). Results do not depend on it.
  int min_particles_per_thread = 2000;
  // Particles per scatter chunk of the pair loop (docs/dem-engine.md "Each pair once"): a pair
  // within one chunk adds j's side to j directly, a pair across two goes through the reverse
  // lists, and the pair loop's threads take whole chunks. Results depend on it (the order of
  // each particle's sum), never on the thread count; the default suits beds of 10^4 and more
  // (two threads need a few chunks each to balance). Not a scenario key: tests set it small so
  // that a few hundred particles span several chunks. A checkpoint records the value its
  // reverse lists were built with; a run with another value rebuilds them on load.
  int scatter_chunk = 1024;
  bool track_energy = true;      // Energy budget (costs a few % per step).
  int health_interval = 100;     // Steps between health checks.
  double max_speed = 100.0;      // m/s.
  double runaway_factor = 10.0;  // Kinetic energy bound, see energy.h.
  // Domain (for the cell grid); particles leaving it are an error naming the particle.
  Eigen::Vector3d domain_min{-1, -1, -1};
  Eigen::Vector3d domain_max{1, 1, 1};
  ActiveZoneOptions active_zone;
  Precision precision = Precision::kDouble;
  bool IsValid(std::string* error) const;
};

// Energy budget (J). Balance: kinetic + potential + elastic + dissipated_* = initial +
// work_geometry.
struct EnergyBudget {
  double time = 0;
  double kinetic_translational = 0;
  double kinetic_rotational = 0;
  double potential_gravity = 0;   // -m g.x summed.
  double elastic_normal = 0;      // Stored by the normal laws (Hertz, EEPA).
  double elastic_tangential = 0;  // 1/2 |F_spring|^2 / S_t.
  double dissipated_damping = 0;
  double dissipated_friction = 0;
  std::vector<double> effect_stored;      // Per active effect (MaterialTable::active_effects).
  std::vector<double> effect_dissipated;  // Integral of power_in minus stored.
  double work_geometry = 0;               // Work done on the particles by moving geometry.
  double Total() const;                   // Everything on the left of the balance.
};

struct GeometryLoad {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // Force the particles exert on it (N).
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  // About its moving reference point (N m).
  int contacts = 0;
};

struct SimulationStats {
  std::int64_t steps = 0;
  std::int64_t neighbor_rebuilds = 0;
  std::int64_t resorts = 0;
  std::size_t neighbor_pairs = 0;          // Pairs in the current Verlet list.
  std::size_t touching_pairs = 0;          // Particle-particle contacts in the last evaluation.
  std::size_t frozen_particles = 0;        // Frozen by the active zone now.
  std::int64_t frozen_particle_steps = 0;  // Sum over the steps of the frozen particles.
};

class Simulation {
 public:
  // The table must be finalized. Particles and geometry are added before Initialize().
  Simulation(MaterialTable materials, SimulationOptions options);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  Status AddParticle(const ParticleSpec& p);
  Status AddGeometry(Geometry g);

  // Checks the time step (refused with the largest safe one when above max_rayleigh_fraction),
  // builds the neighbour list and evaluates the initial forces.
  Status Initialize();
  // Advances `steps` steps (stops early with the health error).
  Status Step(std::int64_t steps = 1);

  double time() const { return time_; }
  std::int64_t step_count() const { return step_; }
  double time_step() const { return dt_; }
  double rayleigh_time_step() const { return rayleigh_dt_; }
  // The Rayleigh step scaled for the effects' dashpots (= rayleigh_time_step() without them):
  // the step that rayleigh_fraction and max_rayleigh_fraction apply to.
  double stable_time_step() const { return stable_dt_; }
  const ParticleArrays& particles() const { return p_; }
  // 1 where the active zone has particle i frozen now (the order of particles()).
  const std::vector<std::uint8_t>& frozen() const;
  const std::vector<Geometry>& geometries() const { return geometries_; }
  const std::vector<GeometryLoad>& geometry_loads() const { return loads_; }
  EnergyBudget Energy() const;
  double initial_energy() const { return initial_energy_; }
  const SimulationStats& stats() const { return stats_; }
  const MaterialTable& materials() const { return materials_; }
  const SimulationOptions& options() const { return options_; }
  // Bytes held per particle (particle arrays, neighbour list, contact states, cells).
  double BytesPerParticle() const;

  // Binary, versioned checkpoint of the full dynamic state (particles in their current order,
  // neighbour list and contact histories, geometry contacts, energy accumulators, time).
  // `scenario_hash` is stored and checked on load.
  Status SaveCheckpoint(const std::filesystem::path& path, std::uint64_t scenario_hash) const;
  // Loads into an Initialize()d simulation with the same materials and geometry (particles added
  // before are replaced). With `expected_hash` != 0 a different stored hash is an error; the
  // stored one is returned in `*stored_hash`.
  Status LoadCheckpoint(const std::filesystem::path& path, std::uint64_t expected_hash,
                        std::uint64_t* stored_hash = nullptr);

  struct Impl;

 private:
  MaterialTable materials_;
  SimulationOptions options_;
  ParticleArrays p_;
  std::vector<Geometry> geometries_;
  std::vector<GeometryLoad> loads_;
  std::unique_ptr<Impl> impl_;
  // The factor (<= 1) the effects' normal dashpots take the Rayleigh step down by; `limiting`
  // names the contact that sets it (SimulationOptions::dashpot_overlap).
  double DashpotStepFactor(std::string* limiting) const;

  double dt_ = 0, rayleigh_dt_ = 0, stable_dt_ = 0, time_ = 0;
  std::int64_t step_ = 0;
  double initial_energy_ = 0;
  bool initialized_ = false;
  SimulationStats stats_;
};

}  // namespace soilbin::dem

#endif  // SOILBIN_DEM_SIMULATION_H_
