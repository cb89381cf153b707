// The tables a diagnosis works on, aligned condition by condition, and the uncertainty of every
// residual.
//
// Inputs (all CSV tables keyed by the same factor columns, e.g. speed_mm_s, depth_mm):
//  - the experiment: per output R the columns R_mean, R_sd (n − 1) and R_n (the layout of
//    sample_data/article/experiment_conditions.csv, of soilbin-session's conditions.csv and of
//    soilbin-archive export);
//  - the baseline simulation (R or R_mean per output, as soilbin-dem sweep writes it);
//  - optional extra baseline runs with other seeds or packings (the DEM's run-to-run scatter);
//  - per candidate effect a fingerprint table: the baseline scenario with that effect switched
//    on at a stated reference strength, same bed and same seed (common random numbers), so that
//    the difference to the baseline is the effect and not the packing;
//  - optionally the confirmation run: the baseline plus the chosen effect at the estimated
//    strength.
// Every table is joined to the experiment with validation::BuildValidationReport, so the
// matching rules (numeric factor levels, duplicates, unmatched rows) are those of
// soilbin-validate. The conditions of a diagnosis are those the experiment and the baseline
// share; a fingerprint table may cover only some of them (screening), the rest are NaN. An
// empty cell in the experiment or the baseline (not measured; a run that found no rupture) is a
// missing cell: NaN in both grids, left out of every stage, named in Dataset::notes; an output
// must keep at least one cell.
//
// Uncertainty of a residual (per output o and condition c):
//   CV_pool,o² = Σ_c (n_c − 1)·(s_c/ȳ_c)² / Σ_c (n_c − 1)       (replicate CV pooled over
//                                                                 conditions, weighted by dof)
//   SE_meas,c  = CV_pool,o·|ȳ_c| / √n_c                          (SE of the measured mean)
//   CV_DEM,o²  = Σ_c (m_c − 1)·(s_DEM,c/ŷ̄_c)² / Σ_c (m_c − 1)     (run-to-run CV over the
//                                                                 baseline and its seed runs)
//   s_DEM,c    = CV_DEM,o·|ŷ_c|                                  (scatter of ONE DEM run)
//   SE_c²      = SE_meas,c² + s_DEM,c²
// Pooling assumes the scatter is proportional to the mean (constant CV), which is what three
// replicates cannot contradict; UncertaintyOptions::pool_cv = false uses each condition's own SD.
//
// The shared part of the noise (UncertaintyOptions::shared_offset, the default). Every condition
// of a sweep runs on one prepared bed, as every run of a lab session runs in one soil
// preparation, so one packing's offset is common to all conditions of an output. With the runs
// j = 1..m (the baseline and its seed runs) on the conditions c = 1..C every run covers, and
// e_jc = ŷ_jc/ȳ_c − 1 (relative deviation from the condition's mean over runs), the one-way
// random-effects ANOVA over runs gives (EstimateSharedOffset)
//   ē_j = (1/C) Σ_c e_jc,  MS_run = C Σ_j ē_j² / (m − 1),
//   MS_res = Σ_jc (e_jc − ē_j)² / ((m − 1)(C − 1)),
//   σ_w² = MS_res  (the independent, per-condition part),  τ² = max(0, (MS_run − MS_res)/C)
// (E[MS_run] = σ_w² + C·τ², E[MS_res] = σ_w²). Then s_DEM,c = σ_w·|ŷ_c| replaces CV_DEM·|ŷ_c|,
// and the residuals of output o share the offset δ_o·ŷ_c of the baseline's bed (variance τ²) and
// δ'_o·ȳ_c of the lab's preparation (variance τ_lab², the preparation CV: from repeated
// preparations of the lab, estimated by the same ANOVA, or given; τ for a reference that is
// itself one DEM run). The covariance of the residuals of one output, in SE units, is
//   V = I + a aᵀ,  a_c = √(τ²ŷ_c² + τ_lab²ȳ_c²) / SE_c       (rank one: the two offsets are
//                                                              taken along one shape)
// (docs/diagnose.md). The fingerprints run on the baseline's bed (common random numbers), so
// their differences carry no offset.
#ifndef SOILBIN_DIAGNOSE_DATASET_H_
#define SOILBIN_DIAGNOSE_DATASET_H_

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/io/csv_table.h"

