#include "soilbin/stats/response_surface.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>

namespace soilbin::stats {

namespace {

double FUpperTail(double f, double df1, double df2) {
  if (std::isnan(f)) return f;
  if (std::isinf(f)) return 0.0;
  if (f <= 0.0) return 1.0;
  const boost::math::fisher_f dist(df1, df2);
  return boost::math::cdf(boost::math::complement(dist, f));
}

double TTwoSided(double t, double df) {
  if (std::isnan(t)) return t;
  if (std::isinf(t)) return 0.0;
  const boost::math::students_t dist(df);
  return 2.0 * boost::math::cdf(boost::math::complement(dist, std::abs(t)));
}

Eigen::MatrixXd ModelMatrix(const std::vector<ModelTerm>& terms, const Eigen::MatrixXd& coded) {
  const int n = static_cast<int>(coded.rows());
  const int k = static_cast<int>(coded.cols());
  Eigen::MatrixXd X(n, terms.size());
  std::vector<double> x(k);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < k; ++j) x[j] = coded(i, j);
    for (std::size_t t = 0; t < terms.size(); ++t) X(i, t) = EvaluateTerm(terms[t], x.data());
  }
  return X;
}

// Names every term whose column is (numerically) a combination of the columns before it.
Status CheckAliasing(const Eigen::MatrixXd& X, const std::vector<std::string>& names, double tol) {
  const int n = static_cast<int>(X.rows());
  const int p = static_cast<int>(X.cols());
  if (n < p + 1)
    return FailedPreconditionError(fmt::format(
        "{} runs cannot support a model with {} terms: at least {} runs are needed (one more "
        "than the terms, for an error estimate)",
        n, p, p + 1));
  std::vector<int> kept;
  std::vector<std::string> problems;
  for (int j = 0; j < p; ++j) {
    const Eigen::VectorXd col = X.col(j);
    const double norm = col.norm();
    if (norm == 0.0) {
      problems.push_back(fmt::format("{} is zero at every run", names[j]));
      continue;
    }
    if (!kept.empty()) {
      Eigen::MatrixXd K(n, kept.size());
      for (std::size_t c = 0; c < kept.size(); ++c) K.col(c) = X.col(kept[c]);
      const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(K);
      const Eigen::VectorXd coef = qr.solve(col);
      const double res = (col - K * coef).norm();
      if (res <= tol * norm) {
        std::string combo;
        for (std::size_t c = 0; c < kept.size(); ++c) {
          if (std::abs(coef(c)) < 1e-8) continue;
          if (!combo.empty())
            combo += coef(c) < 0 ? " - " : " + ";
          else if (coef(c) < 0)
            combo += "-";
          combo += fmt::format("{:.6g}·{}", std::abs(coef(c)), names[kept[c]]);
        }
        std::string with;
        for (std::size_t c = 0; c < kept.size(); ++c)
          if (std::abs(coef(c)) >= 1e-8) with += (with.empty() ? "" : ", ") + names[kept[c]];
        problems.push_back(
            fmt::format("{} is aliased with {} ({} = {})", names[j], with, names[j], combo));
        continue;
      }
    }
    kept.push_back(j);
  }
  if (problems.empty()) return Status::Ok();
  std::string msg = "the design cannot support the model: ";
  for (std::size_t i = 0; i < problems.size(); ++i) msg += (i ? "; " : "") + problems[i];
  return FailedPreconditionError(msg + "; remove these terms or add runs that separate them");
}

Result<Eigen::MatrixXd> ToCodedMatrix(const std::vector<Factor>& factors,
                                      const Eigen::MatrixXd& natural) {
  SOILBIN_RETURN_IF_ERROR(ValidateFactors(factors));
  if (natural.cols() != static_cast<Eigen::Index>(factors.size()))
    return InvalidArgumentError(fmt::format("the run matrix has {} columns for {} factors",
                                            natural.cols(), factors.size()));
  Eigen::MatrixXd coded(natural.rows(), natural.cols());
  for (Eigen::Index i = 0; i < natural.rows(); ++i)
    for (Eigen::Index j = 0; j < natural.cols(); ++j) {
      if (!std::isfinite(natural(i, j)))
        return DataError(
            fmt::format("run {}: factor '{}' is not a finite number", i + 1, factors[j].name));
      coded(i, j) = factors[j].ToCoded(natural(i, j));
    }
  return coded;
}

std::vector<ModelTerm> ChosenTerms(const FitOptions& options, int k) {
  return options.terms.empty() ? ModelTerms(k, options.order) : options.terms;
}

