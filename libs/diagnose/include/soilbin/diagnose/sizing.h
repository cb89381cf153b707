// Sizing the DEM work of a diagnosis (issue 18, docs/diagnose.md "Sizing the DEM work"): how many
// extra baseline seeds S and seeds per fingerprint F make an effect of a given size visible.
//
// From a pilot (what has been run: the baseline, its extra seeds, the fingerprints, the lab
// session) the uncertainty stage of the diagnosis (UncertaintyStage on the pilot averaged over its
// seeds, AverageBaselineSeeds) gives, per scoring cell i (output o, condition c):
//   L_i² = SE²_meas,i·n_i/n' + s²_ref,i   the lab's part (the measurement's SE with n' replicates
//                                          instead of n; the reference's own DEM run with
//                                          --reference-is-dem): no DEM work shrinks it
//   s_w,i = σ_w·|ŷ_i|                     one DEM run's independent scatter
//   b_i = τ·|ŷ_i|                         one bed's shared offset (its CV τ from m_pilot − 1 dof)
//   p_i = τ_lab·|ȳ_i|                     the lab preparation's shared offset: no DEM work
//                                          shrinks it
//   Δ_k,i                                 the paired fingerprint change of candidate k (θ = 1).
// A plan averages the baseline over m = 1 + S runs (analyze --average-seeds) and each fingerprint
// over F paired seeds. Then
//   SE_i(m)² = L_i² + s_w,i²/m,   a_i(m) = √(b_i²/m + p_i²)/SE_i(m),   f_k,i(m) = Δ_k,i/SE_i(m),
// W(m) = (I + a aᵀ)^(−1/2) per output (diagnosis.h's Whiten), and, as the diagnosis computes it,
//   θ_det(m) = (z_{1−α'} + z_power)/|W(m) f_k(m)|
// with the mean relative change of each output at θ_det. F does not enter θ_det (the linear fit
// takes the fingerprint as exact); it decides whether the fingerprint stands above its own noise:
//   SNR_k(m, F) = |W(m) f_k(m)| / √tr(W(m) D W(m)),  D = diag(2 s_w,i²/(F·SE_i(m)²))
// (2 s_w,i² replaced by (cv_Δ ŷ_i)² where the pilot's paired seeds measured it,
// Candidate::paired_noise_cv)
// (the "below DEM noise" flag of the diagnosis is SNR ≤ 1). A plan meets the target θ_T when
// θ_det ≤ θ_T and SNR > min_fingerprint_snr (any SNR when it is 0). The floor (S, F → ∞): SE_i² =
// L_i², a_i = p_i/L_i — the lab's measurement and preparation alone; a target below it is
// unreachable by DEM work.
#ifndef SOILBIN_DIAGNOSE_SIZING_H_
#define SOILBIN_DIAGNOSE_SIZING_H_

#include <filesystem>
#include <string>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/diagnose/dataset.h"
#include "soilbin/diagnose/diagnosis.h"
#include "soilbin/diagnose/plan.h"

