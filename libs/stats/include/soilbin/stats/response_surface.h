// Response surfaces: least-squares polynomial models in coded factor units, with the analysis of
// variance that Design-Expert reports and R's lm/anova/drop1 reproduce.
//
// Model. With k factors in coded units x_1..x_k (design.h), a model is a list of terms, each a
// monomial Π x_j^{p_j}:
//   linear      y = b0 + Σ b_j x_j
//   2fi         linear + Σ_{i<j} b_ij x_i x_j
//   quadratic   2fi + Σ b_jj x_j²
// in this order (intercept, main effects in factor order, interactions (1,2), (1,3), …, squares).
// Terms are named with factor letters: "A", "AB", "A^2" (FactorLetter in design.h).
//
// Fit. b = argmin ‖y − Xb‖² by Householder QR of the n × p model matrix X (no normal equations).
//   residual df  ν = n − p,    σ² = SSE / ν,    SE(b_j) = σ √[(XᵀX)⁻¹]_jj,
//   t_j = b_j / SE(b_j),       p_j = 2 P(T_ν > |t_j|)                         (R's summary.lm)
//   SS_total = Σ (y − ȳ)²,     SS_model = SS_total − SSE,    F = (SS_model/(p−1)) / σ²
//   R² = SS_model / SS_total,  R²_adj = 1 − (SSE/ν) / (SS_total/(n−1))
//   PRESS = Σ (e_i / (1 − h_ii))²,  R²_pred = 1 − PRESS / SS_total  (h_ii: leverage, diag of hat)
// ANOVA, two ways:
//   sequential (type I): each term's SS given the terms before it, as R's anova(lm) reports;
//   partial (type III): each term's SS given all others, SS_j = b_j² / [(XᵀX)⁻¹]_jj, F = t_j², as
//     Design-Expert reports and R's drop1(fit, test = "F") gives.
// Lack of fit: runs at identical factor settings are replicates; pure error SS_pe = Σ within-group
// squared deviations with n − g df (g distinct settings); SS_lof = SSE − SS_pe with g − p df;
// F_lof = (SS_lof/(g−p)) / (SS_pe/(n−g)). Reported only when both df are positive.
// F and t tail probabilities come from Boost.Math (fisher_f, students_t complements).
//
// Refusals (FailedPrecondition, never a silent pseudo-inverse): fewer runs than terms + 1 (no
// residual df), a non-finite response, and aliased terms. A term is aliased when its column of X
// is a linear combination of the columns before it; the message names the term and the
// combination, e.g. "A^2 is aliased with intercept (A^2 = 1·intercept)": a two-level design cannot
// estimate curvature, and in a resolution III fraction "AB = -1·C".
//
// Backward elimination (optional): repeatedly drop the term with the largest partial p-value
// above alpha_to_remove; with `hierarchical` a term stays while a higher-order term containing it
// remains (A stays while AB or A^2 does). The intercept is never dropped.
//
// Stationary point and canonical analysis (models with a second-order term): writing
// y = b0 + xᵀb + xᵀBx with B_jj = b_jj and B_ij = B_ji = b_ij / 2, the stationary point is
// x_s = −½ B⁻¹ b with ŷ_s = b0 + ½ x_sᵀ b; the eigenvalues λ of B classify it (all < 0: maximum,
// all > 0: minimum, mixed: saddle; a near-zero λ, |λ| < 1e-8 max|λ|, is a ridge with no unique
// point). Reported in coded and natural units, with whether it lies inside the coded cube.
#ifndef SOILBIN_STATS_RESPONSE_SURFACE_H_
#define SOILBIN_STATS_RESPONSE_SURFACE_H_

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/stats/design.h"

namespace soilbin::stats {

enum class ModelOrder { kLinear, kInteraction, kQuadratic };
const char* ToString(ModelOrder order);  // "linear", "2fi", "quadratic"
Result<ModelOrder> ModelOrderFromString(std::string_view s);

// One monomial term: the exponent of each factor (all zero for the intercept).
struct ModelTerm {
  std::vector<int> powers;
  int degree() const;
  bool is_intercept() const { return degree() == 0; }
  // True when every factor's exponent here is ≤ its exponent in `other` (A is contained in AB).
  bool IsContainedIn(const ModelTerm& other) const;
  bool operator==(const ModelTerm& o) const { return powers == o.powers; }
};
// "intercept", "A", "AB", "A^2" (letters), or with `names` "speed*depth", "speed^2".
std::string TermName(const ModelTerm& term, const std::vector<std::string>* names = nullptr);
std::vector<ModelTerm> ModelTerms(int num_factors, ModelOrder order);
// Value of the term at coded point x.
double EvaluateTerm(const ModelTerm& term, const double* x);

struct FitOptions {
  ModelOrder order = ModelOrder::kQuadratic;
  std::vector<ModelTerm> terms;  // If non-empty, this model instead of `order` (intercept first).
  bool backward_elimination = false;
  double alpha_to_remove = 0.10;
  bool hierarchical = true;
  // Relative residual norm below which a column counts as a combination of the earlier ones.
  double alias_tolerance = 1e-9;
  // Coded distance within which two runs count as replicates (for pure error).
  double replicate_tolerance = 1e-9;

