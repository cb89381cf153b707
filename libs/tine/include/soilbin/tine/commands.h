// The subcommands of soilbin-tine, as library calls: each takes its typed flags (registered with
// Boost.Program_options by apps/soilbin-tine through libs/cli) in the lab's units and returns the
// Status that the tool turns into its exit code (InvalidArgument: a usage error, exit 2). Every
// flag is documented in docs/tine-model.md.
//   predict       one condition: draft, vertical force, rupture and the draft's terms (text)
//   table         a speed x depth grid or a conditions CSV into the simulation table
//   fingerprints  the diagnosis' baseline (terms off), one table per term, and the manifest
//   strength      soil strength from the lab's tests (direct shear fit, cone and compression
//                 bounds, repose)
#ifndef SOILBIN_TINE_COMMANDS_H_
#define SOILBIN_TINE_COMMANDS_H_

#include <ostream>
#include <string>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/tine/tine_table.h"

namespace soilbin::tine {

inline constexpr char kTool[] = "soilbin-tine";

// The soil, the tool and the model, in the lab's units (kg/m³, kPa, deg, mm); the defaults are
// the article's soil and shank.
struct ModelFlags {
  std::string model = "mckyes-ali";  // Or "godwin-spoor".
  double bulk_density = 1340.0;      // kg/m³; unit weight γ = ρ g.
  double cohesion_kpa = 0.0, friction_deg = 34.0, tool_friction_deg = 17.2, adhesion_kpa = 0.0;
  double surcharge_kpa = 0.0;
  double width_mm = 25.0, rake_deg = 45.0;
  double inertia_factor = 1.0, lateral_share = 1.0;
};

// The flags in SI (Pa, m, N/m³), checked; InvalidArgument naming what is out of range.
Result<ModelSetup> ToSetup(const ModelFlags& flags);

// The conditions: a CSV (speed_mm_s, depth_mm columns), or the speeds x depths grid (mm/s, mm,
// comma-separated); exactly one of the two.
struct ConditionFlags {
  std::string conditions, speeds, depths;
};
Result<std::vector<Condition>> ToConditions(const ConditionFlags& flags);

// predict: one condition, as "key value" lines on `out` (forces N, lengths mm, areas mm²).
struct PredictFlags {
  ModelFlags model;
  double speed_mm_s = 400.0;
  double depth_mm = 150.0;
};
Status RunPredict(const PredictFlags& flags, std::ostream& out);

// table: the simulation table (tine_table.h) of the conditions, written atomically to `out`.
struct TableFlags {
  ModelFlags model;
  ConditionFlags conditions;
  std::string out;
};
Status RunTable(const TableFlags& flags);

// fingerprints: baseline.csv, fp_<term>.csv and manifest.json in out_dir (WriteFingerprintSet).
// A reference below 0 is the term's default (DefaultReference: the model's own value, else
// 5 kPa cohesion, 2 kPa adhesion, inertia factor 1, lateral share 1).
struct FingerprintsFlags {
  ModelFlags model;
  ConditionFlags conditions;
  std::string out_dir;
  std::string candidates = "cohesion,adhesion,inertia,lateral_failure";
  std::string outputs = "draft_N,rupture_mm2";
  std::string experiment;
  double reference_cohesion_kpa = -1, reference_adhesion_kpa = -1, reference_inertia = -1,
         reference_lateral = -1;
};
Status RunFingerprints(const FingerprintsFlags& flags);

// strength: what the lab's tests say of c and φ, one line per test given, on `out`:
//  - direct shear: the Mohr–Coulomb fit τ = c + σ tan φ (ReadDirectShear);
//  - cone index and confined compression: upper bounds on c at the friction angle (the direct
//    shear fit's when given), CohesionUpperBound; the compression's mean stress is
//    E / (travel · π d²/4);
//  - the angle of repose: a lower bound on φ (loose pour).
// InvalidArgument when no test is given.
struct StrengthFlags {
  std::string direct_shear;
  double friction_deg = 34.0, bulk_density = 1340.0;
  double cone_index_kpa = -1, cone_depth_mm = 150, cone_diameter_mm = 15.88;
  double energy_j = -1, travel_mm = 10, plunger_mm = 21;
  double repose_deg = -1;
};
Status RunStrength(const StrengthFlags& flags, std::ostream& out);

}  // namespace soilbin::tine

#endif  // SOILBIN_TINE_COMMANDS_H_
