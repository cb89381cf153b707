// A soil-bin sweep file (YAML, data_schema/sweep.schema.json): the bin, the speed x depth grid
// or list of conditions, and the variants of the model (an effect switched on at a strength)
// for fingerprints with common random numbers (every variant uses the same bed).
//
//   bin: soil_bin_sample.yaml
//   speeds_mm_s: [350, 400, 450]
//   depths_mm: [100, 150, 175, 200, 250]
//   variants:
//     - {name: baseline}
//     - name: cohesion
//       pairs:
//         - materials: [soil, soil]
//           effects: [{name: linear_cohesion, parameters: {energy_density: 2.0e4}}]
#ifndef SOILBIN_SOIL_BIN_SWEEP_FILE_H_
#define SOILBIN_SOIL_BIN_SWEEP_FILE_H_

#include <filesystem>
#include <string>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/soil_bin/soil_bin.h"
#include "soilbin/sweep/sweep.h"

namespace soilbin::soil_bin {

// What a SCENARIO argument of `soilbin-dem sweep` is: a sweep file (its `bin:` is the path of a
// bin file) or a soil-bin file (its `bin:` is the box mapping {length, width, height}).
enum class ScenarioKind { kSweepFile, kBinFile };
const char* ToString(ScenarioKind kind);

struct SweepFile {
  std::filesystem::path source;
  ScenarioKind kind = ScenarioKind::kSweepFile;
  std::string name;
  std::filesystem::path bin_file;
  std::vector<Condition> conditions;  // Grid (speeds x depths, speed-major) then the list.
  std::vector<Variant> variants;      // At least one (baseline when none is given).
  int max_parallel = 0;               // 0: the cores.
  int threads_per_run = 0;            // 0: RecommendedThreadsPerUnit.
};

const std::string& SweepSchemaText();
// With require_conditions false a file without a grid or list is accepted (the conditions then
// come from LoadConditionsCsv).
Result<SweepFile> LoadSweepFile(const std::filesystem::path& path, bool require_conditions = true);
Result<SweepFile> ParseSweepYaml(std::string_view yaml, const std::filesystem::path& source,
                                 bool require_conditions = true);

// The kind of a SCENARIO file; anything else is an error naming the file and what was expected.
Result<ScenarioKind> DetectScenarioKind(const std::filesystem::path& path);

// A sweep file as LoadSweepFile, or a bin file as a sweep of one variant "baseline" over no
// conditions yet (name: the bin's name; threads_per_run: the bin's `threads`).
Result<SweepFile> LoadSweepScenario(const std::filesystem::path& path,
                                    bool require_conditions = true);

// The conditions of a sweep from a CSV table (libs/io dialect) with the columns speed_mm_s and
// depth_mm; other columns are ignored, the row order is kept. Errors name file:line:column and
// what was expected: a cell that is not a positive number, a missing column, a condition that
// repeats an earlier row, no rows.
Result<std::vector<Condition>> LoadConditionsCsv(const std::filesystem::path& path);

// The units of a sweep: one per (variant, condition), id "<variant>_v<speed>_d<depth>", values
// speed_mm_s, depth_mm, variant_index.
std::vector<sweep::Unit> SweepUnits(const SweepFile& f);

// The fingerprint of a variant's units: the bin's canonical text, the variant's, the bed hash
// and the code version.
std::string SweepFingerprint(const BinSettings& s, const BedSummary& bed, const Variant& v);

// The unit function: runs RunBin for the unit's condition and variant into the unit's folder,
// with `threads` DEM threads and a mid-run checkpoint every `checkpoint_every_s` wall seconds
// (0: none; RunBinOptions); outputs as BinRunSummary::Outputs(). A run whose steady draft or
// rupture was not found still succeeds (the outputs are NaN and steady_found/rupture_found 0).
sweep::UnitFunction MakeBinUnitFunction(const BinSettings& s, const BedSummary& bed,
                                        const std::vector<Variant>& variants, int threads,
                                        double checkpoint_every_s = 0);

}  // namespace soilbin::soil_bin

#endif  // SOILBIN_SOIL_BIN_SWEEP_FILE_H_