std::vector<std::string> Names(const std::vector<ModelTerm>& terms) {
  std::vector<std::string> names;
  for (const ModelTerm& t : terms) names.push_back(TermName(t));
  return names;
}

Result<ResponseSurface> FitOnce(const std::vector<Factor>& factors, const Eigen::MatrixXd& coded,
                                const Eigen::VectorXd& y, const std::vector<ModelTerm>& terms,
                                const FitOptions& options) {
  const int n = static_cast<int>(coded.rows());
  const int k = static_cast<int>(coded.cols());
  const int p = static_cast<int>(terms.size());
  const Eigen::MatrixXd X = ModelMatrix(terms, coded);
  const std::vector<std::string> names = Names(terms);
  SOILBIN_RETURN_IF_ERROR(CheckAliasing(X, names, options.alias_tolerance));

  ResponseSurface s;
  s.factors = factors;
  s.terms = terms;
  s.term_names = names;
  s.num_runs = n;
  s.num_terms = p;

  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(X);
  const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(n, p);
  const Eigen::MatrixXd R = qr.matrixQR().topLeftCorner(p, p).triangularView<Eigen::Upper>();
  const Eigen::VectorXd effects = Q.transpose() * y;
  s.coefficients = R.triangularView<Eigen::Upper>().solve(effects);
  s.fitted = X * s.coefficients;
  s.residuals = y - s.fitted;
  s.leverage = Q.rowwise().squaredNorm();
  const Eigen::MatrixXd Rinv =
      R.triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(p, p));
  const Eigen::MatrixXd xtx_inv = Rinv * Rinv.transpose();

  const int nu = n - p;
  const double sse = s.residuals.squaredNorm();
  const double sigma2 = sse / nu;
  s.sigma = std::sqrt(sigma2);
  s.covariance = sigma2 * xtx_inv;
  s.mean = y.mean();
  const double sst = (y.array() - s.mean).square().sum();
  s.cv_pct = 100.0 * s.sigma / std::abs(s.mean);

  const bool has_intercept = !terms.empty() && terms[0].is_intercept();
  const int model_df = has_intercept ? p - 1 : p;
  const double ss_model = has_intercept ? sst - sse : y.squaredNorm() - sse;
  s.residual = {"Residual", nu, sse, sigma2, std::nullopt, std::nullopt};
  s.model = {"Model", model_df, ss_model, model_df > 0 ? ss_model / model_df : 0.0, {}, {}};
  if (model_df > 0) {
    s.model.f_value = s.model.mean_sq / sigma2;
    s.model.p_value = FUpperTail(*s.model.f_value, model_df, nu);
  }
  s.total = {"Total (corrected)", n - 1, sst, sst / (n - 1), std::nullopt, std::nullopt};
  s.r_squared = sst > 0 ? ss_model / sst : std::numeric_limits<double>::quiet_NaN();
  s.adj_r_squared = 1.0 - (sse / nu) / (sst / (n - 1));

  bool press_ok = true;
  double press = 0.0;
  for (int i = 0; i < n; ++i) {
    const double one_minus_h = 1.0 - s.leverage(i);
    if (one_minus_h < 1e-10) {
      press_ok = false;
      break;
    }
    press += std::pow(s.residuals(i) / one_minus_h, 2);
  }
  if (press_ok) {
    s.press = press;
    if (sst > 0) s.pred_r_squared = 1.0 - press / sst;
  }
  s.adequate_precision = (s.fitted.maxCoeff() - s.fitted.minCoeff()) / std::sqrt(p * sigma2 / n);

  for (int j = 0; j < p; ++j) {
    CoefficientRow row;
    row.term = names[j];
    row.estimate = s.coefficients(j);
    row.std_error = std::sqrt(s.covariance(j, j));
    row.t_value = row.estimate / row.std_error;
    row.p_value = TTwoSided(row.t_value, nu);
    s.coefficient_table.push_back(row);
  }

  // Sequential SS: the squared effects Q'y of each column after those before it.
  for (int j = has_intercept ? 1 : 0; j < p; ++j) {
    AnovaRow row{names[j], 1, effects(j) * effects(j), effects(j) * effects(j), {}, {}};
    row.f_value = row.sum_sq / sigma2;
    row.p_value = FUpperTail(*row.f_value, 1, nu);
    s.anova_sequential.push_back(row);
  }
  s.anova_sequential.push_back(s.residual);

  // Partial SS (type III): b_j² / [(XᵀX)⁻¹]_jj.
  s.anova_partial.push_back(s.model);
  for (int j = has_intercept ? 1 : 0; j < p; ++j) {
    const double ss = s.coefficients(j) * s.coefficients(j) / xtx_inv(j, j);
    AnovaRow row{names[j], 1, ss, ss, {}, {}};
    row.f_value = ss / sigma2;
    row.p_value = FUpperTail(*row.f_value, 1, nu);
    s.anova_partial.push_back(row);
  }
  s.anova_partial.push_back(s.residual);

  // Pure error from replicated settings.
  std::vector<int> group(n, -1);
  int g = 0;
  for (int i = 0; i < n; ++i) {
    if (group[i] >= 0) continue;
    group[i] = g;
    for (int j = i + 1; j < n; ++j)
      if (group[j] < 0 &&
          (coded.row(i) - coded.row(j)).cwiseAbs().maxCoeff() <= options.replicate_tolerance)
        group[j] = g;
    ++g;
  }
  s.num_distinct_points = g;
  if (g < n) {
    std::vector<double> sum(g, 0.0);
    std::vector<int> count(g, 0);
    for (int i = 0; i < n; ++i) {
      sum[group[i]] += y(i);
      ++count[group[i]];
    }
    double ss_pe = 0.0;
    for (int i = 0; i < n; ++i) ss_pe += std::pow(y(i) - sum[group[i]] / count[group[i]], 2);
    const int df_pe = n - g;
    const int df_lof = g - p;
    s.pure_error = AnovaRow{"Pure error", df_pe, ss_pe, ss_pe / df_pe, {}, {}};
    if (df_lof > 0) {
      const double ss_lof = std::max(0.0, sse - ss_pe);
      AnovaRow lof{"Lack of fit", df_lof, ss_lof, ss_lof / df_lof, {}, {}};
      if (ss_pe > 0) {
        lof.f_value = lof.mean_sq / s.pure_error->mean_sq;
        lof.p_value = FUpperTail(*lof.f_value, df_lof, df_pe);
      }
      s.lack_of_fit = lof;
      s.anova_partial.push_back(lof);
    }
    s.anova_partial.push_back(*s.pure_error);
  }
  s.anova_partial.push_back(s.total);

  // Second-order part for the stationary point.
  bool second_order = false;
  for (const ModelTerm& t : terms) second_order |= t.degree() == 2;
  if (second_order && has_intercept) {
    Eigen::VectorXd b = Eigen::VectorXd::Zero(k);
    Eigen::MatrixXd B = Eigen::MatrixXd::Zero(k, k);
    bool higher = false;
    for (int j = 1; j < p; ++j) {
      const ModelTerm& t = terms[j];
      std::vector<int> idx;
      for (int f = 0; f < k; ++f)
        for (int e = 0; e < t.powers[f]; ++e) idx.push_back(f);
      if (idx.size() == 1) {
        b(idx[0]) += s.coefficients(j);
      } else if (idx.size() == 2) {
        if (idx[0] == idx[1]) {
          B(idx[0], idx[0]) += s.coefficients(j);
        } else {
          B(idx[0], idx[1]) += 0.5 * s.coefficients(j);
          B(idx[1], idx[0]) += 0.5 * s.coefficients(j);
        }
      } else {
        higher = true;
      }
    }
    if (!higher) {
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(B);
      StationaryPoint sp;
      sp.eigenvalues = eig.eigenvalues();
      sp.eigenvectors = eig.eigenvectors();
      const double lam_max = sp.eigenvalues.cwiseAbs().maxCoeff();
      const double lam_min = sp.eigenvalues.cwiseAbs().minCoeff();
      if (lam_max == 0.0 || lam_min < 1e-8 * lam_max) {
        sp.nature = StationaryNature::kRidge;
      } else {
        const Eigen::VectorXd xs = -0.5 * B.ldlt().solve(b);
        sp.coded.assign(xs.data(), xs.data() + k);
        for (int f = 0; f < k; ++f) sp.natural.push_back(factors[f].ToNatural(xs(f)));
        sp.predicted = s.coefficients(0) + 0.5 * xs.dot(b);
        sp.inside_region = xs.cwiseAbs().maxCoeff() <= 1.0 + 1e-12;
        if (sp.eigenvalues.maxCoeff() < 0)
          sp.nature = StationaryNature::kMaximum;
        else if (sp.eigenvalues.minCoeff() > 0)
          sp.nature = StationaryNature::kMinimum;
        else
          sp.nature = StationaryNature::kSaddle;
      }
      s.stationary = sp;
    }
  }
  return s;
}

}  // namespace