  bool IsValid(std::string* error) const;
};

struct CoefficientRow {
  std::string term;
  double estimate = 0.0;  // In coded units.
  double std_error = 0.0;
  double t_value = 0.0;
  double p_value = 0.0;
};

struct AnovaRow {
  std::string source;
  int df = 0;
  double sum_sq = 0.0;
  double mean_sq = 0.0;
  std::optional<double> f_value;
  std::optional<double> p_value;
};

enum class StationaryNature { kMaximum, kMinimum, kSaddle, kRidge };
const char* ToString(StationaryNature n);  // "maximum", "minimum", "saddle", "ridge"

struct StationaryPoint {
  StationaryNature nature = StationaryNature::kSaddle;
  std::vector<double> coded;    // Empty for a ridge.
  std::vector<double> natural;  // Empty for a ridge.
  double predicted = 0.0;
  bool inside_region = false;    // Every |x_j| ≤ 1.
  Eigen::VectorXd eigenvalues;   // Ascending.
  Eigen::MatrixXd eigenvectors;  // Columns, coded units.
};

// The fitted model and its analysis (the Summary of FitResponseSurface).
struct ResponseSurface {
  std::string response;
  std::vector<Factor> factors;
  std::vector<ModelTerm> terms;
  std::vector<std::string> term_names;
  Eigen::VectorXd coefficients;  // Coded units, same order as terms.
  Eigen::MatrixXd covariance;    // σ² (XᵀX)⁻¹.

  std::vector<CoefficientRow> coefficient_table;
  std::vector<AnovaRow> anova_sequential;  // Terms in model order, then "Residual".
  std::vector<AnovaRow> anova_partial;     // "Model", each term, "Residual", lack of fit, total.
  AnovaRow model;
  AnovaRow residual;
  std::optional<AnovaRow> lack_of_fit;
  std::optional<AnovaRow> pure_error;
  AnovaRow total;  // Corrected total.

  int num_runs = 0;
  int num_terms = 0;
  int num_distinct_points = 0;
  double mean = 0.0;
  double sigma = 0.0;  // Residual standard error.
  double cv_pct = 0.0;
  double r_squared = 0.0;
  double adj_r_squared = 0.0;
  std::optional<double> press;           // Absent when some leverage is 1.
  std::optional<double> pred_r_squared;  // From PRESS.
  double adequate_precision = 0.0;       // (max ŷ − min ŷ) / √(p σ² / n), Design-Expert's.

  Eigen::VectorXd fitted;
  Eigen::VectorXd residuals;
  Eigen::VectorXd leverage;

  std::vector<std::string> removed_terms;  // By backward elimination, in removal order.
  std::optional<StationaryPoint> stationary;

  // Prediction at a point in coded or natural units (size = number of factors).
  double PredictCoded(const std::vector<double>& coded) const;
  double PredictNatural(const std::vector<double>& natural) const;
  // Standard error of the fitted mean at a coded point: √(xᵀ Cov x).
  double PredictionStdError(const std::vector<double>& coded) const;
  // "y = 105.3 + 2.1·A − …" in coded units.
  std::string EquationCoded(int digits = 6) const;
};

// Fits `response` (n values) measured at `natural` (n × k, natural units of `factors`).
Result<ResponseSurface> FitResponseSurface(const std::vector<Factor>& factors,
                                           const Eigen::MatrixXd& natural,
                                           const Eigen::VectorXd& response,
                                           const FitOptions& options = {},
                                           std::string response_name = "y");

// ŷ and its standard error on a regular nx × ny grid over factors fx (columns) and fy (rows) in
// natural units spanning each range, the other factors held at `fixed_natural` (size k; entries
// fx, fy ignored): the data of a response-surface plot (the article's Figure 5).
struct SurfaceGrid {
  int factor_x = 0;
  int factor_y = 1;
  std::vector<double> x;          // nx natural values.
  std::vector<double> y;          // ny natural values.
  std::vector<double> predicted;  // Row-major: [iy * nx + ix].
  std::vector<double> std_error;  // Of the fitted mean, same layout.
};
Result<SurfaceGrid> EvaluateSurfaceGrid(const ResponseSurface& fit, int factor_x, int factor_y,
                                        int nx, int ny, const std::vector<double>& fixed_natural);

// Checks, without fitting, whether the runs at `natural` support the model; the error names the
// aliased terms. Useful before spending DEM time on a design.
Status CheckModelSupported(const std::vector<Factor>& factors, const Eigen::MatrixXd& natural,
                           const FitOptions& options = {});

}  // namespace soilbin::stats

#endif  // SOILBIN_STATS_RESPONSE_SURFACE_H_
