// The virtual soil bin as a LIGGGHTS 3.8 input deck (docs/scale-out.md#liggghts), so that a big
// run can go to LIGGGHTS over MPI and a result can be checked on a second engine.
//
// One condition of a bin file, from the same prepared bed (the bed cache's checkpoint):
//   bed.data     read_data file (atom_style granular: id type diameter density x y z), the bed's
//                particles less those inside or touching the shank at its start position (the
//                rule RunBin uses), type 1 = the soil material, type 2 = the tool material
//   shank.stl    the shank at its start position (tip at start_x, width / 2, surface - depth)
//   in.soil_bin  the deck: the box walls as primitive planes (z = 0, x = 0, x = L, y = 0,
//                y = W; open top), the shank as fix mesh/surface/stress moving along +x with the
//                bin's ramp (0 to the speed over ramp_time, then constant: move/mesh
//                linear/variable), gravity, nve/sphere, Hertz–Mindlin with tangential history
//                (pair_style gran model hertz tangential history), the pair properties by type
//                pair, and the tool force averaged over each force interval
//                (fix ave/time 1 N N, the box filter RunBin uses) into forces.txt, and at the
//                end every particle (write_dump custom: id radius x y z, sorted by id) into
//                particles_end.txt, for the rupture analysis
//   deck.json    what was written: particles, time step, steps, force interval, the mapping
//
// The mapping, and what is refused (an error naming the pair and the effect; nothing written):
//   Young's modulus E = 2 G (1 + nu) per material; restitution, sliding friction per type pair
//   (LIGGGHTS' Hertz damping is the EDEM one: the bin's model must use `damping: edem`, and
//   LIGGGHTS refuses restitution < 0.05); the time step is the engine's rule (rayleigh_fraction x
//   the Rayleigh step of the smallest sphere, or the model's fixed time_step);
//   rolling_epsd -> rolling_friction epsd3 (k_r = f_k mu_r^2 R*^2 k_n with the secant Hertz k_n,
//   as rolling_epsd; rollingStiffness = the effect's stiffness_factor f_k, coefficient = the
//   effect's coefficient, else the pair's rolling_friction; no rolling dashpot). Not epsd2: its
//   spring is k_t R*^2 (3.2x stiffer on the shared benchmark's material). Every other contact
//   effect has no LIGGGHTS equivalent checked against this engine and is refused by name.
#ifndef SOILBIN_SOIL_BIN_LIGGGHTS_DECK_H_
#define SOILBIN_SOIL_BIN_LIGGGHTS_DECK_H_

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/signal/steady_state.h"
#include "soilbin/soil_bin/bin_analysis.h"
#include "soilbin/soil_bin/soil_bin.h"
#include "soilbin/sweep/sweep.h"

namespace soilbin::soil_bin {

struct LiggghtsDeck {
  std::filesystem::path directory;
  std::filesystem::path input;          // in.soil_bin
  std::filesystem::path forces;         // forces.txt (written by LIGGGHTS)
  std::filesystem::path bed;            // bed.data: the particles' start (atom id = line order)
  std::filesystem::path particles_end;  // particles_end.txt (written by LIGGGHTS)
  std::size_t particles = 0;            // In bed.data.
  double time_step = 0;                 // s.
  std::int64_t steps = 0;               // travel / speed + ramp_time / 2, as RunBin.
  std::int64_t force_every = 0;         // Steps per force sample (force_interval_s).
  bool rolling = false;                 // epsd3 rolling on the soil-soil pair.
};

Result<LiggghtsDeck> WriteLiggghtsDeck(const BinSettings& s, const BedSummary& bed,
                                       const Condition& c, const Variant& variant,
                                       const std::filesystem::path& directory);

// The tool force samples LIGGGHTS wrote (fix ave/time rows "step fx fy fz"), as RunBin's trace:
// time (the interval's centre), draft = -Fx, vertical = -Fz, lateral = Fy. Errors name the file
// and line.
Result<ForceTrace> ReadLiggghtsForces(const LiggghtsDeck& deck);

// Every particle's start (bed.data) and end (particles_end.txt) position, by atom id, for
// AnalyzeBinRupture; a particle LIGGGHTS lost (it left the box) has NaN end coordinates. Errors
// name the file and line (a malformed row, an id the bed does not have).
Result<ParticleMotion> ReadLiggghtsMotion(const LiggghtsDeck& deck);

// Runs the deck (`cd DIR && mpirun -np RANKS liggghts -in in.soil_bin`; LIGGGHTS' own log in
// DIR/log.liggghts, its screen in DIR/screen.liggghts) and analyses it as RunBin analyses its own
// run (bin_analysis.h): the tool force with the bin's steady-state routine, the particles' start
// and end with the rupture routine; writes DIR/profile.csv (the centre section's profile, as
// RunBin) and DIR/liggghts_summary.json. Errors: the programs missing, LIGGGHTS failing (the last
// lines of its log quoted), an unreadable force or particle file.
struct LiggghtsRunOptions {
  int ranks = 1;
  std::string mpirun = "mpirun";
  std::string liggghts = "liggghts";
};
struct LiggghtsRun {
  int ranks = 1;
  double wall_seconds = 0;
  bool steady_found = false;
  std::string steady_reason;
  double draft_N = 0, draft_sd_N = 0, vertical_N = 0, lateral_N = 0;
  double steady_start_s = 0, steady_end_s = 0;
  BinRupture rupture;
  std::string ToString() const;  // "LIGGGHTS (2 ranks, 12.3 s): steady draft 41.2 N ..."
};
Result<LiggghtsRun> RunLiggghtsDeck(const LiggghtsDeck& deck, const BinSettings& s,
                                    const LiggghtsRunOptions& options = {});

// Which engine runs a bin condition: the bundled DEM core (RunBin) or LIGGGHTS (this deck).
enum class Engine { kSoilbin, kLiggghts };
const char* ToString(Engine e);                         // "soilbin", "liggghts"
Result<Engine> EngineFromString(const std::string& s);  // InvalidArgument listing the choices

// `soilbin-dem sweep --engine liggghts --ranks N`: the sweep unit that writes the condition's
// deck into the unit's folder, runs it and returns the outputs a bundled-engine unit returns
// (BinRunSummary::Outputs' columns in its order: draft_N, vertical_N, lateral_N, rupture_mm2,
// width_mm, height_mm, draft_window_sd_N, steady_found, rupture_found, domain_warnings,
// particles; NaN where not found) plus engine_ranks. Its fingerprint is the bundled one's plus
// "engine=liggghts ranks=N" (the rank count changes the summation order, hence the chaotic
// trajectory).
sweep::UnitFunction MakeLiggghtsUnitFunction(const BinSettings& s, const BedSummary& bed,
                                             const std::vector<Variant>& variants,
                                             const LiggghtsRunOptions& options);
std::string LiggghtsFingerprint(const std::string& bundled_fingerprint,
                                const LiggghtsRunOptions& options);

}  // namespace soilbin::soil_bin

#endif  // SOILBIN_SOIL_BIN_LIGGGHTS_DECK_H_