const char* ToString(ModelOrder order) {
  switch (order) {
    case ModelOrder::kLinear:
      return "linear";
    case ModelOrder::kInteraction:
      return "2fi";
    case ModelOrder::kQuadratic:
      return "quadratic";
  }
  return "unknown";
}

Result<ModelOrder> ModelOrderFromString(std::string_view s) {
  for (ModelOrder o : {ModelOrder::kLinear, ModelOrder::kInteraction, ModelOrder::kQuadratic})
    if (s == ToString(o)) return o;
  return InvalidArgumentError(
      fmt::format("unknown model '{}', expected linear, 2fi or quadratic", s));
}

const char* ToString(StationaryNature n) {
  switch (n) {
    case StationaryNature::kMaximum:
      return "maximum";
    case StationaryNature::kMinimum:
      return "minimum";
    case StationaryNature::kSaddle:
      return "saddle";
    case StationaryNature::kRidge:
      return "ridge";
  }
  return "unknown";
}

int ModelTerm::degree() const {
  int d = 0;
  for (int p : powers) d += p;
  return d;
}

bool ModelTerm::IsContainedIn(const ModelTerm& other) const {
  if (powers.size() != other.powers.size()) return false;
  for (std::size_t j = 0; j < powers.size(); ++j)
    if (powers[j] > other.powers[j]) return false;
  return true;
}

