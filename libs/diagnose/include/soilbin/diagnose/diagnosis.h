// The diagnosis: where the model fails, which candidate effect explains the misfit, how strong it
// must be, and how far adding it cuts the error. Pure arithmetic on a Dataset (dataset.h).
//
// Notation. The cells i run over (output, condition) pairs. SE_i is the combined uncertainty of
// dataset.h. The standardised residual is reported as in stats/metrics.h,
//   z_i = (ŷ_i − y_i) / SE_i        (positive: the baseline over-predicts),
// and the fit works with r_i = −z_i = (y_i − ŷ_i)/SE_i, the part of the measurement the baseline
// misses. The fingerprint of candidate k (its change per unit relative strength θ, θ = 1 being
// the reference run) in the same units is
//   f_k,i = (ŷ_k,i − ŷ_i) / SE_i.
// Linear response: r ≈ θ_k·f_k with θ_k ≥ 0. Then, with F_k = f_k·f_k and b_k = f_k·r,
//   θ̃_k = b_k / F_k,  SE(θ_k) = 1/√F_k,  θ̂_k = max(0, θ̃_k)       (weighted least squares)
//   χ²_0 = r·r,  Δχ²_k = F_k·θ̂_k² = χ²_0 − χ²_k,  share_k = Δχ²_k / χ²_0
//   p_k  = ½·P(χ²_1 > Δχ²_k) for Δχ²_k > 0, else 1        (chi-bar-square: θ = 0 is on the
//                                                            boundary of θ ≥ 0)
//   AICc_k = χ²_k + 2p + 2p(p + 1)/(N − p − 1), p = 1 (p = 0 for "none")
//   BF_k0 = ∫ L(θ) π(θ) dθ / L(0); the Gaussian likelihood L(θ) ∝ exp(−F_k(θ − θ̃_k)²/2) is exact
//           for the linear model, so the integral is analytic (docs/diagnose.md):
//     half-normal π(θ) = 2/(τ√2π)·exp(−θ²/2τ²):
//       BF = 2σ/√(σ²+τ²) · Φ(θ̃τ/(σ√(σ²+τ²))) · exp(θ̃²τ²/(2σ²(σ²+τ²))),  σ = SE(θ)
//     uniform π(θ) = 1/T on [0, T]:
//       BF = σ√2π/T · [Φ((T − θ̃)/σ) − Φ(−θ̃/σ)] · exp(θ̃²/2σ²)
//   posterior: P(none) ∝ ½, P(k) ∝ ½/K · BF_k0, normalised over none and the K candidates.
//
// The fingerprints' own DEM noise (errors in variables). A DEM run with an effect switched on
// diverges from the baseline's trajectory even on the same bed, so f_k carries DEM noise, and
// the prediction ŷ + θ(ŷ_k − ŷ) = (1 − θ)ŷ + θŷ_k mixes the noise of two runs. With ε₀, ε₁ the
// two runs' DEM errors (variance s²_DEM each, correlation ρ: options.fingerprint_correlation),
//   Var(r_i − θ f_i) = SE_i² + s²_DEM,i·[(1 − θ)² + θ² + 2ρθ(1 − θ) − 1]
//                    = SE_i²·(1 + v_i·θ(θ − 1)),   v_i = 2(1 − ρ)·s²_DEM,i / SE_i²
// (below 1 between the two runs, which average their noise; above 1 beyond them). Least squares
// on a noisy f is biased towards 0 (regression dilution): E[f·r] = θ·F_true + Σv/2 and
// E[f·f] = F_true + Σv. The strength is the moment estimator that removes both biases,
//   θ̃_k = (b_k − Σv_i/2) / (F_k − Σv_i),  θ̂_k = max(0, θ̃_k),
//   SE(θ_k) = √(Σ [f_i² V_i(θ̃_k) + c_i²]) / (F_k − Σv_i),   c_i = v_i (½ − θ̃_k)
// (the sandwich of its estimating equation; c_i, the covariance of f_i's noise with the residual's,
// is Isserlis' cross term),
// with the interval built as in the linear case from θ̃ and that SE (no strength and an
// unbounded interval when F_k ≤ Σv_i: the fingerprint is within its own noise). The estimator
// is consistent and, unlike a misfit Σe²/V(θ), cannot lower its objective by inflating V with a
// large θ when the model is far off. The evidence uses the likelihood of r given the observed f
// (flat prior on the true fingerprint), −2 ln L_k(θ) = Σ [(r_i − θ f_i)²/V_i + ln V_i] + const,
// integrated against the prior by quadrature: ln BF_k0 = ln ∫₀^∞ exp(−(−2 ln L_k(θ) − χ²_0)/2)
// π(θ) dθ (the ln V term charges a weak, noisy fingerprint for "explaining" the residual by a
// large θ whose prediction is mostly noise). Δχ²_k = χ²_0 − Σ (r_i − θ̂_k f_i)²: the plain misfit
// the prediction at θ̂ removes (χ²_k, share, p and AICc follow from it). Without seed runs
// (s_DEM = 0), or with ρ = 1, v = 0 and everything reduces to the linear formulas above.
// Identifiability: cos_jk = f_j·f_k/(|f_j||f_k|); candidates linked by cos > threshold (single
// linkage) form one group, and the verdict names the group with the largest summed posterior.
// The gate: P(χ²_N ≥ χ²_0) > alpha means the baseline agrees within the uncertainties and the
// verdict is "no effect needed", whatever the scores say.
//
// Issue 18: the shared offset, recalibrations, shifts, steps and what the data can see.
// - Generalised least squares. The residuals of one output share the bed's and the
//   preparation's offset: in SE units their covariance is V = I + a aᵀ per output (dataset.h).
//   Every vector (r, every f) is whitened by W = V^(−1/2) = I − c a aᵀ, c = (1 − 1/√(1 + a·a))/a·a
//   (Sherman–Morrison: W² = V⁻¹), per output block, before any of the formulas above; with τ = 0,
//   W = I and they are unchanged. χ²_0 = rᵀV⁻¹r.
// - The gate combines the omnibus test with a test of a common shift per output o:
//   t_o = (Wg_o·Wr)/|Wg_o|, g_o,i = ŷ_i/SE_i on the cells of o (a relative shift), N(0, 1) under
//   the noise model with τ known; τ comes from m − 1 runs, so p_o = P(|T_ν| > |t_o|) with
//   Satterthwaite's ν = (m − 1)/w², w the bed's share of the variance along g; p_gate = min(1, (1 +
//   O)·min(p_omnibus, min_o p_o)) (Bonferroni over the 1 + O tests: the false-alarm rate is at most
//   alpha).
// - A common shift of output o by a fraction s (θ = s/0.1: the reference is a 10 % shift) is an
//   explanation of its own ("shift:<output>"), two-sided, scored as the candidates.
// - Recalibrations (CandidateKind::kRecalibration) are two-sided: θ̂ = θ̃, p = P(χ²_1 > Δχ²), and
//   the Bayes factor with the symmetric prior N(0, τ²) (or uniform on [−T, T]):
//     BF = σ/√(σ² + τ²) · exp(θ̃²τ²/(2σ²(σ² + τ²)))
//     BF = σ√2π/(2T) · [Φ((T − θ̃)/σ) − Φ((−T − θ̃)/σ)] · exp(θ̃²/2σ²).
// - Effects against nuisance recalibrations (Frisch–Waugh–Lovell): with P_R the projection on the
//   whitened recalibration fingerprints, f⊥ = (I − P_R)Wf, r⊥ = (I − P_R)Wr,
//   θ_net = max(0, f⊥·r⊥/f⊥·f⊥), SE_net = 1/|f⊥|, Δχ²_net = |f⊥|²θ_net², p_net boundary: the joint
//   least-squares fit of the effect with every recalibration free. An effect is named only when
//   p_net < alpha (it explains what no recalibration explains as well).
// - Steps: after the first explanation, the candidate (or shift) not alike (|cos| ≤ threshold) to
//   those chosen that lowers the joint misfit most is added if its Δχ² is significant at
//   alpha/(number tried) and its conditional Bayes factor is above 1, whether or not the misfit
//   left (P(χ²_{N−p} ≥ χ²_left), p the strengths fitted) passes the gate: that omnibus test
//   misses a one-dimensional remainder; joint fits solve the least squares with θ ≥ 0 for
//   effects by active sets. When the misfit left fails the gate, the model misses something none
//   of the candidates explains, and the residual pattern left is reported.
// - Detectable size: the smallest strength at which the gate fires with probability
//   `detect_power` (nothing is fitted before it does): the omnibus χ² over the gate's N cells at
//   alpha/(1 + O) is noncentral with λ = θ²|Wf|², each shift test's t_o is shifted by
//   θ(Wg_o·Wf)/|Wg_o|; the largest of their powers (a lower bound of the union's) reaches
//   detect_power at θ_det (GatePower). Also the mean relative change of each output it causes.
#ifndef SOILBIN_DIAGNOSE_DIAGNOSIS_H_
#define SOILBIN_DIAGNOSE_DIAGNOSIS_H_