namespace soilbin::diagnose {

// A matrix [output][condition]; NaN where a table has no value.
using Grid = std::vector<std::vector<double>>;

struct Condition {
  std::vector<std::string> factor_values;  // As written in the experiment table.
  std::vector<double> factor_numbers;      // NaN where a level is not numeric.
  int experiment_line = 0;
  std::string label;  // "speed_mm_s=350 depth_mm=100".
};

// What a candidate stands for. An effect is added physics (θ ≥ 0); a recalibration is a
// calibrated parameter of the baseline (soil–soil or soil–tool friction, rolling friction, shear
// modulus, restitution) set elsewhere: "recalibrate P by Δ", either sign.
enum class CandidateKind { kEffect, kRecalibration };
const char* ToString(CandidateKind k);  // "effect", "recalibration"
Result<CandidateKind> CandidateKindFromString(std::string_view s);

// A calibration test of the soil model (angle of repose, cone penetration, confined
// compression) and how the candidate moves it: its value at the baseline and in a run at the
// candidate's reference strength, with the calibration file's target and tolerance. At strength θ
// the test gives baseline + θ·(reference − baseline) (linear, as the fingerprint); beyond
// |predicted − target| > tolerance the explanation breaks the calibration.
struct CalibrationTarget {
  std::string name;  // e.g. "repose_deg".
  double target = 0.0, tolerance = 0.0;
  double baseline = 0.0, reference = 0.0;
  double Predicted(double theta) const { return baseline + theta * (reference - baseline); }
};

// A candidate effect: what was switched on, at which strength, and what the DEM gave.
// The strength is parameterised relative to the reference run:
//   value(θ) = baseline_value + θ·(reference_value − baseline_value),
// so θ = 0 is the baseline and θ = 1 the fingerprint run. θ ≥ 0: an effect is added, not removed.
struct Candidate {
  std::string name;       // Unique id, e.g. "liquid_bridge".
  std::string effect;     // DEM catalogue name of the effect (dem-effects.md).
  std::string pair;       // Contact pair it acts on, e.g. "particle-particle", "particle-tool".
  std::string parameter;  // The parameter the strength is, e.g. "moisture_content".
  std::string unit;       // Unit of the parameter value.
  double baseline_value = 0.0;
  double reference_value = 1.0;
  std::string source;  // The fingerprint table's file.
  Grid simulated;      // [output][condition], NaN where not run (screening).
  std::string description;
  CandidateKind kind = CandidateKind::kEffect;
  std::vector<CalibrationTarget> calibration;  // Empty: no calibration file given.
  // Paired seeds (common random numbers): the fingerprint is the mean of the F paired
  // differences (ŷ_k,j − ŷ_j) over the baseline's seed 1 and the first F − 1 extra seeds, each
  // fingerprint run on its baseline's bed; `simulated` is baseline + that mean. 1: one run.
  int fingerprint_seeds = 1;
  std::vector<std::string> seed_sources;  // The fingerprint tables of seeds 2..F.
  // With F ≥ 2 paired seeds, the measured relative SD of ONE paired difference: the pooled
  //   cv_Δ² = Σ_c Σ_j (d_jc − d̄_c)² / ŷ_c² / Σ_c (F_c − 1),  d_jc = ŷ_k,jc − ŷ_jc,
  // over the cells with two differences or more. < 0: not measured (one seed), and the
  // diagnosis assumes a paired difference scatters like two independent runs (2σ_w²).
  double paired_noise_cv = -1.0;
  // The parameter's range in the DEM catalogue (`soilbin-dem effects` prints it): a value
  // beyond it cannot be run (the sweep refuses the override), and a strength whose whole 95 %
  // interval lies beyond it is evidence that the misfit is made by something else (the
  // outside-the-list check, diagnosis.h). NaN: not given.
  double value_min = std::numeric_limits<double>::quiet_NaN();
  double value_max = std::numeric_limits<double>::quiet_NaN();