std::string TermName(const ModelTerm& term, const std::vector<std::string>* names) {
  if (term.is_intercept()) return "intercept";
  std::string s;
  for (std::size_t j = 0; j < term.powers.size(); ++j) {
    if (term.powers[j] == 0) continue;
    const std::string f = names ? (*names)[j] : FactorLetter(static_cast<int>(j));
    if (names && !s.empty()) s += "*";
    s += f;
    if (term.powers[j] > 1) s += fmt::format("^{}", term.powers[j]);
  }
  return s;
}

std::vector<ModelTerm> ModelTerms(int k, ModelOrder order) {
  std::vector<ModelTerm> terms;
  terms.push_back({std::vector<int>(k, 0)});
  for (int j = 0; j < k; ++j) {
    ModelTerm t{std::vector<int>(k, 0)};
    t.powers[j] = 1;
    terms.push_back(t);
  }
  if (order == ModelOrder::kLinear) return terms;
  for (int i = 0; i < k; ++i)
    for (int j = i + 1; j < k; ++j) {
      ModelTerm t{std::vector<int>(k, 0)};
      t.powers[i] = t.powers[j] = 1;
      terms.push_back(t);
    }
  if (order == ModelOrder::kInteraction) return terms;
  for (int j = 0; j < k; ++j) {
    ModelTerm t{std::vector<int>(k, 0)};
    t.powers[j] = 2;
    terms.push_back(t);
  }
  return terms;
}

double EvaluateTerm(const ModelTerm& term, const double* x) {
  double v = 1.0;
  for (std::size_t j = 0; j < term.powers.size(); ++j)
    for (int e = 0; e < term.powers[j]; ++e) v *= x[j];
  return v;
}

bool FitOptions::IsValid(std::string* error) const {
  auto fail = [&](std::string m) {
    if (error) *error = std::move(m);
    return false;
  };
  if (!(alpha_to_remove > 0.0 && alpha_to_remove < 1.0))
    return fail(fmt::format("alpha_to_remove must lie in (0, 1), got {}", alpha_to_remove));
  if (!(alias_tolerance > 0.0 && alias_tolerance < 1.0))
    return fail("alias_tolerance must lie in (0, 1)");
  if (!(replicate_tolerance >= 0.0)) return fail("replicate_tolerance must be ≥ 0");
  if (!terms.empty()) {
    for (std::size_t i = 0; i < terms.size(); ++i) {
      if (terms[i].powers.size() != terms[0].powers.size())
        return fail("every model term needs one exponent per factor");
      for (int p : terms[i].powers)
        if (p < 0) return fail("term exponents must be ≥ 0");
      for (std::size_t j = 0; j < i; ++j)
        if (terms[j] == terms[i])
          return fail(fmt::format("term {} appears twice", TermName(terms[i])));
    }
  }
  return true;
}

double ResponseSurface::PredictCoded(const std::vector<double>& coded) const {
  SOILBIN_CHECK_EQ(coded.size(), factors.size());
  double v = 0.0;
  for (std::size_t t = 0; t < terms.size(); ++t)
    v += coefficients(t) * EvaluateTerm(terms[t], coded.data());
  return v;
}

