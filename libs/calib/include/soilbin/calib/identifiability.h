// What the targets pin down, and what they leave free.
//
// Scaled sensitivities at a solution x* (coded free units; central differences of step h):
//   S_ij = ∂r_i/∂x_j = (∂y_i/∂x_j) / s_i
// i.e. the change of target i, in units of its uncertainty s_i (problem.h), when parameter j moves
// by half its range. Also reported as the normalised sensitivity J_ij = (∂y_i/∂x_j) / |T_i|
// (relative target change per half range) and the correlations of the columns of S,
// corr(j, l) = S_jᵀS_l / (‖S_j‖ ‖S_l‖): two parameters whose columns are parallel act on the
// targets only as one combination.
//
// SVD. S = U Σ Vᵀ with singular values σ_1 ≥ … ≥ σ_k (σ_q = 0 for q > m targets). A direction v_q
// with σ_q < 1 moves the targets by less than one uncertainty over half the range: the targets do
// not see it (a null-space direction, printed as the combination of parameters it changes).
//
// Linearised posterior. With a uniform prior on the box replaced by a Gaussian of sd 1 (a half
// range) in coded units, the posterior covariance is C = (SᵀS + I)⁻¹ and the posterior sd of
// parameter j, relative to its prior, is √C_jj ∈ (0, 1]. A parameter is identifiable when the
// targets shrink that ratio below `identifiable_ratio` (default 0.5); its 1σ uncertainty in
// natural units is then √C_jj · half range.
//
// The set that fits equally well (nonlinear, no Gaussian assumption): `samples` points uniform in
// the box are evaluated with a cheap model (the surrogate or an analytic model) and kept when
// every |y_i − T_i| ≤ k·s_i (k = `acceptance_sigma`, default 2); per-parameter minimum, maximum and
// 5 %–95 % quantiles of the kept points are reported. A parameter whose kept range covers most of
// its box is not pinned down, whatever the point estimate says: the verdict `identifiable` needs
// both √C_jj < `identifiable_ratio` (locally) and, when some samples were kept, a 5–95 % span of
// at most `max_accepted_fraction` (default 0.5) of the range (globally). The two disagree where a
// response curves: at a point of a curved valley the local slopes can be steep while the valley
// runs across the whole box.
//
// Noisy models (the DEM). A DEM response scatters at fixed parameters (the packing of a small
// bed changes chaotically with every parameter), and an interpolating surrogate turns that
// scatter into slopes: between two runs a coded distance δ apart, a scatter σ reads as a slope
// σ/δ, large where the sequential calibration clusters its runs. For such models the
// sensitivities come from the runs by least squares instead (RegressRuns): per target the plane
//   y_i ≈ a_i + b_iᵀx   over the n runs (coded), residual sd σ_i with n − k − 1 degrees of freedom
// — σ_i measures the model's scatter plus its curvature over the runs, both of which limit what a
// target can resolve. `model_noise` σ_i then enters every target scale in quadrature,
//   s_i' = √(s_i² + σ_i²),
// in S, the posterior and the acceptance test, so a parameter whose effect is below the model's
// own scatter is reported as not identifiable however precise the measurement.
//
// Curved responses (a CCD's quadratic surfaces). A plane through the runs of a wide design is
// the average slope over the box; where a response curves (a square term, an interaction such as
// static × rolling friction) the slope at the solution can differ from it in size and sign, and
// the curvature lands in σ_i as if it were scatter. When the article's workflow has fitted a
// quadratic response surface per target (stats::FitResponseSurface on a CCD),
//   ŷ_i(x) = b_0 + Σ_j b_j x_j + Σ_j b_jj x_j² + Σ_{j<l} b_jl x_j x_l,
// SurfaceSensitivity makes it the cheap model instead: the central differences of S are then the
// surfaces' local derivatives at x* (exact for a quadratic: ∂ŷ_i/∂x_j = b_j + 2 b_jj x_j +
// Σ_l b_jl x_l), the set that fits equally well follows the curved valleys, and `model_noise` is
// the surfaces' residual standard error (√(RSS/(n − p)): the DEM's scatter plus the lack of fit
// of the quadratic), added to the target scales as the regression's σ_i is.
#ifndef SOILBIN_CALIB_IDENTIFIABILITY_H_
#define SOILBIN_CALIB_IDENTIFIABILITY_H_

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "soilbin/calib/problem.h"
#include "soilbin/core/status.h"
#include "soilbin/stats/response_surface.h"

namespace soilbin::calib {

// A cheap model in coded free units: x (k) -> responses (m targets).
using CodedModel = std::function<std::vector<double>(const Eigen::VectorXd& coded)>;

struct IdentifiabilityOptions {
  double step = 0.02;  // Central-difference step (coded).
  double identifiable_ratio = 0.5;
  double max_accepted_fraction = 0.5;  // Of the range, for the 5–95 % span of the kept samples.
  double acceptance_sigma = 2.0;
  int samples = 200000;
  std::uint64_t seed = 7;
  // Per target: sd of the model response at fixed parameters (empty or 0: a noiseless model).
  std::vector<double> model_noise;