  bool is_signed() const { return kind == CandidateKind::kRecalibration; }
  double StrengthToValue(double theta) const {
    return baseline_value + theta * (reference_value - baseline_value);
  }
  double ValuePerTheta() const { return reference_value - baseline_value; }
};

// An effect of the DEM catalogue that was not offered as a candidate (no fingerprint run): the
// diagnosis cannot rule it out, and when it acts on the same pair as the named effect the
// verdict says that the data cannot tell the two apart (the outside-the-list check).
struct UnofferedEffect {
  std::string effect;  // DEM catalogue name, e.g. "linear_cohesion".
  std::string pair;    // "particle-particle", "particle-tool"; empty: unknown (alike to all).
};

struct Confirmation {
  std::string candidate;  // Name of the candidate that was rerun.
  double value = 0.0;     // The parameter value of the rerun (physical units).
  std::string source;
  Grid simulated;
};

struct Dataset {
  std::vector<std::string> factors;
  std::vector<std::string> outputs;
  std::vector<std::string> output_titles;  // Defaults to the output names.
  std::vector<Condition> conditions;
  std::string experiment_source;
  std::string baseline_source;
  Grid measured_mean, measured_sd;
  std::vector<std::vector<int>> measured_n;
  Grid baseline;
  std::vector<Grid> baseline_seeds;  // Extra baseline runs, NaN where a seed lacks a condition.
  std::vector<std::string> seed_sources;
  std::vector<Candidate> candidates;
  std::optional<Confirmation> confirmation;
  // Optional: the baseline at a second resolution (particle size), for the "numerical
  // (resolution)" line of the error budget; NaN where not run.
  std::optional<Grid> baseline_resolution;
  std::string resolution_label;  // e.g. "8 mm particles".
  // Optional: the measured means of repeated preparations of the lab (other sessions on the same
  // conditions, each its own soil preparation), for the preparation's shared offset; NaN where a
  // preparation lacks a condition.
  std::vector<Grid> lab_preparations;
  // The catalogue's effects that were not offered (the manifest's `not_offered`).
  std::vector<UnofferedEffect> not_offered;
  std::vector<std::string> notes;  // Unmatched rows, missing cells and other warnings.
  // The individual baseline runs (seed 1 first) when `baseline` is their mean
  // (AverageBaselineSeeds); empty: the baseline is one run.
  std::vector<Grid> baseline_runs;

  // A cell (output o, condition c) takes part in the diagnosis when both its measured mean and
  // its baseline value exist; a missing one (NaN: an empty cell in either table, e.g. a
  // condition whose run found no rupture, or a lab that did not measure it) is left out of
  // every stage and named in `notes`.
  bool HasCell(int o, int c) const {
    return std::isfinite(measured_mean[o][c]) && std::isfinite(baseline[o][c]);
  }