namespace soilbin::diagnose {

struct SizingOptions {
  // The diagnosis whose detectable sizes are predicted: gate_alpha, detect_power (the power)
  // and the uncertainty options (reference_is_dem, preparation_cv, shared_offset, pool_cv).
  DiagnosisOptions diagnosis;
  std::vector<int> seeds = {0, 1, 2, 4, 8, 16, 32};   // S: extra baseline seeds of a plan.
  std::vector<int> fingerprint_seeds = {1, 2, 4, 8};  // F: paired seeds per fingerprint.
  int lab_replicates = 0;                             // n' (0: the pilot's own n per condition).
  // The target: exactly one of a change of `target_output` in percent (effects: the strength
  // whose mean relative change of that output is this; shifts: a shift of this size) and a
  // strength θ in reference strengths (the candidates only).
  double target_change_percent = 0.0;
  std::string target_output;  // Empty: the first output.
  double target_theta = 0.0;
  // The diagnosis's own rule: a fingerprint at most this S/N is "below DEM noise" (2: well above
  // it, as the noisy-fingerprint correction wants).
  double min_fingerprint_snr = 1.0;
  double seconds_per_condition = 0.0;   // CPU seconds of one DEM run of one condition; 0: unknown.
  std::vector<std::string> candidates;  // Empty: every candidate with a table.
  bool IsValid(const Dataset& pilot, std::string* error) const;
};

// One plan (S, F) for one candidate or shift.
struct SizingRow {
  std::string name;           // Candidate, or "shift:<output>".
  std::string kind;           // "effect", "recalibration", "shift".
  int seeds = 0;              // S.
  int fingerprint_seeds = 0;  // F (0 for a shift: no fingerprint run).
  int runs_averaged = 1;      // m = 1 + S.
  double detectable_theta = 0.0;
  std::vector<double> detectable_change_pct;  // Per output, signed.
  double fingerprint_snr = 0.0;               // ∞ for a shift.
  bool meets = false;
  int dem_runs = 0;     // The whole plan's budget (ComputeRunBudget, without the correction).
  double cpu_s = -1.0;  // dem_runs × seconds_per_condition; < 0: unknown.
};

// What the parts of one candidate's (or shift's) detectable size are, and its floor.
struct CandidateSizing {
  std::string name, kind;
  double change_per_theta_pct = 0.0;  // Mean change of the target output at θ = 1 (%).
  double target_theta = 0.0;          // θ_T (∞ when the candidate does not move the output).
  double pilot_theta = 0.0;           // θ_det at the pilot's own S and F (and lab_replicates).
  double pilot_snr = 0.0;
  double floor_theta = 0.0;           // S, F → ∞.
  double floor_theta_lab_only = 0.0;  // S, F and the lab replicates → ∞: the preparation alone.
  bool reachable = false;             // θ_T ≥ floor (by DEM work, with the lab as planned).
  std::string floor_part;             // The dominant lab part of the floor, in words.
  int smallest_plan = -1;             // Index into Sizing::rows: the cheapest plan meeting θ_T.
};

struct Sizing {
  SizingOptions options;
  int pilot_seeds = 0;              // The pilot's extra baseline seeds.
  int pilot_fingerprint_seeds = 1;  // The smallest F among the pilot's fingerprints.
  int conditions = 0;
  int target_output = 0;
  // RMS over the target output's cells, as fractions of the value: the parts above at the pilot.
  double lab_cv = 0.0, within_cv = 0.0, bed_cv = 0.0, preparation_cv = 0.0;
  std::string preparation_source;
  std::vector<CandidateSizing> candidates;  // The candidates, then the shifts.
  std::vector<SizingRow> rows;              // Per candidate and shift, per (S, F).
  // The cheapest (S, F) meeting the target for every candidate and shift that can reach it
  // (fewest DEM runs, then fewest seeds); meets_all false when some cannot.
  int chosen_seeds = -1, chosen_fingerprint_seeds = -1;
  bool meets_all = false;
  RunBudget budget;  // Of the chosen plan.
  std::vector<std::string> notes;
};

// Fails on invalid options (InvalidArgument: a usage error) and on a pilot without seeds of the
// baseline (the bed's and the within-bed parts cannot be told without them).
Result<Sizing> SizeDiagnosis(const Dataset& pilot, const SizingOptions& options);

// The table in words: per candidate the pilot's size, the floor and the smallest plan, then the
// chosen plan with its budget.
std::string FormatSizingText(const Dataset& pilot, const Sizing& sizing);

// sizing.csv (one row per candidate/shift and plan) and sizing.md (the summary and the table),
// written atomically into out_dir.
Status WriteSizing(const Dataset& pilot, const Sizing& sizing,
                   const std::filesystem::path& out_dir);

}  // namespace soilbin::diagnose

#endif  // SOILBIN_DIAGNOSE_SIZING_H_
