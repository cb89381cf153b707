// The virtual soil bin: the article's linear soil bin with the injector shank, in the DEM core
// (docs/soil-bin.md gives the procedure, the definitions and the bin-size check).
//
//  1. Bed (PrepareBed): a lattice of N = target_bulk_density * L * W * H_bed / m_mean spheres is
//     dropped into the open box, settled under gravity (optionally with a lower preparation
//     friction, as the tiller leaves a loose soil), pressed by a horizontal plate (the tamper) down
//     to the height H_bed at which N particles give the target bulk density, held, and released.
//     Achieved bulk density = particle mass / (L W H_s), H_s the mean surface height (mean over
//     columns of one particle diameter of the highest particle top); porosity = 1 - rho_b /
//     rho_s. A core in the middle of the bed (ASTM D7263-like) gives the local density too. The
//     bed is saved as a checkpoint keyed by the hash of the bed scenario and reused by every
//     condition (common random numbers: every condition and every variant starts from the same
//     bytes).
//  2. Run (RunBin): the shank's tip starts at the working depth below H_s, start_x from the back
//     wall, and moves along +x at the travel speed (reached after ramp_time) over `travel`.
//     Forces of the soil on the shank are averaged over each force interval and written as
//     forces.csv: draft_N = -F_x (resistance to travel), vertical_N = -F_z (positive when the
//     soil pulls the tool down), lateral_N = F_y. The steady draft is signal::FindSteadyState on
//     the draft trace with `steady` (by default exactly soilbin-draft's defaults); vertical and
//     lateral forces over the same window by signal::StatsOverWindow, as for the lab logs.
//  3. Rupture: at the cross-section x = section_x (behind the tool at the end), particles within
//     slice_thickness / 2 are classified; a particle is *loosened* when its displacement from its
//     position in the prepared bed exceeds loosened_displacement (the lab removes the loosened
//     soil before the photograph, so the profile is the surface of what did not move). The
//     profile is profile::UpperEnvelope of the undisturbed particles (lateral y, top z + r, mm)
//     and profile::AnalyzeRupture gives the area (trapezoid rule), the disturbed width and the
//     rupture height (depth of the cavity below the fitted surface) exactly as for photographs.
//  4. Domain check: warnings (also in the summary) when loosened particles come within
//     wall_margin of a side wall, the bottom or the front end wall, or when the horizontal force
//     on a wall changes during the steady window by more than wall_force_ratio x the draft; the
//     loosened soil's clearances to the walls and its reach ahead of the tool are in the summary
//     (BinRunSummary), and with a `sizing` section a reach beyond the assumed failure zone or a
//     condition outside the envelope warns too.
#ifndef SOILBIN_SOIL_BIN_SOIL_BIN_H_
#define SOILBIN_SOIL_BIN_SOIL_BIN_H_

#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/dem/geometry.h"
#include "soilbin/dem/scenario.h"
#include "soilbin/signal/steady_state.h"

