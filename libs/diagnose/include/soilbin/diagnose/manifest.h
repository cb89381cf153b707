// The diagnosis manifest: one JSON file naming every table of a diagnosis (schema:
// data_schema/diagnose_manifest.schema.json). Relative paths are relative to the manifest.
//
//   {
//     "factors": ["speed_mm_s", "depth_mm"],
//     "outputs": ["draft_N", "rupture_mm2"],
//     "experiment": "experiment.csv",            // or give --experiment-archive on the CLI
//     "baseline": "baseline.csv",
//     "baseline_scenario": "../dem/bin.yaml",    // recorded in the override, never written
//     "baseline_seeds": ["baseline_seed2.csv"],
//     "candidates": [
//       {"name": "liquid_bridge", "effect": "liquid_bridge", "pair": "particle-particle",
//        "parameter": "moisture_content", "unit": "kg/kg", "baseline_value": 0.0,
//        "reference_value": 0.04, "table": "fp_liquid_bridge.csv"}],
//     "confirmation": {"candidate": "liquid_bridge", "value": 0.021, "table": "confirm.csv"},
//     "baseline_resolution": {"table": "baseline_8mm.csv", "label": "8 mm particles"},
//     "lab_preparations": ["preparation2.csv"],     // the experiment's layout, other preparations
//     "command_template": "soilbin-dem sweep ... --out {table}"
//   }
// A candidate without "table" is planned but not yet run (soilbin-diagnose plan). A candidate
// with "kind": "recalibration" is a calibrated parameter of the baseline perturbed to
// reference_value (its table: the baseline scenario with that value, same bed and seed; its
// "scenario" the bin file of that run for plan's {scenario}); "seed_tables": ["fp_x_seed2.csv"]
// are its runs on the extra seeds, paired with baseline_seeds in order; its optional "calibration"
// lists the calibration tests it moves: [{"name": "repose_deg", "target": 32, "tolerance": 2,
// "baseline": 31.4, "reference": 34.0}] (the values at baseline_value and at reference_value).
#ifndef SOILBIN_DIAGNOSE_MANIFEST_H_
#define SOILBIN_DIAGNOSE_MANIFEST_H_

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/diagnose/dataset.h"
#include "soilbin/io/csv_table.h"

namespace soilbin::diagnose {

struct CandidateSpec {
  Candidate candidate;          // Without the simulated grid.
  std::filesystem::path table;  // Empty: not run yet.
  std::string scenario;         // A recalibration's bin file ({scenario} in the template).
  // The fingerprint runs on the extra seeds, paired in order with baseline_seeds (each on that
  // seed's bed): the fingerprint is then the mean of the paired differences (Candidate).
  std::vector<std::filesystem::path> seed_tables;
};

struct ConfirmationSpec {
  std::string candidate;
  double value = 0.0;
  std::filesystem::path table;
};

struct Manifest {
  std::filesystem::path path;
  std::vector<std::string> factors;
  std::vector<std::string> outputs;
  std::filesystem::path experiment;  // May be empty (archive given on the CLI).
  std::filesystem::path baseline;
  std::string baseline_scenario;
  std::vector<std::filesystem::path> baseline_seeds;
  std::vector<CandidateSpec> candidates;
  std::optional<ConfirmationSpec> confirmation;
  std::filesystem::path baseline_resolution;  // The baseline at a second resolution.
  std::string resolution_label;
  std::vector<std::filesystem::path> lab_preparations;
  std::vector<UnofferedEffect> not_offered;
  std::string command_template;
};

// Errors name the manifest and the JSON path of the offending key.
Result<Manifest> ParseManifest(std::string_view json, const std::filesystem::path& path);
Result<Manifest> ReadManifest(const std::filesystem::path& path);

// Reads the baseline, seed, fingerprint and confirmation tables the manifest names, aligned to
// `experiment`. Candidates without a table are skipped with a note; `only` (if not empty)
// restricts the candidates to those names.
Result<Dataset> LoadDataset(const Manifest& manifest, const io::CsvTable& experiment,
                            const std::vector<std::string>& only = {});

}  // namespace soilbin::diagnose

#endif  // SOILBIN_DIAGNOSE_MANIFEST_H_