  bool IsValid(std::string* error) const;
};

struct ParameterVerdict {
  std::string name;
  double value = 0.0;                 // Natural units at x*.
  double posterior_ratio = 1.0;       // √C_jj.
  double sd_natural = 0.0;            // √C_jj · half range.
  bool locally_identifiable = false;  // √C_jj < identifiable_ratio.
  bool identifiable = false;          // Locally, and the kept span within max_accepted_fraction.
  // Acceptance set (natural units); NaN when no sample was accepted.
  double accepted_min = 0.0, accepted_max = 0.0, accepted_q05 = 0.0, accepted_q95 = 0.0;
  double accepted_fraction_of_range = 0.0;  // (q95 − q05) / (high − low).
};

struct IdentifiabilitySummary {
  std::vector<std::string> parameters;  // Free parameter names.
  std::vector<std::string> targets;
  std::vector<double> target_scale;        // s_i' (with the model noise), per target.
  Eigen::MatrixXd scaled_sensitivity;      // S, m × k.
  Eigen::MatrixXd normalised_sensitivity;  // J, m × k.
  Eigen::MatrixXd correlation;             // k × k.
  Eigen::VectorXd singular_values;         // k (zero-padded beyond m).
  Eigen::MatrixXd directions;              // V, k × k, columns match singular_values.
  std::vector<int> free_directions;        // Indices q with σ_q < 1.
  std::vector<ParameterVerdict> verdicts;
  int samples = 0;
  int accepted = 0;
  std::vector<std::vector<double>> accepted_points;  // Natural free values, at most 2000 kept.

  // "0.71·static_friction − 0.70·rolling_friction" for direction q (terms below 0.1 omitted).
  std::string DirectionText(int q) const;
  std::vector<std::string> IdentifiableNames() const;
  std::vector<std::string> FreeNames() const;
};

// Least-squares planes through the model runs, per target (see "Noisy models" above).
struct RunRegression {
  Eigen::VectorXd intercept;    // a_i, m.
  Eigen::MatrixXd slope;        // b_ij, m × k: response change per coded unit (half range).
  Eigen::MatrixXd slope_se;     // Standard errors of b_ij.
  Eigen::VectorXd residual_sd;  // σ_i, m.
  int dof = 0;                  // n − k − 1.
  std::vector<double> Predict(const Eigen::VectorXd& coded) const;
};
// `x`: n × k coded points, `y`: n × m responses; needs n ≥ k + 3 (two residual degrees of
// freedom) and affinely independent points.
Result<RunRegression> RegressRuns(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y);

// Where the sensitivities (and the cheap model of the equally-good set) come from.
enum class SensitivitySource {
  kAuto,        // kQuadratic when surfaces are available, else kRegression (noisy) / kSurrogate.
  kRegression,  // Planes through the runs, their residual sd in the target scales (RegressRuns).
  kSurrogate,   // The RBF interpolant of the runs (smooth, noiseless models).
  kQuadratic,   // The CCD's quadratic response surfaces, their residual sd in the scales.
};
const char* ToString(SensitivitySource s);  // "auto", "regression", "surrogate", "quadratic"
Result<SensitivitySource> SensitivitySourceFromString(std::string_view s);
// kAuto's choice: kQuadratic when fitted surfaces are available, else kRegression for a noisy
// model and kSurrogate for a smooth one. An explicit source is returned unchanged.
SensitivitySource ResolveSensitivitySource(SensitivitySource requested, bool have_surfaces,
                                           bool noisy_model);

// The fitted response surfaces (one per target, target order, all over the same k free
// parameters in the problem's coding) as identify's cheap model ("Curved responses" above).
struct SurfaceSensitivity {
  std::vector<stats::ResponseSurface> surfaces;
  Eigen::VectorXd residual_sd;  // σ_i: each surface's residual standard error (m).
  std::vector<double> Predict(const Eigen::VectorXd& coded) const;
  // ∂ŷ_i/∂x_j at a coded point, analytic (m × k): the surfaces' local slopes.
  Eigen::MatrixXd Gradient(const Eigen::VectorXd& coded) const;
};
// Fails when `surfaces` is empty, their factor counts differ from `num_free`, or a surface has
// no residual degree of freedom (σ undefined: a saturated fit).
Result<SurfaceSensitivity> MakeSurfaceSensitivity(std::vector<stats::ResponseSurface> surfaces,
                                                  int num_free);

// `solution_full`: the full natural parameter vector of the solution.
Result<IdentifiabilitySummary> AnalyseIdentifiability(const CalibrationProblem& problem,
                                                      const CodedModel& model,
                                                      const std::vector<double>& solution_full,
                                                      const IdentifiabilityOptions& options = {});

}  // namespace soilbin::calib

#endif  // SOILBIN_CALIB_IDENTIFIABILITY_H_