namespace soilbin::soil_bin {

// The mirror plane's material (added to the model when BinSettings::mirror_plane is set).
inline constexpr char kMirrorMaterial[] = "mirror_plane";
// The bin walls' material in a run (added to every run's model): the tool material with the
// soil-tool contact exactly as the physics file gives it, so that a variant or an effect override
// of the soil-tool pair (a soil-tool adhesion, a recalibrated tool friction) acts on the tool
// only, not on the floor and the sides of the bin.
inline constexpr char kWallMaterial[] = "bin_wall";

// Automatic sizing of the bin length and the tool's travel (`bin: {length: auto}`,
// `tool: {travel: auto}`, `sizing: {...}`; docs/resolution.md, "Only the bin length the steady
// window needs"). The bin is sized once, for the design envelope of the conditions it is meant
// for (the fastest speed and the deepest depth of a sweep: one box and one bed for all of them),
// from what the lab's steady-state routine needs and how far the soil fails ahead of the tool:
//
//   r        = failure_zone_depths x D           forward rupture distance at the deepest depth D
//                                                (default cot(alpha) + cot(45 deg - phi / 2):
//                                                McKyes & Ali 1977's passive wedge, alpha the
//                                                rake angle, phi = friction_angle_deg)
//   a        = approach_depths x D               travel before the draft is steady (default r:
//                                                the surcharge ahead of the tool builds up over
//                                                one failure zone)
//   h        = steady.HalfWindow() / rate_hz     the running average's half window (s)
//   travel   = max(a, v ramp_time / 2) + v (2 h + steady_window_s + force_interval_s)
//   length   = start_x + travel + fore_aft_width sin(alpha) + r + wall_margin
//   start_x  = D cot(alpha) + wall_margin        (`tool.start_x: auto`) the shank's rear face
//                                                crosses the surface D cot(alpha) behind the tip
//   steady stretch [x0, x1], x0 = start_x + max(a, v ramp_time / 2) + v h,
//                  x1 = start_x + travel - v (h + force_interval_s)
//                                                the tip positions of the steady window at v
//                                                (x1 - x0 = v steady_window_s for the auto
//                                                travel); `rupture: {section_x: auto}` centres
//                                                the sections on it, `section_span: auto` spans it
//
// with v the fastest speed: the steady window is a time (the routine's min_duration_s), so a
// fixed travel holds the shortest window at the fastest speed. The tool reaches the speed after
// ramp_time, having covered v ramp_time / 2; from then on the window needs h of running average
// before it and after it, and steady_window_s (default min_duration_s + running_window_s: the
// band test may trim the ends) inside. The tool's bottom front corner is fore_aft_width sin(alpha)
// ahead of its tip; the failure zone reaches r ahead of that at the end of the travel; the domain
// check's wall margin is kept free beyond it.
struct BinSizing {
  bool auto_length = false, auto_travel = false;
  bool auto_start_x = false, auto_section_x = false, auto_section_span = false;
  double max_speed_mm_s = std::numeric_limits<double>::quiet_NaN();  // The envelope.
  double max_depth_mm = std::numeric_limits<double>::quiet_NaN();
  double steady_window_s = std::numeric_limits<double>::quiet_NaN();  // NaN: see above.
  double friction_angle_deg = 30.0;  // phi, for the default failure_zone_depths.
  double failure_zone_depths = std::numeric_limits<double>::quiet_NaN();  // NaN: McKyes & Ali.
  double approach_depths = std::numeric_limits<double>::quiet_NaN();  // NaN: failure_zone_depths.
  // Given: a `sizing` section (the envelope is then checked by every run, auto or not).
  bool given = false;
  bool AnyAuto() const;  // Any of the five `auto`s.
};

// The rule's terms, every one in m (or s, or depths where named), for summary.json.
struct SizingTerms {
  double speed_m_s = 0, depth_m = 0;
  double failure_zone_depths = 0, failure_zone_m = 0;  // r / D, r.
  double approach_depths = 0, approach_m = 0;          // a / D, a.
  double ramp_m = 0;                                   // v ramp_time / 2.
  double running_half_s = 0;                           // h.
  double steady_window_s = 0;                          // The window the travel provides.
  double travel_m = 0;                                 // The rule's travel.
  double tool_front_m = 0;                             // fore_aft_width sin(alpha).
  double wall_margin_m = 0;
  double length_m = 0;   // The rule's length for the travel in use (the given or the rule's).
  double start_x_m = 0;  // The rule's start_x, D cot(alpha) + the wall margin.
  // The steady stretch: the tip's positions (m from the bin's back wall) over the steady window at
  // the fastest speed, for the start_x and travel in use.
  double steady_from_m = 0, steady_to_m = 0;
};

struct BinSettings {
  std::string name = "soil_bin";
  // Materials, pairs, time step, damping, gravity and seed of the DEM model (its particles,
  // geometry, duration and outputs are not used).
  dem::Scenario physics;
  std::string soil_material = "soil";
  std::string tool_material = "steel";  // Shank, walls and compaction plate.
  // The box (m), origin at the back-bottom-left corner; travel along +x, y across, z up.
  double length = 0.40, width = 0.24, height = 0.16;
  // Mirror plane on the shank's centreline y = width / 2 (docs/resolution.md, "Mirror plane"): the
  // bed fills only y in [width / 2, width] against a rigid, frictionless plane (restitution of
  // the soil-soil pair, no rolling resistance, no effects), the plane a particle would meet its
  // own mirror image on: for a sphere and its image the Hertz force and its damping equal those
  // of a rigid wall of the same restitution, and the tangential slip at that contact is zero by
  // symmetry. The outputs are the full tool's: draft and vertical force doubled, the lateral
  // force 0 (symmetry), the rupture profile mirrored about the centreline before its area.
  bool mirror_plane = false;
  // Particles: uniform diameters in [d (1 - spread), d (1 + spread)] (m). The article's 3 mm
  // is already coarse-grained 3x from D60 = 0.98 mm; larger d coarse-grains further.
  double particle_diameter = 0.010;
  double diameter_spread = 0.1;
  // Coarse graining (docs/resolution.md): the particle diameter `physics` was calibrated at (m).
  // When > 0 every run (bed, shank, variants) scales the model from it to particle_diameter by
  // dem::CoarseGrain (pull-off ~ s^2, linear stiffness ~ s, ...), so that the bulk behaviour does
  // not change with the size the run uses. 0: the model is used as given.
  double calibrated_diameter = 0.0;
  // Bed.
  double target_bulk_density = 1340.0;  // kg/m3 (1.34 Mg/m3).
  double bed_height = 0.10;             // m, after compaction.
  double settle_time = 0.25;            // s of free settling before the plate.
  double preparation_friction = 0.0;    // Soil-soil friction while settling; < 0: the model's.
  // Press a plate to the target height. Off by default: with a purely elastic contact law the
  // pressed bed springs back when the plate leaves (docs/soil-bin.md).
  bool compact = false;
  double plate_speed = 0.3;         // m/s.
  double hold_time = 0.05;          // s at the target height.
  double relax_time = 0.08;         // s after the plate has left.
  int max_presses = 3;              // Presses while short of the target (see PrepareBed).
  double density_tolerance = 0.03;  // Accepted relative deviation of the bulk density.
  // Tool.
  dem::ShankParameters shank;  // tip is set from start_x, width / 2 and the depth.
  double start_x = 0.10;       // Tip's distance from the back wall at t = 0 (m).
  double travel = 0.15;        // m.
  double ramp_time = 0.02;     // s to reach the travel speed.
  double force_interval_s = 0.001;
  double energy_interval_s = 0.002;
  // Rupture. NaN: defaults (section at start_x + 0.6 travel, slice 2 d, threshold 0.5 d).
  double section_x = std::numeric_limits<double>::quiet_NaN();
  double slice_thickness = std::numeric_limits<double>::quiet_NaN();
  double loosened_displacement = std::numeric_limits<double>::quiet_NaN();
  // Several sections along the steady part (as the lab can take several photographs): `sections`
  // cross-sections spread evenly over section_span centred on SectionX() (NaN span: half the
  // travel); the rupture area, width and height are the means over the sections with a rupture,
  // with the section-to-section SD. 1: the single section at SectionX().
  int rupture_sections = 1;
  double section_span = std::numeric_limits<double>::quiet_NaN();
  // Domain check. NaN: 1.5 d.
  double wall_margin = std::numeric_limits<double>::quiet_NaN();
  double wall_force_ratio = 0.10;
  // Active zone (docs/resolution.md, "Active zone"; dem::ActiveZoneOptions): particles at rest
  // (speed and spin x radius below rest_speed, in equilibrium) farther than wake_distance from
  // the shank's surface are frozen, checked every zone_interval steps, and wake when the shank
  // comes within wake_distance or a moving particle touches them. NaN: rest_speed 1 % of the travel
  // speed, wake_distance twice the bed height.
  bool active_zone = false;
  double rest_speed = std::numeric_limits<double>::quiet_NaN();
  double wake_distance = std::numeric_limits<double>::quiet_NaN();
  int zone_interval = 50;
  signal::SteadyStateOptions steady;  // Default: soilbin-draft's defaults.
  BinSizing sizing;                   // `length: auto`, `travel: auto` (ApplySizing).
  int num_threads = 0;                // DEM threads per run (0: all cores).
  bool figures = true;                // Velocity views and energy plot (gnuplot).