  int num_outputs() const { return static_cast<int>(outputs.size()); }
  int num_conditions() const { return static_cast<int>(conditions.size()); }
  int CandidateIndex(const std::string& name) const;  // −1 when absent.
  // Internal consistency: sizes, finite measurements, SD ≥ 0, n ≥ 1, unique candidate names.
  Status Validate() const;
};

// Builds the condition list and the measured and baseline grids from the experiment and the
// baseline tables (joined as soilbin-validate joins them).
Result<Dataset> LoadBaseline(const io::CsvTable& experiment, const io::CsvTable& baseline,
                             const std::vector<std::string>& factors,
                             const std::vector<std::string>& outputs);

// Aligns any further simulation table (seed, fingerprint, confirmation) to the dataset's
// conditions. Conditions the table lacks are NaN; rows the experiment lacks are noted and ignored.
// An output with no value at any condition the lab measured (a fingerprint that found no rupture
// where the session has one) is all NaN, said cell by cell, not an error: the diagnosis compares
// only the cells every candidate has.
Result<Grid> AlignSimulation(const Dataset& dataset, const io::CsvTable& experiment,
                             const io::CsvTable& simulation, std::vector<std::string>* notes);

struct UncertaintyOptions {
  bool pool_cv = true;              // Pool the replicate CV over conditions (recommended, n = 3).
  bool include_dem_scatter = true;  // Add s_DEM² from the seed runs where there are any.
  // The measurement is itself one DEM realization: a session that soilbin-synth made from one DEM
  // run, or a DEM result used as the reference. Its packing noise is common to all of its
  // replicates, so their SD does not contain it; this adds s_ref = CV_DEM·|measured mean| (the
  // seed runs' CV) to the combined SE. Without seed runs it adds nothing.
  bool reference_is_dem = false;
  // Model the bed / preparation as a shared random offset per output (see above). false: the
  // cells are independent and s_DEM uses the total run-to-run CV (the model before issue 18).
  bool shared_offset = true;
  // τ_lab, the lab preparation's offset CV. < 0: estimated from Dataset::lab_preparations where
  // there are any, else τ (the bed's) when reference_is_dem, else 0 (unknown: say so).
  double preparation_cv = -1.0;
  bool IsValid(std::string* error) const;
};

struct OutputUncertainty {
  double cv_pooled = 0.0;           // Replicate CV pooled over conditions.
  int cv_dof = 0;                   // Σ (n − 1).
  double dem_cv = 0.0;              // DEM run-to-run CV (0 when no seed runs).
  int dem_dof = 0;                  // Σ (m − 1) over conditions with ≥ 2 runs.
  std::vector<double> se_measured;  // Per condition.
  std::vector<double> s_dem;
  std::vector<double> s_reference;  // The reference's own DEM scatter (reference_is_dem), else 0.
  std::vector<double> se;           // Combined: √(SE²_meas + s²_DEM + s²_ref).
  // The shared offset (shared_offset): τ, σ_w and their degrees of freedom (m − 1 and
  // (m − 1)(C − 1)); τ_lab and where it came from; a_c·SE_c = √(τ²ŷ_c² + τ_lab²ȳ_c²) per condition.
  double bed_cv = 0.0;
  int bed_dof = 0;
  double within_dem_cv = 0.0;
  double preparation_cv = 0.0;
  std::string preparation_source;  // "lab preparations", "reference is DEM", "given", "unknown".
  std::vector<double> shared_sd;
  // Per condition: the baseline runs averaged into it (Dataset::baseline_runs; 1 for one run).
  std::vector<int> runs_averaged;
};

// The one-way random-effects ANOVA of the runs' relative deviations (above) over the conditions
// every run covers. runs[j][c]; NaN cells drop their condition. Fewer than 2 runs or 2 common
// conditions: all zero.
struct SharedOffsetEstimate {
  double tau = 0.0;     // Shared offset CV τ.
  double within = 0.0;  // Independent CV σ_w.
  double ms_run = 0.0, ms_res = 0.0;
  int runs = 0, conditions = 0;
};
SharedOffsetEstimate EstimateSharedOffset(const std::vector<std::vector<double>>& runs);

// The baseline averaged over its runs (issue 18's sizing, docs/diagnose.md "Sizing the DEM
// work"): baseline := the mean over the baseline and its extra seeds (per cell, over the runs
// that have it), baseline_runs := the runs, and every fingerprint keeps its paired difference,
// simulated := mean + (simulated − baseline of seed 1). ComputeUncertainty then gives one run's
// scatter σ_w/√m and the bed's offset τ/√m for the m runs averaged. Without seeds: unchanged.
Dataset AverageBaselineSeeds(const Dataset& dataset);

// Fails when an output has no replicate scatter at all (every n = 1) or a zero mean where the
// CV is needed, naming the output and condition.
Result<std::vector<OutputUncertainty>> ComputeUncertainty(const Dataset& dataset,
                                                          const UncertaintyOptions& options = {});

}  // namespace soilbin::diagnose

#endif  // SOILBIN_DIAGNOSE_DATASET_H_