double ResponseSurface::PredictNatural(const std::vector<double>& natural) const {
  SOILBIN_CHECK_EQ(natural.size(), factors.size());
  std::vector<double> coded(natural.size());
  for (std::size_t j = 0; j < natural.size(); ++j) coded[j] = factors[j].ToCoded(natural[j]);
  return PredictCoded(coded);
}

double ResponseSurface::PredictionStdError(const std::vector<double>& coded) const {
  SOILBIN_CHECK_EQ(coded.size(), factors.size());
  Eigen::VectorXd x(terms.size());
  for (std::size_t t = 0; t < terms.size(); ++t) x(t) = EvaluateTerm(terms[t], coded.data());
  return std::sqrt(x.dot(covariance * x));
}

std::string ResponseSurface::EquationCoded(int digits) const {
  std::string s = response + " =";
  for (std::size_t t = 0; t < terms.size(); ++t) {
    const double c = coefficients(t);
    if (t == 0 && terms[t].is_intercept()) {
      s += fmt::format(" {:.{}g}", c, digits);
      continue;
    }
    s += fmt::format(" {} {:.{}g}·{}", c < 0 ? "−" : "+", std::abs(c), digits, term_names[t]);
  }
  return s;
}

Result<SurfaceGrid> EvaluateSurfaceGrid(const ResponseSurface& fit, int factor_x, int factor_y,
                                        int nx, int ny, const std::vector<double>& fixed_natural) {
  SOILBIN_ASSIGN_OR_RETURN(FactorGrid layout,
                           MakeFactorGrid(fit.factors, factor_x, factor_y, nx, ny, fixed_natural));
  SurfaceGrid g;
  g.factor_x = factor_x;
  g.factor_y = factor_y;
  g.x = std::move(layout.x);
  g.y = std::move(layout.y);
  for (const std::vector<double>& coded : layout.coded) {
    g.predicted.push_back(fit.PredictCoded(coded));
    g.std_error.push_back(fit.PredictionStdError(coded));
  }
  return g;
}

Status CheckModelSupported(const std::vector<Factor>& factors, const Eigen::MatrixXd& natural,
                           const FitOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError(error);
  SOILBIN_ASSIGN_OR_RETURN(const Eigen::MatrixXd coded, ToCodedMatrix(factors, natural));
  const std::vector<ModelTerm> terms = ChosenTerms(options, static_cast<int>(factors.size()));
  return CheckAliasing(ModelMatrix(terms, coded), Names(terms), options.alias_tolerance);
}

Result<ResponseSurface> FitResponseSurface(const std::vector<Factor>& factors,
                                           const Eigen::MatrixXd& natural,
                                           const Eigen::VectorXd& response,
                                           const FitOptions& options, std::string response_name) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError(error);
  SOILBIN_ASSIGN_OR_RETURN(const Eigen::MatrixXd coded, ToCodedMatrix(factors, natural));
  if (response.size() != coded.rows())
    return InvalidArgumentError(
        fmt::format("{} responses for {} runs", response.size(), coded.rows()));
  for (Eigen::Index i = 0; i < response.size(); ++i)
    if (!std::isfinite(response(i)))
      return DataError(
          fmt::format("run {}: response '{}' is not a finite number", i + 1, response_name));
  const int k = static_cast<int>(factors.size());
  std::vector<ModelTerm> terms = ChosenTerms(options, k);
  for (const ModelTerm& t : terms)
    if (static_cast<int>(t.powers.size()) != k)
      return InvalidArgumentError(
          fmt::format("model terms have {} exponents for {} factors", t.powers.size(), k));

  std::vector<std::string> removed;
  while (true) {
    SOILBIN_ASSIGN_OR_RETURN(ResponseSurface fit,
                             FitOnce(factors, coded, response, terms, options));
    fit.response = response_name;
    fit.removed_terms = removed;
    if (!options.backward_elimination) return fit;
    // The removable term with the largest p-value.
    int worst = -1;
    double worst_p = options.alpha_to_remove;
    for (std::size_t j = 0; j < terms.size(); ++j) {
      if (terms[j].is_intercept()) continue;
      bool needed = false;
      if (options.hierarchical)
        for (std::size_t o = 0; o < terms.size(); ++o)
          if (o != j && terms[j].IsContainedIn(terms[o])) needed = true;
      if (needed) continue;
      const double pj = fit.coefficient_table[j].p_value;
      if (pj > worst_p) {
        worst_p = pj;
        worst = static_cast<int>(j);
      }
    }
    if (worst < 0) return fit;
    removed.push_back(fit.term_names[worst]);
    terms.erase(terms.begin() + worst);
  }
}

}  // namespace soilbin::stats