  double SectionX() const;
  double SliceThickness() const;
  double LoosenedDisplacement() const;
  double SectionSpan() const;
  std::vector<double> SectionPositions() const;  // x of each section (m), back to front.
  double WallMargin() const;
  // How far the shank's bottom front corner lies ahead of its tip: fore_aft_width sin(rake) (m).
  double ToolFrontOffset() const;
  double RestSpeed(double speed_m_s) const;
  double WakeDistance() const;
  // The simulated part of the bin across: [YMin(), width] (YMin() = width / 2 with the mirror).
  double YMin() const { return mirror_plane ? 0.5 * width : 0.0; }
  double SimulatedWidth() const { return width - YMin(); }
  // 2 with the mirror plane (the simulated half carries half of the tool's load), else 1.
  double LoadFactor() const { return mirror_plane ? 2.0 : 1.0; }
  // s = particle_diameter / calibrated_diameter (1 without coarse graining).
  double CoarseGrainingFactor() const;
  bool IsValid(std::string* error) const;
  // Canonical text of everything that affects the results (for fingerprints).
  std::string CanonicalText() const;
};

// The sizing rule's arithmetic (BinSizing's equations) on the settings as they are: the envelope
// and the steady options, shank, start_x, ramp, force interval and wall margin; the length term
// uses the travel the settings have unless sizing.auto_travel. Errors: no envelope (max speed and
// depth), or a steady_window_s shorter than steady.min_duration_s.
Result<SizingTerms> ComputeSizing(const BinSettings& s);
// Sets start_x, travel, the sections' centre and span, and the length, each where it is `auto`,
// from ComputeSizing; nothing when none is. Error: auto sections on a travel without a steady
// stretch (x1 <= x0).
Status ApplySizing(BinSettings* s);

// Reads a soil-bin file (YAML, data_schema/soil_bin.schema.json; docs/soil-bin.md). Relative
// paths are relative to the file. Errors name the file and the key.
Result<BinSettings> LoadBinFile(const std::filesystem::path& path);
Result<BinSettings> ParseBinYaml(std::string_view yaml, const std::filesystem::path& source);
const std::string& BinSchemaText();

// Changes of the DEM model for one sweep variant (an effect switched on at a strength, a
// friction changed). The bed is always prepared with the unmodified model.
struct PairOverride {
  std::string a, b;                                        // Material names (either order).
  std::vector<std::pair<std::string, double>> properties;  // restitution, friction,
                                                           // rolling_friction.
  std::vector<dem::EffectSetting> effects;  // Added, or replacing the pair's effect of that name.
  std::vector<std::string> remove_effects;
};
struct Variant {
  std::string name = "baseline";  // [A-Za-z0-9._-]+
  std::vector<PairOverride> pairs;
  std::string CanonicalText() const;
};
Status ApplyVariant(const Variant& v, dem::Scenario* physics);
// Scales a model given at the calibrated size (physics, with a variant applied) to the run's
// particle size (dem::CoarseGrain with CoarseGrainingFactor()); nothing without coarse graining.
Status ToRunSize(const BinSettings& s, dem::Scenario* model);

struct BedSummary {
  std::filesystem::path checkpoint;
  std::uint64_t bed_hash = 0;
  bool reused = false;
  std::size_t particles = 0;
  double particle_mass = 0;      // kg.
  double solid_density = 0;      // kg/m3.
  double surface_height = 0;     // H_s (m).
  double bulk_density = 0;       // kg/m3, mass / (L W H_s).
  double core_bulk_density = 0;  // kg/m3, core in the middle of the bed.
  double porosity = 0;           // 1 - bulk_density / solid_density.
  double target_bulk_density = 0;
  double wall_seconds = 0;  // Preparation time (0 when reused).
  std::int64_t steps = 0;
  int presses = 0;
  // Set when |bulk_density / target - 1| > density_tolerance.
  std::string warning;
  std::string ToString() const;
};

// The preparation scenario (its canonical text and name key the cache).
dem::Scenario BedScenario(const BinSettings& s);
// The cache key of the bed: SHA-256 (first 64 bits) of BedScenario's canonical text and name.
// It covers the model's seed (the fill's positions and sizes), so beds of different seeds never
// share a checkpoint and runs with the same seed share one (common random numbers).
std::uint64_t BedHash(const BinSettings& s);
// Prepares the bed, or reuses cache_dir/bed_<hash>.ckpt (+ .json) when present. Every stage runs
// on s.num_threads DEM threads (the bin's `threads`; 0: all cores); the thread count is not in the
// key (the bed is bit-identical on any count).
Result<BedSummary> PrepareBed(const BinSettings& s, const std::filesystem::path& cache_dir,
                              bool progress = false);

struct Condition {
  double speed_mm_s = 450;
  double depth_mm = 150;
};

struct BinRunSummary {
  Condition condition;
  std::string variant = "baseline";
  std::size_t particles = 0;
  std::int64_t steps = 0;
  double time_step = 0;
  bool steady_found = false;
  std::string steady_reason;
  double draft_N = 0, draft_sd_N = 0, vertical_N = 0, lateral_N = 0;
  double steady_start_s = 0, steady_end_s = 0;
  bool rupture_found = false;
  std::string rupture_reason;
  double rupture_mm2 = 0, width_mm = 0, height_mm = 0;  // Means over the sections.
  int section_particles = 0, loosened_particles = 0;    // Summed over the sections.
  std::vector<double> section_x_m, section_area_mm2;    // Per section (NaN: no rupture).
  int rupture_sections_found = 0;
  double rupture_section_sd_mm2 = std::numeric_limits<double>::quiet_NaN();  // >= 2 found.
  double max_wall_force_ratio = 0;
  // Active zone: the mean fraction of the particles frozen over the run's steps (0 without it).
  double frozen_fraction = 0;
  // The domain check's measures (NaN when nothing was loosened): how close the loosened soil came
  // to each boundary, from its bed positions (m), and how far ahead of the tool's bottom front
  // corner at the end of the travel it reached (m and in depths of this condition).
  double end_wall_clearance_m = std::numeric_limits<double>::quiet_NaN();
  double side_wall_clearance_m = std::numeric_limits<double>::quiet_NaN();
  double bottom_clearance_m = std::numeric_limits<double>::quiet_NaN();
  double reach_ahead_m = std::numeric_limits<double>::quiet_NaN();
  double reach_ahead_depths = std::numeric_limits<double>::quiet_NaN();
  int beyond_active_zone = 0;         // Loosened particles that started outside the active zone.
  int through_mirror_plane = 0;       // Particle centres pushed through the mirror plane.
  std::vector<std::string> warnings;  // Domain too tight, and the like.
  double wall_seconds = 0;
  std::vector<std::filesystem::path> outputs;
  // The sweep outputs: draft_N, vertical_N, lateral_N, rupture_mm2, width_mm, height_mm, plus
  // draft_window_sd_N (SD of the draft samples in the steady window), steady_found, rupture_found,
  // domain_warnings, particles (NaN where not found).
  std::vector<std::pair<std::string, double>> Outputs() const;
  std::string ToString() const;
};

struct RunBinOptions {
  int num_threads = -1;  // -1: the settings'.
  bool progress = false;
  // Wall-clock seconds between mid-run checkpoints of the shank pass (0: none). A checkpoint is
  // the simulation's state (Simulation::SaveCheckpoint) in out_dir/run_<step>.ckpt plus what the
  // run has recorded so far (the force and energy rows, the wall forces, the frozen
  // particle-steps) in out_dir/run_state.json, both written atomically, taken only where the force
  // sampler's box filter is empty (a step that ends a force interval). Both are removed when the
  // run finishes.
  double checkpoint_every_s = 0;
};

// One condition on the prepared bed; writes forces.csv, energy.csv, profile.csv, summary.json
// and (with figures) the velocity views and the energy plot into out_dir.
//
// Resume: when out_dir holds a run_state.json of the same run (the same DEM scenario hash, number
// of steps, force and energy intervals) and its checkpoint, the shank pass continues from there
// instead of from the bed, whatever checkpoint_every_s is; the outputs are the same bytes as an
// uninterrupted run's (the engine is bit-identical across a checkpoint). A state of another run
// is ignored with a warning (the run starts from the bed).
Result<BinRunSummary> RunBin(const BinSettings& s, const BedSummary& bed, const Condition& c,
                             const std::filesystem::path& out_dir, const RunBinOptions& o = {},
                             const Variant& variant = {});

// Reads forces.csv (time_s, draft_N, vertical_N, lateral_N, ...) back.
struct ForceTrace {
  std::vector<double> time_s, draft_N, vertical_N, lateral_N;
};
Result<ForceTrace> ReadForceTrace(const std::filesystem::path& csv);

}  // namespace soilbin::soil_bin

#endif  // SOILBIN_SOIL_BIN_SOIL_BIN_H_