#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/diagnose/dataset.h"

namespace soilbin::diagnose {

enum class ThetaPrior { kHalfNormal, kUniform };
const char* ToString(ThetaPrior p);  // "half-normal", "uniform"
Result<ThetaPrior> ThetaPriorFromString(std::string_view s);

enum class Verdict {
  kAgrees,         // Gate: the baseline agrees within the uncertainties; no effect needed.
  kNoneExplains,   // Misfit, but "none" is at least as probable as any candidate group.
  kEffect,         // One candidate (a group of one) is the most probable explanation.
  kGroup,          // A group of look-alike candidates; the data cannot tell them apart.
  kRecalibration,  // A calibrated parameter set elsewhere explains the misfit: recalibrate it.
  kShift,          // A common shift of an output beyond the bed-to-bed scatter, and no pattern.
  kLookAlike,      // An effect and a recalibration (or a shift) explain it as well: both named.
};
// "agrees", "none-explains", "effect", "group", "recalibration", "shift", "look-alike"
const char* ToString(Verdict v);

struct DiagnosisOptions {
  double gate_alpha = 0.05;  // "Agrees" when P(χ²_N ≥ χ²_0) > gate_alpha.
  ThetaPrior prior = ThetaPrior::kHalfNormal;
  // Half-normal: τ (θ's prior scale, in units of the reference strength); uniform: the upper end
  // T of [0, T]. The default says "strengths up to about the reference are plausible".
  double prior_scale = 1.0;
  double similarity_threshold = 0.9;  // cos above this: one group.
  UncertaintyOptions uncertainty;
  // Confirmation: the rerun agrees with the prediction when
  // |χ²_actual − χ²_predicted| ≤ max(confirm_tolerance_abs, confirm_tolerance_rel·χ²_predicted).
  double confirm_tolerance_rel = 0.25;
  double confirm_tolerance_abs = 2.0;
  double profile_delta = 3.841458820694124;  // χ²_1 95 % quantile: the profile interval.
  // ρ, the correlation of a fingerprint run's DEM noise with the baseline's, in [0, 1]. 1 (the
  // default): the fingerprints are taken as exact and the fit is the linear one. 0: the run with
  // the effect diverges from the baseline like a run on another seed (what the reduced bins show
  // even with common random numbers: docs/diagnose.md), and the strength is corrected for the
  // fingerprints' noise; use it when the fingerprints stand well above that noise (|f| several
  // times fingerprint_noise_norm), since near it the corrected estimate is, honestly, unstable.
  double fingerprint_correlation = 1.0;
  bool leave_one_out = true;
  double detect_power = 0.8;  // The detectable size is found with this probability at alpha.
  int max_steps = 3;          // Explanations added one after the other at most.
  // The resolution line: the model is "not resolved enough" when the RMS relative change from
  // the second resolution is at least this fraction of the RMS relative residual.
  double resolution_ratio = 0.5;
  bool IsValid(std::string* error) const;
};

// One cell of the residual map.
struct ResidualCell {
  int output = 0;
  int condition = 0;
  double measured = 0.0;
  double baseline = 0.0;
  double se_measured = 0.0;
  double s_dem = 0.0;
  double se = 0.0;
  double z = 0.0;  // (baseline − measured)/SE.
};

struct CandidateScore {
  std::string name;
  int group = 0;  // Index into Diagnosis::groups.
  int num_cells = 0;
  double fingerprint_norm = 0.0;  // |f_k| = √F_k: the effect's size in standard errors.
  // √tr(W D W), D = diag(2 s²_DEM,i/SE²_i) (s_DEM of one run; over F for a fingerprint averaged
  // over F paired seeds): the size that one DEM run's scatter alone would give a whitened
  // fingerprint (whatever ρ). A fingerprint no larger than this is "below DEM noise": rerun it at
  // a higher reference strength (or on more paired seeds).
  double fingerprint_noise_norm = 0.0;
  double theta_unclipped = 0.0;  // θ̃.
  double theta = 0.0;            // θ̂ = max(0, θ̃).
  double theta_se = 0.0;
  double theta_ci_low = 0.0, theta_ci_high = 0.0;  // From the misfit profile (Δχ² = 3.84).
  double value = 0.0, value_se = 0.0, value_ci_low = 0.0, value_ci_high = 0.0;  // Physical.
  double profile_min = 0.0;  // Σ (r − θ̂ f)², the base of the linear profile interval.
  double chi2 = 0.0;        // Σ (r − θ̂ f)²: the misfit left after adding the effect at θ̂.
  double chi2_p = 0.0;      // P(χ²_{N−1} ≥ χ²_k): misfit left.
  double delta_chi2 = 0.0;  // Misfit removed.
  double share_explained = 0.0;
  double p_boundary = 1.0;
  double aicc = 0.0;
  double log_bayes_factor = 0.0;  // ln BF_k0.
  double posterior = 0.0;
  double loo_rms = 0.0;         // Leave-one-condition-out RMS prediction error (SE units).
  int loo_wins = 0;             // Leave-one-out folds in which this candidate's group wins.
  std::string verdict;          // One word per row: "chosen", "in chosen group", "weaker", ...
  std::string kind = "effect";  // "effect", "recalibration", "shift".
  bool is_signed = false;       // Two-sided strength (recalibrations and shifts).
  int shift_output = -1;        // For a shift: the output it moves.
  // An effect fitted jointly with every recalibration (nuisance): see above. NaN without any.
  double theta_net = 0.0, theta_net_se = 0.0, delta_chi2_net = 0.0, p_net = 1.0;
  bool has_net = false;
  // The smallest strength at which the gate fires with probability detect_power (GatePower),
  // and the mean relative change (%) of every output it causes (signed).
  double detectable_theta = 0.0;  // ∞: not at any strength (changes NaN).
  // ∞ because the gate's power levels off below detect_power (the SEs grow with the change),
  // not because the fingerprint is within its noise.
  bool detectable_saturated = false;
  std::vector<double> detectable_change_pct;
  // The calibration tests at θ̂: broken when any is beyond its tolerance.
  bool breaks_calibration = false;
  std::string calibration_note;  // "repose_deg 36.1 (target 32 ± 2)".
};

// One step of the explanation: what was added, and the joint fit of everything added so far.
struct DiagnosisStep {
  std::string name;                // Candidate or "shift:<output>".
  int candidate = -1;              // Index into Diagnosis::candidates, or −1 for a shift.
  int shift_output = -1;           // For a shift.
  std::vector<std::string> names;  // Everything in the joint fit after this step.
  // Their joint strengths: the errors-in-variables fit's where the fingerprints are noisy
  // (ρ < 1; FitJointly with JointNoise), else the linear fit's. chi2_after, p_added, p_left and
  // the residual pattern are always the linear fit's (the most the columns can remove), so with
  // ρ < 1, Σ(r − Σθ_j f_j)² at these θ is not chi2_after.
  std::vector<double> theta;
  std::vector<double> theta_se;   // Their standard errors (JointFit::theta_se).
  std::vector<double> theta_dof;  // Student's dof of θ/SE (JointFit::theta_dof; ∞: normal).
  double chi2_before = 0.0, chi2_after = 0.0;  // χ² (GLS) before and after this step.
  double p_added = 1.0;                        // Significance of this step's Δχ².
  double p_left = 1.0;                         // P(χ²_{N−p} ≥ χ²_after): the misfit left.
};

// What is left after the steps (or the baseline's residual when there are none), in SE.
struct ResidualPattern {
  struct PerOutput {
    double mean_z = 0.0, rms_z = 0.0;
    int beyond_2se = 0;
    std::vector<double> slope_per_factor;  // d z / d factor (SE per factor unit), NaN if none.
    std::vector<double> trend_t;           // The slope's t statistic.
  };
  std::vector<PerOutput> outputs;
  std::vector<std::pair<int, int>> worst;  // (output, condition), the largest |z| first (≤ 5).
  std::vector<double> worst_z;
  std::vector<double> left;  // The residual left per cell (SE), `cells` order.
};

// The error budget of one output: RMS relative sizes (fractions) over the conditions.
struct ErrorBudgetLine {
  double measurement = 0.0;  // SE_meas/|ȳ|.
  double dem_scatter = 0.0;  // s_DEM/|ŷ| (the independent part).
  double bed = 0.0;          // √(τ² + τ_lab²): the shared offset.
  double resolution = -1.0;  // |ŷ_res − ŷ|/|ŷ|; < 0 without a second resolution.
  double residual = 0.0;     // |ȳ − ŷ|/|ŷ|.
};

// The outside-the-list check of a named effect (issue 18: an unlisted effect that looks like a
// listed one is taken for it). The posterior compares the offered candidates only; what the data
// can say against the named effect k (θ̂ its strength):
//  - the outputs' ratio: the fingerprint fixes how much each output moves per unit strength, so
//    every output fitted alone asks for the same θ when k is the cause. Per output o (its own
//    whitened block, the same fit as the whole): θ̃_o = (Wf_o·Wr_o)/|Wf_o|², SE_o = 1/|Wf_o|
//    (the sandwich SE with noisy fingerprints), and
//      Q = Σ_o (θ̃_o − θ̄)²/SE_o²,  θ̄ = Σ_o θ̃_o/SE_o² / Σ_o 1/SE_o²,  p = P(χ²_{O'−1} > Q)
//    over the O' outputs k moves (SE_o finite); p < alpha: the outputs ask for different
//    strengths, so its fingerprint's shape across outputs is not the data's;
//  - the catalogue's range: the strength's whole 95 % interval beyond the parameter's range
//    (Candidate::value_max; no such effect can be that strong); a point estimate beyond it alone
//    only says that no rerun can be made at it;
//  - the effects of the catalogue not offered (Dataset::not_offered) on k's pair (or of unknown
//    pair): the data cannot rule them out.
// `evidence` (either of the first two fires): the verdict warns that k explains the misfit only
// as a look-alike of something outside the list (warning "unlisted-look-alike"); without
// evidence but with unoffered effects on its pair it says they cannot be told from k
// ("untested-alternatives").
struct OutsideListCheck {
  bool checked = false;
  int candidate = -1;
  std::vector<double> theta_per_output, se_per_output;  // NaN/∞ where k does not move it.
  double ratio_q = 0.0, ratio_p = 1.0, ratio_theta = 0.0;
  int ratio_dof = 0;
  bool ratio_fires = false;
  bool value_beyond_range = false;           // θ̂'s value outside [value_min, value_max].
  bool interval_beyond_range = false;        // The whole 95 % interval outside it.
  std::vector<std::string> unoffered_alike;  // not_offered on k's pair.
  bool evidence = false;
};

// The verdict as data: what is named, the steps, what is missed, and the flags the text states.
struct VerdictStatement {
  Verdict verdict = Verdict::kAgrees;
  std::vector<std::string> named;     // The explanation (or look-alikes) the verdict names.
  bool misses_something = false;      // A misfit beyond the noise that nothing explains.
  bool resolution_limited = false;    // The resolution moves the outputs as much as the misfit.
  OutsideListCheck outside;           // The named effect against effects outside the list.
  std::vector<std::string> warnings;  // Codes: "influential-conditions", "below-dem-noise",
                                      // "breaks-calibration", "negative-prediction",
                                      // "partial-confirmation", "screening",
                                      // "preparation-unknown", "effect-not-beyond-recalibration",
                                      // "unlisted-look-alike", "untested-alternatives",
                                      // "value-beyond-range".
  std::string text;                   // The verdict in words (FormatVerdictText).
};

struct CandidateGroup {
  std::vector<int> members;  // Candidate indices.
  std::string name;          // "a" or "a | b".
  double posterior = 0.0;
};

struct LooCondition {
  int condition = 0;
  std::string winner;  // Group name, or "none", with this condition left out.
  bool changes_winner = false;
  std::vector<double> theta;  // θ̂ of each candidate without this condition.
  double none_error = 0.0;    // Σ r² at the left-out cells (what "none" predicts: 0).
};

// The rerun at the estimated strength, and one secant correction.
struct ConfirmationCheck {
  std::string candidate;
  double theta_run = 0.0;  // (value − baseline_value)/(reference − baseline).
  double chi2_predicted = 0.0;
  double chi2_actual = 0.0;
  bool agrees = false;
  // Secant: the chord fingerprint g = (ŷ_conf − ŷ)/(θ_run·SE) through the two runs replaces f;
  // θ' is fitted as θ̂ is (with the chord's noise v/θ_run² and covariance v/(2θ_run)) and has
  // its interval.
  double theta_corrected = 0.0;
  double theta_corrected_se = 0.0;
  double theta_corrected_ci_low = 0.0, theta_corrected_ci_high = 0.0;
  double value_corrected = 0.0;
  double chi2_corrected_predicted = 0.0;
  bool rerun_recommended = false;
};

struct Diagnosis {
  DiagnosisOptions options;
  std::vector<OutputUncertainty> uncertainty;
  std::vector<ResidualCell> cells;        // Every (output, condition) of the dataset.
  int num_cells = 0;                      // Cells used for scoring (all candidates present).
  std::vector<int> scoring_cells;         // Indices into `cells`.
  std::vector<double> fingerprint_noise;  // v_i over the scoring cells (see above).
  // Some candidate was not run at some condition (every output of its table empty there): a
  // screening pass, whose fingerprints next_runs.csv completes.
  bool screening = false;
  // Cells not scored because a candidate's run gave no value there although it ran (another
  // output of that condition has one: e.g. no rupture found). A rerun gives the same, so they
  // are not a screening; "candidate: output at condition", said in the verdict.
  std::vector<std::string> no_value_cells;
  double chi2_baseline = 0.0;     // Plain Σ z² over all cells.
  double chi2_baseline_p = 1.0;   // P(χ²_N ≥ χ²_gls): the omnibus test.
  double chi2_gls = 0.0;          // rᵀV⁻¹r over all cells (= chi2_baseline when τ = 0).
  std::vector<double> shift_t;    // Per output: the common-shift statistic t_o.
  std::vector<double> shift_p;    // Its two-sided p.
  std::vector<double> shift_dof;  // Its Satterthwaite degrees of freedom (∞: normal).
  // The critical values at alpha/(1 + O): the omnibus χ²_N's and each shift test's |t|.
  double gate_chi2_critical = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> shift_t_critical;
  double gate_p = 1.0;                 // The combined gate (Bonferroni), above.
  std::vector<double> shared_loading;  // a_i per cell (`cells` order), SE units.
  double chi2_scoring = 0.0;           // Over the scoring cells.
  double aicc_none = 0.0;
  double posterior_none = 0.0;
  double loo_rms_none = 0.0;
  bool gate_passed = false;  // The baseline agrees within the uncertainties.
  std::vector<CandidateScore> candidates;
  std::vector<CandidateScore> shifts;                 // One per output: "shift:<output>".
  std::vector<std::vector<double>> shift_similarity;  // [output][candidate] cosines.
  std::vector<DiagnosisStep> steps;
  ResidualPattern pattern;
  std::vector<ErrorBudgetLine> budget;  // Per output.
  VerdictStatement statement;
  std::vector<CandidateGroup> groups;
  std::vector<std::vector<double>> similarity;  // Cosine matrix over candidates.
  std::vector<LooCondition> loo;
  std::vector<int> influential_conditions;  // Omission changes the winner.
  Verdict verdict = Verdict::kAgrees;
  int chosen = -1;        // Candidate index (best member of the winning group), −1 for none.
  int chosen_group = -1;  // Group index.
  int chosen_shift = -1;  // Output index when the verdict is a shift.
  std::string summary;    // The verdict in a sentence or three (= statement.text).
  std::optional<ConfirmationCheck> confirmation;
  // Candidates worth completing after a screening pass (cumulative posterior ≥ 95 %, plus
  // their group members), and those that can be dropped.
  std::vector<int> leading;
};

// The whole diagnosis. Fails on an inconsistent dataset or invalid options. It runs the stages
// below in order; each reads what the earlier ones wrote into the Diagnosis.
Result<Diagnosis> Diagnose(const Dataset& dataset, const DiagnosisOptions& options = {});

// 1. Uncertainty: the standard errors, the shared offset, the residual map, the scoring cells,
//    the whitened χ² and the gate.
Status UncertaintyStage(const Dataset& dataset, Diagnosis* diagnosis);
// 2. Fits: every candidate and every output's shift alone, the effects' net fits against the
//    recalibrations, the detectable sizes and the calibration checks.
Status FitStage(const Dataset& dataset, Diagnosis* diagnosis);
// 3. Evidence: the posterior over none, the candidates and the shifts.
void EvidenceStage(Diagnosis* diagnosis);
// 4. Groups: the cosine similarity of the whitened fingerprints and the look-alike groups.
void GroupStage(const Dataset& dataset, Diagnosis* diagnosis);
// 5. Verdict: the winner, the steps, the residual pattern, the error budget, leave-one-out, the
//    leading candidates, the confirmation and the structured verdict with its text.
Status VerdictStage(const Dataset& dataset, Diagnosis* diagnosis);
// The verdict in words, from the structured verdict and the scores.
std::string FormatVerdictText(const Dataset& dataset, const Diagnosis& diagnosis);

// W x per output block over the cells where mask is true (all when empty); x, a and the output
// of each entry are parallel. Cells outside the mask are returned unchanged.
std::vector<double> Whiten(const std::vector<double>& x, const std::vector<double>& a,
                           const std::vector<int>& output_of, const std::vector<char>& mask = {});
// The joint fit of several whitened fingerprints to r, θ ≥ 0 where !is_signed (the steps).
//
// Exact columns (noise.v empty or zero, the default ρ = 1): least squares over the active sets,
// theta_se = √[(XᵀX)⁻¹]_jj with X the columns (r is in SE units, so these are in θ units): each
// strength's error with every other strength free, whether or not the active set holds it at 0.
// Two columns at cosine c give 1/(|f_j| √(1 − c²)). Infinity where XᵀX is singular.
//
// Noisy fingerprints (noise.v the whitened v_i, noise.noisy marking the DEM fingerprints; a
// shift's column is exact): the joint form of the single fit's moment estimator. Fingerprint j
// is the difference of its run and the baseline's, so in SE units its noise per cell has
// variance v_i, two fingerprints' noises covary by v_i/2 (the shared baseline), and each
// fingerprint's noise covaries with r's by v_i/2. With S_jk = Σ_i v_i (1 + δ_jk)/2 and
// s_j = Σ_i v_i/2 over the noisy columns,
//   (XᵀX − S) θ̃ = Xᵀr − s,
// solved over the active sets (the full set when it is feasible, else the feasible subset of
// least plain Σ(r − Xθ)²); the standard errors are the sandwich of that estimating equation,
//   Cov θ̃ = A⁻¹ [Σ_i x_i x_iᵀ V_i(θ̃) + c_i c_iᵀ] A⁻¹,   A = XᵀX − S,
//   V_i(θ) = 1 + (v_i/2)·[(1 − Σ_j θ_j)² + Σ_j θ_j² − 1]   (the sums over the noisy columns),
//   c_ij = (v_i/2)(1 − Σ_k θ_k − θ_j) for a noisy column, 0 for an exact one,
// V_i the variance of r_i − Σ θ_j x_ij when the baseline and every fingerprint run scatter
// independently, c_ij the covariance of column j's noise with it (one column: 1 + v_i θ(θ − 1)
// and v_i(½ − θ), the single fit's). Where A is not positive
// definite (a fingerprint within its own noise) the strengths are the linear fit's and every
// standard error is infinite. With v = 0 everything is the exact case.
//
// theta_dof: Student's degrees of freedom of θ_j / SE_j when the bed's τ² of output o comes from
// ν_o runs (noise.bed_dof; noise.bed the whitened loadings W a_o of output o over the cells):
// θ̃ = L r with L = A⁻¹Xᵀ, whose variance has the bed's part Σ_o (l_j·W a_o)², so by
// Satterthwaite ν_j = SE_j⁴ / Σ_o (l_j·W a_o)⁴/ν_o (the independent part's dof infinite; the
// gate's shift test is, approximately, the one-column case: it takes the bed's share along the
// unwhitened shift). Infinity without noise.bed. The whole shared loading (the bed's and the
// lab preparation's offsets) is given the bed's ν, as in the gate.
struct JointNoise {
  std::vector<double> v;                 // Per cell (whitened), empty: exact columns.
  std::vector<char> noisy;               // Per column: a DEM fingerprint (1) or exact (0).
  std::vector<std::vector<double>> bed;  // Per output: W a_o over the cells.
  std::vector<double> bed_dof;           // Per output: ν_o (0 or ∞: τ known).
};
struct JointFit {
  std::vector<double> theta;
  std::vector<double> theta_se;
  std::vector<double> theta_dof;  // ∞ where τ is known or no bed is given.
  double chi2 = 0.0;              // Plain Σ (r − Xθ)² at θ.
};
JointFit FitJointly(const std::vector<std::vector<double>>& columns,
                    const std::vector<char>& is_signed, const std::vector<double>& r,
                    const JointNoise& noise = {});
// P(|T_ν| > |t|) of Student's t (the normal's beyond 10⁶ dof).
double StudentTwoSidedP(double t, double dof);
// P(χ²_k(λ) > x), the noncentral χ² tail, as the Poisson mixture of central tails:
// Σ_j e^{−λ/2} (λ/2)^j / j! · P(χ²_{k+2j} > x), summed over the Poisson's bulk (±12 SD).
double NoncentralChiSquareUpperTail(double x, int k, double lambda);
// The probability that the gate of `diagnosis` (its cells, loadings, shift dof, alpha) fires when
// the truth is the baseline plus θ·f, with wf the whitened fingerprint over the scoring cells and
// wshift the whitened shift directions (see "Detectable size" above): the largest of the
// omnibus test's and the shift tests' powers, a lower bound of the union's.
double GatePower(const Diagnosis& diagnosis, const std::vector<double>& wf,
                 const std::vector<std::vector<double>>& wshift, double theta);
// The per-cell noise of a whitened fingerprint: diag(W diag(v) W) (the moment estimator of the
// noisy-fingerprint fit needs its trace).
std::vector<double> WhitenNoise(const std::vector<double>& v, const std::vector<double>& a,
                                const std::vector<int>& output_of,
                                const std::vector<char>& mask = {});
// Two-sided ln BF (recalibrations, shifts), priors as above.
double LogBayesFactorSigned(double theta_unclipped, double theta_se, ThetaPrior prior,
                            double prior_scale);

// Primitives, exposed for tests and for the docs' equations.
double LogNormalCdf(double x);             // ln Φ(x), accurate far into the lower tail.
double BoundaryPValue(double delta_chi2);  // ½·P(χ²_1 > Δχ²), 1 at Δχ² ≤ 0.
double LogBayesFactor(double theta_unclipped, double theta_se, ThetaPrior prior,
                      double prior_scale);  // ln BF_k0 as above.
double Aicc(double chi2, int num_params, int num_cells);
double CosineSimilarity(const std::vector<double>& a, const std::vector<double>& b);

// f_k over the scoring cells.
std::vector<double> FingerprintVector(const Dataset& dataset, const Diagnosis& diagnosis, int k);
std::vector<double> ResidualVector(const Diagnosis& diagnosis);  // r over the scoring cells.

// The effective-variance misfit χ²(θ) = Σ (r_i − θ f_i)²/V_i, V_i = 1 + v_i·u(u − 1),
// u = θ/θ_unit (plain Σ (r_i − θ f_i)² with v empty), over the cells
// where mask is true (all when empty): θ_unit = 1 for a fingerprint run at the reference, θ_run
// for the secant chord through a rerun at θ_run.
double MisfitProfile(const std::vector<double>& r, const std::vector<double>& f,
                     const std::vector<double>& v, double theta, double theta_unit = 1.0,
                     const std::vector<char>& mask = {});
// The same with log_det: −2 ln L = Σ [(r_i − θ f_i)²/V_i + ln V_i], the evidence's likelihood.
double Deviance(const std::vector<double>& r, const std::vector<double>& f,
                const std::vector<double>& v, double theta, double theta_unit,
                const std::vector<char>& mask, bool log_det);

// The simulation predicted at strength θ of candidate k: ŷ + θ(ŷ_k − ŷ), [output][condition]
// (NaN where the fingerprint is missing).
Grid PredictedSimulation(const Dataset& dataset, int k, double theta);

}  // namespace soilbin::diagnose

#endif  // SOILBIN_DIAGNOSE_DIAGNOSIS_H_
