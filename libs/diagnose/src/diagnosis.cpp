#include "soilbin/diagnose/diagnosis.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>

#include "soilbin/core/strings.h"
#include "soilbin/stats/metrics.h"

namespace soilbin::diagnose {
namespace {

constexpr double kLogHalf = -0.6931471805599453;

// The fit of one fingerprint to the residual over the cells where mask is true. v: the
// fingerprint noise v_i (diagnosis.h); unit: the strength of the run behind f (1 for a
// fingerprint, θ_run for the secant chord).
struct Fit {
  double F = 0.0, b = 0.0;
  double theta_u = 0.0, theta = 0.0, se = 0.0, dchi2 = 0.0, log_bf = 0.0;
  double ci_low = 0.0, ci_high = 0.0;
  double profile_min = 0.0;  // χ²_k(θ̂) of the misfit profile.
};

bool AllZero(const std::vector<double>& v, const std::vector<char>& mask) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (mask[i] && v[i] != 0.0) return false;
  return true;
}

// ln BF_k0 = ln ∫ exp(−(χ²(θ) − χ²(0))/2)·π(θ) dθ over θ ≥ 0 by Simpson's rule, for the
// non-Gaussian likelihood of noisy fingerprints (the prior as in LogBayesFactor). The range
// covers the prior's mass (8τ, or T) and the likelihood's peak (θ̂ + 12σ), with steps of at
// most σ/8 and τ/100 so that a sharp peak and the prior's bulk are both resolved.
double LogBayesFactorNumeric(const std::function<double(double)>& chi2, double chi2_0,
                             double theta_hat, double sigma, const DiagnosisOptions& o,
                             bool two_sided = false) {
  const bool half_normal = o.prior == ThetaPrior::kHalfNormal;
  const double tau = o.prior_scale;
  double hi = half_normal ? 8.0 * tau : tau;
  if (half_normal && std::isfinite(sigma)) hi = std::max(hi, std::abs(theta_hat) + 12.0 * sigma);
  const double lo = two_sided ? -hi : 0.0;
  // A two-sided prior has half the density of the one-sided one on each side.
  const double log_side = two_sided ? std::log(0.5) : 0.0;
  // Steps resolve the likelihood's peak (σ/8) and the prior's bulk (1 % of its scale).
  double step_max = half_normal ? tau / 100.0 : tau / 2000.0;
  if (std::isfinite(sigma) && sigma > 0.0) step_max = std::min(step_max, sigma / 8.0);
  int n = static_cast<int>(std::ceil((hi - lo) / step_max));
  n = std::clamp(n, 2000, 200000);
  if (n % 2) ++n;
  const double h = (hi - lo) / n;
  std::vector<double> l(n + 1);
  double lmax = -std::numeric_limits<double>::infinity();
  for (int i = 0; i <= n; ++i) {
    const double th = lo + h * i;
    const double log_prior =
        log_side +
        (half_normal ? std::log(2.0 / (tau * std::sqrt(2.0 * M_PI))) - th * th / (2.0 * tau * tau)
                     : -std::log(tau));
    l[i] = -0.5 * (chi2(th) - chi2_0) + log_prior;
    lmax = std::max(lmax, l[i]);
  }
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += w * std::exp(l[i] - lmax);
  }
  return lmax + std::log(sum * h / 3.0);
}

Fit FitOne(const std::vector<double>& f, const std::vector<double>& r,
           const std::vector<char>& mask, const std::vector<double>& v, double unit,
           const DiagnosisOptions& o, bool two_sided = false) {
  const auto clip = [&](double t) { return two_sided ? t : std::max(0.0, t); };
  Fit fit;
  double chi2_0 = 0.0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (!mask[i]) continue;
    fit.F += f[i] * f[i];
    fit.b += f[i] * r[i];
    chi2_0 += r[i] * r[i];
  }
  if (!(fit.F > 0.0)) {  // The effect changes nothing: no evidence either way.
    fit.se = std::numeric_limits<double>::infinity();
    fit.ci_high = std::numeric_limits<double>::infinity();
    return fit;
  }
  const double theta_ls = fit.b / fit.F, se_ls = 1.0 / std::sqrt(fit.F);
  const bool exact = AllZero(v, mask);
  if (exact) {  // Exact fingerprints: the linear least-squares fit, closed form.
    fit.theta_u = theta_ls;
    fit.theta = clip(fit.theta_u);
    fit.se = se_ls;
    fit.dchi2 = fit.F * fit.theta * fit.theta;
    const double half =
        std::sqrt((fit.theta - fit.theta_u) * (fit.theta - fit.theta_u) + o.profile_delta / fit.F);
    fit.ci_low = clip(fit.theta_u - half);
    fit.ci_high = fit.theta_u + half;
    fit.profile_min = chi2_0 - fit.dchi2;
  } else {  // Noisy fingerprints: the moment estimator corrected for the fingerprints' noise.
    // E[f·r] = θ·F_true + Σv/(2u) and E[f·f] = F_true + Σv/u² (u = unit): the noise of f adds to
    // F, and its covariance with r's noise through the shared baseline adds to b.
    double sv = 0.0;
    for (std::size_t i = 0; i < f.size(); ++i)
      if (mask[i]) sv += v[i];
    const double denom = fit.F - sv / (unit * unit);
    if (!(denom > 0.0)) {  // The fingerprint is within its own noise: no strength to estimate.
      fit.theta_u = theta_ls;
      fit.theta = clip(theta_ls);
      fit.se = std::numeric_limits<double>::infinity();
      fit.ci_low = two_sided ? -std::numeric_limits<double>::infinity() : 0.0;
      fit.ci_high = std::numeric_limits<double>::infinity();
    } else {
      fit.theta_u = (fit.b - 0.5 * sv / unit) / denom;
      fit.theta = clip(fit.theta_u);
      // Sandwich SE of the estimating equation Σ f_i e_i(θ) + Σ v_i (θ/u − ½)/u = 0, whose
      // terms have variance f_i² V_i(θ) + c_i² (c_i = Cov(noise of f_i, e_i) = v_i(½ − θ/u)/u,
      // Isserlis' cross term) and whose slope is −denom.
      double meat = 0.0;
      const double uu = fit.theta_u / unit;
      for (std::size_t i = 0; i < f.size(); ++i) {
        if (!mask[i]) continue;
        const double c = 0.5 * v[i] * (1.0 - 2.0 * uu) / unit;
        meat += f[i] * f[i] * std::max(0.0, 1.0 + v[i] * uu * (uu - 1.0)) + c * c;
      }
      fit.se = std::sqrt(meat) / denom;
      const double half = std::sqrt((fit.theta - fit.theta_u) * (fit.theta - fit.theta_u) +
                                    o.profile_delta * fit.se * fit.se);
      fit.ci_low = clip(fit.theta_u - half);
      fit.ci_high = fit.theta_u + half;
    }
    // The misfit the prediction at θ̂ removes, in plain Σ e².
    fit.profile_min = MisfitProfile(r, f, {}, fit.theta, unit, mask);
    fit.dchi2 = chi2_0 - fit.profile_min;
  }
  if (exact)
    fit.log_bf = two_sided ? LogBayesFactorSigned(fit.theta_u, fit.se, o.prior, o.prior_scale)
                           : LogBayesFactor(fit.theta_u, fit.se, o.prior, o.prior_scale);
  else
    fit.log_bf =
        LogBayesFactorNumeric([&](double th) { return Deviance(r, f, v, th, unit, mask, true); },
                              chi2_0, fit.theta, fit.se, o, two_sided);
  return fit;
}

// Posterior over {none, candidates}: none gets ½ of the prior, the K candidates share ½.
void Posteriors(const std::vector<double>& log_bf, double* none, std::vector<double>* post) {
  const double k = static_cast<double>(log_bf.size());
  std::vector<double> lw{kLogHalf};
  for (double l : log_bf) lw.push_back(kLogHalf - std::log(k) + l);
  const double mx = *std::max_element(lw.begin(), lw.end());
  double sum = 0.0;
  for (double& w : lw) sum += (w = std::exp(w - mx));
  *none = lw[0] / sum;
  post->clear();
  for (std::size_t i = 1; i < lw.size(); ++i) post->push_back(lw[i] / sum);
}

// The winning group, or −1 for "none" (ties go to "none": no effect is the default).
int WinningGroup(double none, const std::vector<double>& post,
                 const std::vector<CandidateGroup>& groups, double* group_post) {
  int best = -1;
  double best_p = none;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    double p = 0.0;
    for (int m : groups[g].members) p += post[m];
    if (p > best_p) {
      best_p = p;
      best = static_cast<int>(g);
    }
  }
  if (group_post) *group_post = best_p;
  return best;
}

}  // namespace

const char* ToString(ThetaPrior p) {
  return p == ThetaPrior::kHalfNormal ? "half-normal" : "uniform";
}
Result<ThetaPrior> ThetaPriorFromString(std::string_view s) {
  if (s == "half-normal") return ThetaPrior::kHalfNormal;
  if (s == "uniform") return ThetaPrior::kUniform;
  return InvalidArgumentError(
      fmt::format("unknown prior '{}' (expected 'half-normal' or 'uniform')", s));
}

const char* ToString(Verdict v) {
  switch (v) {
    case Verdict::kRecalibration:
      return "recalibration";
    case Verdict::kShift:
      return "shift";
    case Verdict::kLookAlike:
      return "look-alike";
    case Verdict::kAgrees:
      return "agrees";
    case Verdict::kNoneExplains:
      return "none-explains";
    case Verdict::kEffect:
      return "effect";
    case Verdict::kGroup:
      return "group";
  }
  return "?";
}

bool DiagnosisOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error) *error = m;
    return false;
  };
  if (!(gate_alpha > 0.0 && gate_alpha < 1.0)) return fail("gate alpha must be in (0, 1)");
  if (!(prior_scale > 0.0 && std::isfinite(prior_scale)))
    return fail("the prior scale must be positive");
  if (!(similarity_threshold > 0.0 && similarity_threshold < 1.0))
    return fail("the similarity threshold must be in (0, 1)");
  if (!(confirm_tolerance_rel >= 0.0 && confirm_tolerance_abs >= 0.0))
    return fail("confirmation tolerances must be ≥ 0");
  if (!(profile_delta > 0.0)) return fail("the profile Δχ² must be positive");
  if (!(fingerprint_correlation >= 0.0 && fingerprint_correlation <= 1.0))
    return fail("the fingerprint correlation ρ must be in [0, 1]");
  if (!(detect_power > 0.0 && detect_power < 1.0)) return fail("the power must be in (0, 1)");
  if (max_steps < 1) return fail("max steps must be ≥ 1");
  if (!(resolution_ratio > 0.0)) return fail("the resolution ratio must be positive");
  return uncertainty.IsValid(error);
}

double LogNormalCdf(double x) {
  if (x > -20.0) return std::log(0.5 * std::erfc(-x / std::sqrt(2.0)));
  // Asymptotic series of the Mills ratio: Φ(x) ≈ φ(x)/|x|·(1 − 1/x² + 3/x⁴).
  const double x2 = x * x;
  return -0.5 * x2 - std::log(-x) - 0.5 * std::log(2.0 * M_PI) +
         std::log1p(-1.0 / x2 + 3.0 / (x2 * x2));
}

double BoundaryPValue(double delta_chi2) {
  if (!(delta_chi2 > 0.0)) return 1.0;
  return 0.5 * stats::ChiSquareUpperTail(delta_chi2, 1);
}

double LogBayesFactor(double a, double sigma, ThetaPrior prior, double scale) {
  if (!(sigma > 0.0) || !std::isfinite(sigma)) return 0.0;
  if (prior == ThetaPrior::kHalfNormal) {
    const double tau = scale;
    const double s2 = sigma * sigma, t2 = tau * tau;
    return std::log(2.0) + std::log(sigma) - 0.5 * std::log(s2 + t2) +
           LogNormalCdf(a * tau / (sigma * std::sqrt(s2 + t2))) +
           a * a * t2 / (2.0 * s2 * (s2 + t2));
  }
  const double T = scale;
  const double lu = LogNormalCdf((T - a) / sigma), ll = LogNormalCdf(-a / sigma);
  // ln(Φ(u) − Φ(l)) = ln Φ(u) + ln(1 − exp(ln Φ(l) − ln Φ(u))).
  const double ldiff = lu + std::log1p(-std::exp(std::min(0.0, ll - lu)));
  return std::log(sigma * std::sqrt(2.0 * M_PI) / T) + ldiff + a * a / (2.0 * sigma * sigma);
}

double LogBayesFactorSigned(double a, double sigma, ThetaPrior prior, double scale) {
  if (!(sigma > 0.0) || !std::isfinite(sigma)) return 0.0;
  if (prior == ThetaPrior::kHalfNormal) {
    const double s2 = sigma * sigma, t2 = scale * scale;
    return std::log(sigma) - 0.5 * std::log(s2 + t2) + a * a * t2 / (2.0 * s2 * (s2 + t2));
  }
  const double T = scale;
  const double lu = LogNormalCdf((T - a) / sigma), ll = LogNormalCdf((-T - a) / sigma);
  const double ldiff = lu + std::log1p(-std::exp(std::min(0.0, ll - lu)));
  return std::log(sigma * std::sqrt(2.0 * M_PI) / (2.0 * T)) + ldiff +
         a * a / (2.0 * sigma * sigma);
}

double StudentTwoSidedP(double t, double dof) {
  if (!std::isfinite(dof) || dof > 1e6) return std::erfc(std::abs(t) / std::sqrt(2.0));
  // P(|T| > t) = I_x(ν/2, ½), x = ν/(ν + t²): the regularized incomplete beta by its continued
  // fraction (modified Lentz), on the side where it converges.
  const double x = dof / (dof + t * t), a = 0.5 * dof, b = 0.5;
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const auto cf = [](double aa, double bb, double xx) {
    const double tiny = 1e-300;
    double c = 1.0, d = 1.0 - (aa + bb) * xx / (aa + 1.0);
    if (std::abs(d) < tiny) d = tiny;
    d = 1.0 / d;
    double h = d;
    for (int m = 1; m < 500; ++m) {
      const double m2 = 2.0 * m;
      double num = m * (bb - m) * xx / ((aa + m2 - 1.0) * (aa + m2));
      d = 1.0 + num * d;
      if (std::abs(d) < tiny) d = tiny;
      c = 1.0 + num / c;
      if (std::abs(c) < tiny) c = tiny;
      d = 1.0 / d;
      h *= d * c;
      num = -(aa + m) * (aa + bb + m) * xx / ((aa + m2) * (aa + m2 + 1.0));
      d = 1.0 + num * d;
      if (std::abs(d) < tiny) d = tiny;
      c = 1.0 + num / c;
      if (std::abs(c) < tiny) c = tiny;
      d = 1.0 / d;
      const double del = d * c;
      h *= del;
      if (std::abs(del - 1.0) < 1e-14) break;
    }
    return h;
  };
  const double lbeta = std::lgamma(a) + std::lgamma(b) - std::lgamma(a + b);
  const double front = std::exp(a * std::log(x) + b * std::log1p(-x) - lbeta);
  if (x < (a + 1.0) / (a + b + 2.0)) return front * cf(a, b, x) / a;
  return 1.0 - front * cf(b, a, 1.0 - x) / b;
}

std::vector<double> WhitenNoise(const std::vector<double>& v, const std::vector<double>& a,
                                const std::vector<int>& output_of, const std::vector<char>& mask) {
  // diag(W D W) with D = diag(v): v_i − 2c a_i² v_i + c² a_i² Σ_j a_j² v_j per output block.
  std::vector<double> out = v;
  if (v.empty()) return out;
  int num_out = 0;
  for (int o : output_of) num_out = std::max(num_out, o + 1);
  for (int o = 0; o < num_out; ++o) {
    double aa = 0.0, aav = 0.0;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (output_of[i] != o || (!mask.empty() && !mask[i])) continue;
      aa += a[i] * a[i];
      aav += a[i] * a[i] * v[i];
    }
    if (!(aa > 0.0)) continue;
    const double c = (1.0 - 1.0 / std::sqrt(1.0 + aa)) / aa;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (output_of[i] != o || (!mask.empty() && !mask[i])) continue;
      out[i] = v[i] - 2.0 * c * a[i] * a[i] * v[i] + c * c * a[i] * a[i] * aav;
    }
  }
  return out;
}

std::vector<double> Whiten(const std::vector<double>& x, const std::vector<double>& a,
                           const std::vector<int>& output_of, const std::vector<char>& mask) {
  std::vector<double> y = x;
  int num_out = 0;
  for (int o : output_of) num_out = std::max(num_out, o + 1);
  for (int o = 0; o < num_out; ++o) {
    double aa = 0.0, ax = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (output_of[i] != o || (!mask.empty() && !mask[i])) continue;
      aa += a[i] * a[i];
      ax += a[i] * x[i];
    }
    if (!(aa > 0.0)) continue;
    const double c = (1.0 - 1.0 / std::sqrt(1.0 + aa)) / aa;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (output_of[i] != o || (!mask.empty() && !mask[i])) continue;
      y[i] = x[i] - c * a[i] * ax;
    }
  }
  return y;
}

namespace {

using Matrix = std::vector<std::vector<double>>;

// Solves A x = rhs (A small and square) by Gaussian elimination with partial pivoting; false
// when a pivot is below 1e-12 (1 + |A₀₀|), A₀₀ as it stands after the pivot's row swap.
bool SolveSmall(Matrix A, std::vector<double> rhs, std::vector<double>* x) {
  const int q = static_cast<int>(A.size());
  for (int c = 0; c < q; ++c) {
    int piv = c;
    for (int a = c + 1; a < q; ++a)
      if (std::abs(A[a][c]) > std::abs(A[piv][c])) piv = a;
    std::swap(A[c], A[piv]);
    std::swap(rhs[c], rhs[piv]);
    if (!(std::abs(A[c][c]) > 1e-12 * (1.0 + std::abs(A[0][0])))) return false;
    for (int a = 0; a < q; ++a) {
      if (a == c) continue;
      const double m = A[a][c] / A[c][c];
      for (int b = c; b < q; ++b) A[a][b] -= m * A[c][b];
      rhs[a] -= m * rhs[c];
    }
  }
  x->assign(q, 0.0);
  for (int a = 0; a < q; ++a) (*x)[a] = rhs[a] / A[a][a];
  return true;
}

// A⁻¹ by Gauss–Jordan on [A | I] (rows normalised by their pivot); false when a pivot is below
// 1e-12 (1 + |A₀₀|) of the A given.
bool InvertSmall(const Matrix& A, Matrix* inverse) {
  const int p = static_cast<int>(A.size());
  Matrix G(p, std::vector<double>(2 * p, 0.0));
  for (int a = 0; a < p; ++a) {
    for (int b = 0; b < p; ++b) G[a][b] = A[a][b];
    G[a][p + a] = 1.0;
  }
  const double scale = p > 0 ? 1.0 + std::abs(A[0][0]) : 1.0;
  for (int c = 0; c < p; ++c) {
    int piv = c;
    for (int a = c + 1; a < p; ++a)
      if (std::abs(G[a][c]) > std::abs(G[piv][c])) piv = a;
    std::swap(G[c], G[piv]);
    if (!(std::abs(G[c][c]) > 1e-12 * scale)) return false;
    const double inv = 1.0 / G[c][c];
    for (double& x : G[c]) x *= inv;
    for (int a = 0; a < p; ++a) {
      if (a == c) continue;
      const double m = G[a][c];
      for (int b = 0; b < 2 * p; ++b) G[a][b] -= m * G[c][b];
    }
  }
  inverse->assign(p, std::vector<double>(p, 0.0));
  for (int a = 0; a < p; ++a)
    for (int b = 0; b < p; ++b) (*inverse)[a][b] = G[a][p + b];
  return true;
}

// Whether a symmetric A is positive definite (Cholesky succeeds).
bool PositiveDefinite(Matrix A) {
  const int p = static_cast<int>(A.size());
  for (int c = 0; c < p; ++c) {
    double d = A[c][c];
    for (int k = 0; k < c; ++k) d -= A[c][k] * A[c][k];
    if (!(d > 1e-12 * (1.0 + std::abs(A[0][0])))) return false;
    A[c][c] = std::sqrt(d);
    for (int a = c + 1; a < p; ++a) {
      double x = A[a][c];
      for (int k = 0; k < c; ++k) x -= A[a][k] * A[c][k];
      A[a][c] = x / A[c][c];
    }
  }
  return true;
}

}  // namespace

JointFit FitJointly(const std::vector<std::vector<double>>& cols,
                    const std::vector<char>& is_signed, const std::vector<double>& r,
                    const JointNoise& noise) {
  const int p = static_cast<int>(cols.size());
  const std::size_t n = r.size();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  // The noise terms (JointNoise): S, s and whether there are any.
  std::vector<char> noisy(p, 0);
  double half_v = 0.0;  // Σ_i v_i / 2.
  for (std::size_t i = 0; i < noise.v.size() && i < n; ++i) half_v += 0.5 * noise.v[i];
  bool has_noise = false;
  for (int j = 0; j < p; ++j) {
    noisy[j] = half_v > 0.0 && j < static_cast<int>(noise.noisy.size()) && noise.noisy[j];
    has_noise = has_noise || noisy[j];
  }
  Matrix G(p, std::vector<double>(p, 0.0)), A;
  std::vector<double> xr(p, 0.0), rhs;
  for (int a = 0; a < p; ++a) {
    for (int b = 0; b < p; ++b)
      for (std::size_t i = 0; i < n; ++i) G[a][b] += cols[a][i] * cols[b][i];
    for (std::size_t i = 0; i < n; ++i) xr[a] += cols[a][i] * r[i];
  }
  A = G;
  rhs = xr;
  if (has_noise) {
    for (int a = 0; a < p; ++a) {
      if (!noisy[a]) continue;
      rhs[a] -= half_v;
      for (int b = 0; b < p; ++b)
        if (noisy[b]) A[a][b] -= half_v * (a == b ? 2.0 : 1.0);
    }
    // A fingerprint within its own noise: no corrected strengths (the linear fit, SE infinite).
    if (!PositiveDefinite(A)) {
      JointFit exact = FitJointly(cols, is_signed, r);
      exact.theta_se.assign(p, kInf);
      exact.theta_dof.assign(p, kInf);
      return exact;
    }
  }
  const auto plain_chi2 = [&](const std::vector<double>& theta) {
    double chi2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      double e = r[i];
      for (int j = 0; j < p; ++j) e -= theta[j] * cols[j][i];
      chi2 += e * e;
    }
    return chi2;
  };
  // The strengths with the columns of `free` free and the others at 0; false if singular or a
  // one-sided strength comes out negative.
  const auto solve = [&](const std::vector<int>& free, std::vector<double>* theta) {
    const int q = static_cast<int>(free.size());
    Matrix Af(q, std::vector<double>(q));
    std::vector<double> bf(q), x;
    for (int a = 0; a < q; ++a) {
      for (int b = 0; b < q; ++b) Af[a][b] = A[free[a]][free[b]];
      bf[a] = rhs[free[a]];
    }
    if (!SolveSmall(Af, bf, &x)) return false;
    theta->assign(p, 0.0);
    for (int a = 0; a < q; ++a) {
      (*theta)[free[a]] = x[a];
      if (!is_signed[free[a]] && x[a] < 0.0) return false;
    }
    return true;
  };
  JointFit best;
  best.theta.assign(p, 0.0);
  best.chi2 = plain_chi2(best.theta);
  std::vector<int> all(p);
  std::iota(all.begin(), all.end(), 0);
  std::vector<double> theta;
  if (has_noise && solve(all, &theta)) {
    // The corrected estimator does not minimise Σe²: the full set when it is feasible.
    best.theta = theta;
    best.chi2 = plain_chi2(theta);
  } else {
    // Active sets: every subset of the one-sided columns may be held at 0; the least Σe².
    std::vector<int> one_sided;
    for (int j = 0; j < p; ++j)
      if (!is_signed[j]) one_sided.push_back(j);
    const int subsets = 1 << one_sided.size();
    for (int mask = 0; mask < subsets; ++mask) {
      std::vector<int> free;
      for (int j = 0; j < p; ++j) {
        const auto it = std::find(one_sided.begin(), one_sided.end(), j);
        if (it != one_sided.end() && (mask >> (it - one_sided.begin())) & 1) continue;
        free.push_back(j);
      }
      if (free.empty() || !solve(free, &theta)) continue;
      const double chi2 = plain_chi2(theta);
      if (chi2 < best.chi2) {
        best.chi2 = chi2;
        best.theta = theta;
      }
    }
  }
  // The standard errors of the unconstrained fit: [G⁻¹]_jj for exact columns (the linear fit),
  // Cov = A⁻¹ M A⁻¹ with noisy ones.
  best.theta_se.assign(p, kInf);
  best.theta_dof.assign(p, kInf);
  Matrix Ainv;
  if (p == 0 || !InvertSmall(A, &Ainv)) return best;
  std::vector<double> var(p);
  for (int j = 0; j < p; ++j) var[j] = Ainv[j][j];
  if (has_noise) {
    // M = Σ_i [x_i x_iᵀ V_i(θ̃) + c_i c_iᵀ], c_ij = Cov(noise of x_ij, e_i) = (v_i/2)(1 − Σθ̃ − θ̃_j)
    // for a noisy column (0 for an exact one), at the unconstrained θ̃ = A⁻¹(Xᵀr − s).
    std::vector<double> theta_u(p, 0.0);
    for (int a = 0; a < p; ++a)
      for (int b = 0; b < p; ++b) theta_u[a] += Ainv[a][b] * rhs[b];
    double sum = 0.0, sq = 0.0;
    for (int j = 0; j < p; ++j)
      if (noisy[j]) {
        sum += theta_u[j];
        sq += theta_u[j] * theta_u[j];
      }
    const double q = (1.0 - sum) * (1.0 - sum) + sq - 1.0;
    Matrix M(p, std::vector<double>(p, 0.0));
    std::vector<double> c(p);
    for (std::size_t i = 0; i < n; ++i) {
      const double vi = i < noise.v.size() ? noise.v[i] : 0.0;
      const double V = std::max(0.0, 1.0 + 0.5 * vi * q);
      for (int j = 0; j < p; ++j) c[j] = noisy[j] ? 0.5 * vi * (1.0 - sum - theta_u[j]) : 0.0;
      for (int a = 0; a < p; ++a)
        for (int b = 0; b < p; ++b) M[a][b] += cols[a][i] * cols[b][i] * V + c[a] * c[b];
    }
    for (int j = 0; j < p; ++j) {
      var[j] = 0.0;
      for (int a = 0; a < p; ++a)
        for (int b = 0; b < p; ++b) var[j] += Ainv[j][a] * M[a][b] * Ainv[j][b];
    }
  }
  // L = A⁻¹Xᵀ: θ̃ = L r (rows l_j), for the bed's share of the variance.
  Matrix L(p, std::vector<double>(n, 0.0));
  for (int j = 0; j < p; ++j)
    for (int b = 0; b < p; ++b)
      for (std::size_t i = 0; i < n; ++i) L[j][i] += Ainv[j][b] * cols[b][i];
  for (int j = 0; j < p; ++j) {
    if (!(var[j] > 0.0)) continue;
    best.theta_se[j] = std::sqrt(var[j]);
    double denom = 0.0;
    for (std::size_t o = 0; o < noise.bed.size(); ++o) {
      const double nu = o < noise.bed_dof.size() ? noise.bed_dof[o] : kInf;
      if (!(nu > 0.0) || !std::isfinite(nu)) continue;
      double lb = 0.0;
      for (std::size_t i = 0; i < n && i < noise.bed[o].size(); ++i)
        lb += L[j][i] * noise.bed[o][i];
      denom += lb * lb * lb * lb / nu;
    }
    if (denom > 0.0) best.theta_dof[j] = var[j] * var[j] / denom;
  }
  return best;
}

double Aicc(double chi2, int p, int n) {
  const double aic = chi2 + 2.0 * p;
  if (p == 0) return aic;
  if (n - p - 1 <= 0) return std::numeric_limits<double>::infinity();
  return aic + 2.0 * p * (p + 1.0) / (n - p - 1.0);
}

double CosineSimilarity(const std::vector<double>& a, const std::vector<double>& b) {
  double ab = 0.0, aa = 0.0, bb = 0.0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    ab += a[i] * b[i];
    aa += a[i] * a[i];
    bb += b[i] * b[i];
  }
  if (!(aa > 0.0 && bb > 0.0)) return 0.0;
  return ab / std::sqrt(aa * bb);
}

std::vector<double> ResidualVector(const Diagnosis& d) {
  std::vector<double> r;
  for (int i : d.scoring_cells) r.push_back(-d.cells[i].z);
  return r;
}

std::vector<double> FingerprintVector(const Dataset& ds, const Diagnosis& d, int k) {
  std::vector<double> f;
  for (int i : d.scoring_cells) {
    const ResidualCell& c = d.cells[i];
    f.push_back((ds.candidates[k].simulated[c.output][c.condition] - c.baseline) / c.se);
  }
  return f;
}

double MisfitProfile(const std::vector<double>& r, const std::vector<double>& f,
                     const std::vector<double>& v, double theta, double theta_unit,
                     const std::vector<char>& mask) {
  return Deviance(r, f, v, theta, theta_unit, mask, /*log_det=*/false);
}

double Deviance(const std::vector<double>& r, const std::vector<double>& f,
                const std::vector<double>& v, double theta, double theta_unit,
                const std::vector<char>& mask, bool log_det) {
  double chi2 = 0.0;
  const double u = theta / theta_unit;
  for (std::size_t i = 0; i < r.size(); ++i) {
    if (!mask.empty() && !mask[i]) continue;
    const double e = r[i] - theta * f[i];
    const double var = 1.0 + (i < v.size() ? v[i] : 0.0) * u * (u - 1.0);
    chi2 += e * e / var;
    if (log_det && var != 1.0) chi2 += std::log(var);
  }
  return chi2;
}

Grid PredictedSimulation(const Dataset& ds, int k, double theta) {
  Grid g = ds.baseline;
  for (int o = 0; o < ds.num_outputs(); ++o)
    for (int c = 0; c < ds.num_conditions(); ++c)
      g[o][c] = ds.baseline[o][c] + theta * (ds.candidates[k].simulated[o][c] - ds.baseline[o][c]);
  return g;
}

namespace {

// The whitened residual and fingerprints over the scoring cells (or over `cells_sel`).
struct Whitened {
  std::vector<int> output_of;  // Per scoring cell.
  std::vector<double> a;       // Shared loadings over the scoring cells.
  std::vector<double> r;
  std::vector<std::vector<double>> f;      // Candidates.
  std::vector<std::vector<double>> shift;  // Per output.
  std::vector<double> v;                   // Fingerprint noise (unchanged by W: docs).
};

// The fingerprint of a 10 % common shift of output o over the scoring cells, unwhitened.
std::vector<double> ShiftVector(const Diagnosis& d, int o) {
  std::vector<double> g;
  for (int i : d.scoring_cells) {
    const ResidualCell& c = d.cells[i];
    g.push_back(c.output == o ? 0.1 * c.baseline / c.se : 0.0);
  }
  return g;
}

Whitened MakeWhitened(const Dataset& ds, const Diagnosis& d, const std::vector<char>& mask = {}) {
  Whitened w;
  for (int i : d.scoring_cells) {
    w.output_of.push_back(d.cells[i].output);
    w.a.push_back(d.shared_loading[i]);
  }
  w.r = Whiten(ResidualVector(d), w.a, w.output_of, mask);
  for (int k = 0; k < static_cast<int>(ds.candidates.size()); ++k)
    w.f.push_back(Whiten(FingerprintVector(ds, d, k), w.a, w.output_of, mask));
  for (int o = 0; o < ds.num_outputs(); ++o)
    w.shift.push_back(Whiten(ShiftVector(d, o), w.a, w.output_of, mask));
  w.v = WhitenNoise(d.fingerprint_noise, w.a, w.output_of, mask);
  return w;
}

double Dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) s += a[i] * b[i];
  return s;
}

// A CandidateScore from one fit.
CandidateScore Score(const Fit& fit, const std::string& name, int num_cells, double chi2_scoring,
                     bool two_sided) {
  CandidateScore s;
  s.name = name;
  s.num_cells = num_cells;
  s.is_signed = two_sided;
  s.fingerprint_norm = std::sqrt(fit.F);
  s.theta_unclipped = fit.theta_u;
  s.theta = fit.theta;
  s.theta_se = fit.se;
  s.profile_min = fit.profile_min;
  s.theta_ci_low = fit.ci_low;
  s.theta_ci_high = fit.ci_high;
  s.delta_chi2 = fit.dchi2;
  s.chi2 = chi2_scoring - fit.dchi2;
  s.chi2_p = num_cells > 1 ? stats::ChiSquareUpperTail(s.chi2, num_cells - 1) : 1.0;
  s.share_explained = chi2_scoring > 0.0 ? fit.dchi2 / chi2_scoring : 0.0;
  s.p_boundary = two_sided ? (fit.dchi2 > 0.0 ? stats::ChiSquareUpperTail(fit.dchi2, 1) : 1.0)
                           : BoundaryPValue(fit.dchi2);
  s.aicc = Aicc(s.chi2, 1, num_cells);
  s.log_bayes_factor = fit.log_bf;
  return s;
}

}  // namespace

double NoncentralChiSquareUpperTail(double x, int k, double lambda) {
  if (!(lambda > 0.0)) return stats::ChiSquareUpperTail(x, k);
  const double mu = 0.5 * lambda;
  const int j0 = std::max(0, static_cast<int>(std::floor(mu - 12.0 * std::sqrt(mu) - 12.0)));
  const int j1 = static_cast<int>(std::ceil(mu + 12.0 * std::sqrt(mu) + 12.0));
  double sum = 0.0;
  for (int j = j0; j <= j1; ++j) {
    const double log_w = -mu + j * std::log(mu) - std::lgamma(j + 1.0);
    sum += std::exp(log_w) * stats::ChiSquareUpperTail(x, k + 2 * j);
  }
  return std::min(1.0, sum);
}

namespace {

// The critical value x of a decreasing tail function (tail(x) = level), by bisection.
template <typename Tail>
double CriticalValue(Tail tail, double level) {
  double lo = 0.0, hi = 1.0;
  while (tail(hi) > level && hi < 1e12) hi *= 2.0;
  for (int it = 0; it < 200 && hi - lo > 1e-10 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (tail(mid) > level ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

// The probability that the gate fires when the truth is the baseline plus θ·f (f whitened over
// the scoring cells): the gate fires when the omnibus test or one of the O shift tests is below
// α/(1 + O). Under θf the omnibus χ² over the gate's N cells is noncentral with λ = θ²|Wf|², the
// shift statistic t_o is (Student, its ν_eff) shifted by μ_o = θ (Wg_o·Wf)/|Wg_o|. The union's
// probability is at least the largest of the tests' own: that lower bound is returned (the tests
// are positively dependent, so it is close when one of them dominates).
double GatePower(const Diagnosis& d, const std::vector<double>& wf,
                 const std::vector<std::vector<double>>& wshift, double theta) {
  const int n_all = static_cast<int>(d.cells.size());
  const int outputs = static_cast<int>(wshift.size());
  const double level = d.options.gate_alpha / (1.0 + outputs);
  // The critical values, from UncertaintyStage (computed here when a caller built `d` otherwise).
  const double chi2_crit =
      std::isfinite(d.gate_chi2_critical)
          ? d.gate_chi2_critical
          : CriticalValue([&](double x) { return stats::ChiSquareUpperTail(x, n_all); }, level);
  double power = NoncentralChiSquareUpperTail(chi2_crit, n_all, theta * theta * Dot(wf, wf));
  for (int o = 0; o < outputs; ++o) {
    const double gg = Dot(wshift[o], wshift[o]);
    if (!(gg > 0.0)) continue;
    const double mu = theta * Dot(wshift[o], wf) / std::sqrt(gg);
    const double nu = o < static_cast<int>(d.shift_dof.size())
                          ? d.shift_dof[o]
                          : std::numeric_limits<double>::infinity();
    const double t_crit =
        o < static_cast<int>(d.shift_t_critical.size())
            ? d.shift_t_critical[o]
            : CriticalValue([&](double t) { return StudentTwoSidedP(t, nu); }, level);
    // P(|t_o| > t_crit) with t_o ≈ μ + T_ν: the two tails of the shifted Student variable.
    const auto upper = [&](double x) {  // P(T_ν > x)
      const double half = 0.5 * StudentTwoSidedP(x, nu);
      return x >= 0.0 ? half : 1.0 - half;
    };
    const double up = upper(t_crit - mu), dn = upper(t_crit + mu);
    power = std::max(power, std::min(1.0, up + dn));
  }
  return power;
}

namespace {

// θ_det and the relative change of each output at it: the smallest strength at which the gate
// fires with probability detect_power (GatePower, bisection; θ ≥ 0, and the same size of either
// sign for a two-sided candidate, the gate being symmetric). Before the gate fires nothing is
// fitted, so this, not the candidate's own one-sided test (whose size (z_{1−α} + z_power)/|Wf| is
// about 2.3 times smaller on a 30-cell grid), is what an "agrees" could not have seen.
// An effect moves the measured means, and with them every part of SE that is relative to them
// (the replicate CV, the lab's one-run scatter with --reference-is-dem): at θ the fingerprint is
// taken in the SEs of that session, SE_i(θ)² = (SE_i² − s²_DEM,i)(1 + θΔ_i/ȳ_i)² + s²_DEM,i,
// with Δ_i = raw_change, and so do the loadings: a_i(θ) = √(τ²ŷ_i² + τ_lab²(ȳ_i + θΔ_i)²)/SE_i(θ).
// A noisy fingerprint (ρ < 1: `wv`, its whitened per-cell noise) owes part of its norm to its
// own DEM scatter, E|Wf|² = F_true + Σv: its detectable size is taken from the signal's norm,
// |Wf|·√(1 − Σv/|Wf|²), and is infinite (undetectable with this fingerprint) when |Wf|² ≤ Σv.
void Detectability(const Dataset& ds, const Diagnosis& d, const std::vector<double>& wf,
                   const std::vector<double>& wv, const std::vector<std::vector<double>>& wshift,
                   const std::vector<double>& raw_change, CandidateScore* s) {
  const double f2 = Dot(wf, wf);
  double noise2 = 0.0;
  for (double v : wv) noise2 += v;
  const double signal = f2 > 0.0 ? std::sqrt(std::max(0.0, 1.0 - noise2 / f2)) : 0.0;
  const double norm = std::sqrt(f2) * signal;
  const double power = d.options.detect_power;
  std::vector<int> out;
  for (int i : d.scoring_cells) out.push_back(d.cells[i].output);
  // The whitened fingerprint in the SEs of a session with the effect at θ.
  const auto wf_at = [&](double theta) {
    std::vector<double> f(raw_change.size(), 0.0), a(raw_change.size(), 0.0);
    for (std::size_t j = 0; j < raw_change.size(); ++j) {
      const ResidualCell& c = d.cells[d.scoring_cells[j]];
      const OutputUncertainty& u = d.uncertainty[c.output];
      const double grow = std::abs(c.measured) > 0.0
                              ? std::max(0.0, 1.0 + theta * raw_change[j] / c.measured)
                              : 1.0;
      const double relative = std::max(0.0, c.se * c.se - c.s_dem * c.s_dem);
      const double se = std::sqrt(relative * grow * grow + c.s_dem * c.s_dem);
      // The bed's part as the shared loading has it (dataset.cpp: τŷ/√m with m runs averaged).
      const int m = c.condition < static_cast<int>(u.runs_averaged.size())
                        ? std::max(1, u.runs_averaged[c.condition])
                        : 1;
      const double yb = u.bed_cv * c.baseline / std::sqrt(static_cast<double>(m)),
                   ym = u.preparation_cv * c.measured * grow;
      f[j] = se > 0.0 ? raw_change[j] / se : 0.0;
      a[j] = se > 0.0 ? std::sqrt(yb * yb + ym * ym) / se : 0.0;
    }
    std::vector<double> w = Whiten(f, a, out);  // At θ = 0: `wf` (raw_change/SE whitened).
    for (double& x : w) x *= signal;
    return w;
  };
  const auto power_at = [&](double theta) { return GatePower(d, wf_at(theta), wshift, theta); };
  if (!(norm > 0.0)) {
    s->detectable_theta = std::numeric_limits<double>::infinity();
  } else {
    double lo = 0.0, hi = 1.0 / norm;
    while (power_at(hi) < power && hi < 1e12 / norm) hi *= 2.0;
    if (power_at(hi) < power) {
      // The power levels off below the target: the SEs grow with the change (relative scatter,
      // the lab's and the preparation's parts), so no strength is seen at that rate.
      s->detectable_theta = std::numeric_limits<double>::infinity();
      s->detectable_saturated = true;
    } else {
      for (int it = 0; it < 100 && hi - lo > 1e-4 * hi; ++it) {  // 4 digits
        const double mid = 0.5 * (lo + hi);
        (power_at(mid) < power ? lo : hi) = mid;
      }
      s->detectable_theta = hi;
    }
  }
  s->detectable_change_pct.assign(ds.num_outputs(), 0.0);
  if (!std::isfinite(s->detectable_theta)) {
    s->detectable_change_pct.assign(ds.num_outputs(), std::numeric_limits<double>::quiet_NaN());
    return;
  }
  std::vector<int> n(ds.num_outputs(), 0);
  for (int j = 0; j < d.num_cells; ++j) {
    const ResidualCell& c = d.cells[d.scoring_cells[j]];
    if (c.baseline == 0.0) continue;
    s->detectable_change_pct[c.output] += 100.0 * s->detectable_theta * raw_change[j] / c.baseline;
    ++n[c.output];
  }
  for (int o = 0; o < ds.num_outputs(); ++o)
    s->detectable_change_pct[o] = n[o] > 0 ? s->detectable_change_pct[o] / n[o] : 0.0;
}

// Modified Gram–Schmidt basis of the columns (dropping dependent ones).
std::vector<std::vector<double>> Orthonormal(const std::vector<std::vector<double>>& cols) {
  std::vector<std::vector<double>> q;
  for (auto c : cols) {
    const double n0 = std::sqrt(Dot(c, c));
    for (const auto& b : q) {
      const double p = Dot(c, b);
      for (std::size_t i = 0; i < c.size(); ++i) c[i] -= p * b[i];
    }
    const double n = std::sqrt(Dot(c, c));
    if (!(n > 1e-9 * (1.0 + n0))) continue;
    for (double& x : c) x /= n;
    q.push_back(std::move(c));
  }
  return q;
}

std::vector<double> ProjectOff(std::vector<double> x, const std::vector<std::vector<double>>& q) {
  for (const auto& b : q) {
    const double p = Dot(x, b);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] -= p * b[i];
  }
  return x;
}

// The outside-the-list check of effect k (diagnosis.h, OutsideListCheck), on the whitened
// vectors of the scoring cells; the other explanations of the steps are held at their joint
// strengths, so that k's per-output fits see what is left to k.
Status CheckOutsideTheList(const Dataset& ds, const Diagnosis& d, const Whitened& w, int k,
                           OutsideListCheck* out) {
  OutsideListCheck& x = *out;
  const Candidate& cand = ds.candidates[k];
  const CandidateScore& s = d.candidates[k];
  x.checked = true;
  x.candidate = k;
  std::vector<double> r = w.r;
  if (!d.steps.empty()) {
    const DiagnosisStep& last = d.steps.back();
    for (std::size_t c = 0; c < last.names.size(); ++c) {
      const std::string& name = last.names[c];
      if (name == cand.name) continue;
      const std::vector<double>* col = nullptr;
      const int kc = ds.CandidateIndex(name);
      if (kc >= 0) col = &w.f[kc];
      for (std::size_t o = 0; o < d.shifts.size(); ++o)
        if (d.shifts[o].name == name) col = &w.shift[o];
      if (col == nullptr)
        return InternalError(fmt::format("step '{}' is neither a candidate nor a shift", name));
      for (std::size_t i = 0; i < r.size(); ++i) r[i] -= last.theta[c] * (*col)[i];
    }
  }
  const int O = ds.num_outputs();
  x.theta_per_output.assign(O, std::numeric_limits<double>::quiet_NaN());
  x.se_per_output.assign(O, std::numeric_limits<double>::infinity());
  double sw = 0.0, swt = 0.0;
  int moved = 0;
  for (int o = 0; o < O; ++o) {
    std::vector<char> mask(r.size(), 0);
    for (std::size_t i = 0; i < r.size(); ++i) mask[i] = w.output_of[i] == o;
    const Fit fit = FitOne(w.f[k], r, mask, w.v, 1.0, d.options, /*two_sided=*/true);
    if (!(fit.F > 0.0) || !std::isfinite(fit.se) || !(fit.se > 0.0)) continue;
    x.theta_per_output[o] = fit.theta_u;
    x.se_per_output[o] = fit.se;
    sw += 1.0 / (fit.se * fit.se);
    swt += fit.theta_u / (fit.se * fit.se);
    ++moved;
  }
  if (moved >= 2) {
    x.ratio_theta = swt / sw;
    for (int o = 0; o < O; ++o)
      if (std::isfinite(x.se_per_output[o]))
        x.ratio_q += std::pow((x.theta_per_output[o] - x.ratio_theta) / x.se_per_output[o], 2);
    x.ratio_dof = moved - 1;
    x.ratio_p = stats::ChiSquareUpperTail(x.ratio_q, x.ratio_dof);
    x.ratio_fires = x.ratio_p < d.options.gate_alpha;
  }
  // The catalogue's range, at θ̂ and over its 95 % interval.
  const bool lo_known = std::isfinite(cand.value_min), hi_known = std::isfinite(cand.value_max);
  const auto outside = [&](double v) {
    return (lo_known && v < cand.value_min) || (hi_known && v > cand.value_max);
  };
  if (lo_known || hi_known) {
    x.value_beyond_range = outside(cand.StrengthToValue(s.theta));
    const double a = cand.StrengthToValue(s.theta_ci_low),
                 b = cand.StrengthToValue(s.theta_ci_high);
    const double lo = std::min(a, b), hi = std::max(a, b);
    x.interval_beyond_range =
        std::isfinite(lo) && std::isfinite(hi) &&
        ((hi_known && lo > cand.value_max) || (lo_known && hi < cand.value_min));
  }
  for (const auto& e : ds.not_offered)
    if (e.pair.empty() || cand.pair.empty() || e.pair == cand.pair)
      x.unoffered_alike.push_back(e.effect);
  x.evidence = x.ratio_fires || x.interval_beyond_range;
  return Status::Ok();
}

}  // namespace

Status UncertaintyStage(const Dataset& ds, Diagnosis* dp) {
  Diagnosis& d = *dp;
  const DiagnosisOptions& options = d.options;
  SOILBIN_ASSIGN_OR_RETURN(d.uncertainty, ComputeUncertainty(ds, options.uncertainty));
  // Residual map over every cell the tables have (a missing cell, Dataset::HasCell, takes no
  // part: it is named in the dataset's notes); the scoring cells are those every candidate covers.
  d.screening = false;
  d.no_value_cells.clear();
  for (int o = 0; o < ds.num_outputs(); ++o)
    for (int c = 0; c < ds.num_conditions(); ++c) {
      if (!ds.HasCell(o, c)) continue;
      ResidualCell cell;
      cell.output = o;
      cell.condition = c;
      cell.measured = ds.measured_mean[o][c];
      cell.baseline = ds.baseline[o][c];
      cell.se_measured = d.uncertainty[o].se_measured[c];
      cell.s_dem = d.uncertainty[o].s_dem[c];
      cell.se = d.uncertainty[o].se[c];
      cell.z = (cell.baseline - cell.measured) / cell.se;
      d.chi2_baseline += cell.z * cell.z;
      bool all = true;
      for (const auto& cand : ds.candidates) {
        if (std::isfinite(cand.simulated[o][c])) continue;
        all = false;
        // Run there (another output has a value) but without this one: not a screening cell.
        bool ran = false;
        for (int o2 = 0; o2 < ds.num_outputs(); ++o2)
          ran = ran || std::isfinite(cand.simulated[o2][c]);
        if (ran)
          d.no_value_cells.push_back(
              fmt::format("{}: {} at {}", cand.name, ds.outputs[o], ds.conditions[c].label));
        else
          d.screening = true;
      }
      if (all) d.scoring_cells.push_back(static_cast<int>(d.cells.size()));
      d.shared_loading.push_back(d.uncertainty[o].shared_sd[c] / cell.se);
      d.cells.push_back(cell);
    }
  const int n_all = static_cast<int>(d.cells.size());
  d.num_cells = static_cast<int>(d.scoring_cells.size());
  // The gate over all cells: the whitened omnibus χ² and one common-shift test per output.
  std::vector<double> r, g;
  std::vector<int> out;
  for (const auto& c : d.cells) {
    r.push_back(-c.z);
    out.push_back(c.output);
  }
  const std::vector<double> wr = Whiten(r, d.shared_loading, out);
  d.chi2_gls = Dot(wr, wr);
  d.chi2_baseline_p = stats::ChiSquareUpperTail(d.chi2_gls, n_all);
  double p_min = d.chi2_baseline_p;
  for (int o = 0; o < ds.num_outputs(); ++o) {
    std::vector<double> go;
    for (const auto& c : d.cells) go.push_back(c.output == o ? c.baseline / c.se : 0.0);
    const std::vector<double> wg = Whiten(go, d.shared_loading, out);
    const double gg = Dot(wg, wg);
    const double t = gg > 0.0 ? Dot(wg, wr) / std::sqrt(gg) : 0.0;
    d.shift_t.push_back(t);
    // The bed's τ comes from m − 1 degrees of freedom: along the shift the residual's variance
    // is 1 + (u·a)² (u = g/|g|), of which (u·a)² is the bed's, so t has ν_eff = ν/w²
    // (Satterthwaite, the independent part's dof taken as infinite), w = (u·a)²/(1 + (u·a)²).
    double ua = 0.0, g2 = 0.0;
    for (std::size_t i = 0; i < go.size(); ++i) {
      ua += go[i] * d.shared_loading[i];
      g2 += go[i] * go[i];
    }
    const double ua2 = g2 > 0.0 ? ua * ua / g2 : 0.0;
    const double wshare = ua2 / (1.0 + ua2);
    const int nu = d.uncertainty[o].bed_dof;
    const double nu_eff =
        (nu > 0 && wshare > 0.0) ? nu / (wshare * wshare) : std::numeric_limits<double>::infinity();
    d.shift_p.push_back(StudentTwoSidedP(t, nu_eff));
    d.shift_dof.push_back(nu_eff);
    p_min = std::min(p_min, d.shift_p.back());
  }
  d.gate_p = std::min(1.0, (1.0 + ds.num_outputs()) * p_min);
  d.gate_passed = d.gate_p > options.gate_alpha;
  // The gate's critical values (for the detectable sizes, GatePower).
  {
    const double level = options.gate_alpha / (1.0 + ds.num_outputs());
    d.gate_chi2_critical =
        CriticalValue([&](double x) { return stats::ChiSquareUpperTail(x, n_all); }, level);
    d.shift_t_critical.clear();
    for (double nu : d.shift_dof)
      d.shift_t_critical.push_back(
          CriticalValue([&](double t) { return StudentTwoSidedP(t, nu); }, level));
  }
  // Fingerprint noise over the scoring cells.
  for (int i : d.scoring_cells) {
    const ResidualCell& c = d.cells[i];
    const double v_uncorrelated = 2.0 * c.s_dem * c.s_dem / (c.se * c.se);
    d.fingerprint_noise.push_back((1.0 - options.fingerprint_correlation) * v_uncorrelated);
  }
  const std::vector<double> sr = ResidualVector(d);
  std::vector<int> so;
  std::vector<double> sa;
  for (int i : d.scoring_cells) {
    so.push_back(d.cells[i].output);
    sa.push_back(d.shared_loading[i]);
  }
  const std::vector<double> wsr = Whiten(sr, sa, so);
  d.chi2_scoring = Dot(wsr, wsr);
  d.aicc_none = Aicc(d.chi2_scoring, 0, d.num_cells);
  return Status::Ok();
}

Status FitStage(const Dataset& ds, Diagnosis* dp) {
  Diagnosis& d = *dp;
  const DiagnosisOptions& options = d.options;
  const int K = static_cast<int>(ds.candidates.size());
  if (K > 0 && d.num_cells < 2)
    return DataError(fmt::format(
        "only {} (output, condition) cell(s) are covered by every fingerprint table; a diagnosis "
        "needs at least 2",
        d.num_cells));
  if (d.num_cells < 2) return Status::Ok();
  const Whitened w = MakeWhitened(ds, d);
  // tr(W D W), D = diag(2 s²_run/SE²): one paired difference's scatter in the metric of the
  // whitened fingerprint it is compared with, for the "below noise" flag (s_run = s_DEM·√m when the
  // baseline is the mean of m runs); a fingerprint averaged over F paired seeds has 1/F.
  // A candidate with paired seeds has its own measured scatter instead (paired_noise_cv).
  const auto noise_norm = [&](const Candidate& cand) {
    std::vector<double> run_noise;
    for (int i : d.scoring_cells) {
      const ResidualCell& c = d.cells[i];
      const int m = std::max(1, d.uncertainty[c.output].runs_averaged[c.condition]);
      const double pair2 =
          cand.paired_noise_cv >= 0.0
              ? cand.paired_noise_cv * cand.paired_noise_cv * c.baseline * c.baseline
              : 2.0 * c.s_dem * c.s_dem * m;
      run_noise.push_back(pair2 / (c.se * c.se));
    }
    double sum = 0.0;
    for (double x : WhitenNoise(run_noise, w.a, w.output_of)) sum += x;
    return std::sqrt(sum / std::max(1, cand.fingerprint_seeds));
  };
  const std::vector<char> all_mask(d.num_cells, 1);
  d.candidates.clear();
  for (int k = 0; k < K; ++k) {
    const Candidate& cand = ds.candidates[k];
    const bool two = cand.is_signed();
    const Fit fit = FitOne(w.f[k], w.r, all_mask, w.v, 1.0, options, two);
    CandidateScore s = Score(fit, cand.name, d.num_cells, d.chi2_scoring, two);
    s.kind = ToString(cand.kind);
    s.fingerprint_noise_norm = noise_norm(cand);
    s.value = cand.StrengthToValue(s.theta);
    s.value_se = s.theta_se * std::abs(cand.ValuePerTheta());
    const double v1 = cand.StrengthToValue(s.theta_ci_low),
                 v2 = cand.StrengthToValue(s.theta_ci_high);
    s.value_ci_low = std::min(v1, v2);
    s.value_ci_high = std::max(v1, v2);
    std::vector<double> raw;
    for (int i : d.scoring_cells) {
      const ResidualCell& c = d.cells[i];
      raw.push_back(cand.simulated[c.output][c.condition] - c.baseline);
    }
    Detectability(ds, d, w.f[k], w.v, w.shift, raw, &s);
    // The calibration tests at θ̂.
    std::vector<std::string> broken;
    for (const auto& t : cand.calibration) {
      const double pred = t.Predicted(s.theta);
      if (std::abs(pred - t.target) > t.tolerance)
        broken.push_back(
            fmt::format("{} {:.3g} (target {:g} ± {:g})", t.name, pred, t.target, t.tolerance));
    }
    s.breaks_calibration = !broken.empty();
    s.calibration_note = fmt::format("{}", fmt::join(broken, ", "));
    d.candidates.push_back(std::move(s));
  }
  // The shifts.
  d.shifts.clear();
  for (int o = 0; o < ds.num_outputs(); ++o) {
    const Fit fit = FitOne(w.shift[o], w.r, all_mask, {}, 1.0, options, true);
    CandidateScore s = Score(fit, "shift:" + ds.outputs[o], d.num_cells, d.chi2_scoring, true);
    s.kind = "shift";
    s.shift_output = o;
    s.value = 0.1 * s.theta;  // The relative shift.
    s.value_se = 0.1 * s.theta_se;
    s.value_ci_low = 0.1 * s.theta_ci_low;
    s.value_ci_high = 0.1 * s.theta_ci_high;
    std::vector<double> raw;
    for (int i : d.scoring_cells) {
      const ResidualCell& c = d.cells[i];
      raw.push_back(c.output == o ? 0.1 * c.baseline : 0.0);
    }
    Detectability(ds, d, w.shift[o], {}, w.shift, raw, &s);
    d.shifts.push_back(std::move(s));
  }
  // Effects against the nuisance recalibrations (Frisch–Waugh–Lovell).
  std::vector<std::vector<double>> recal;
  for (int k = 0; k < K; ++k)
    if (ds.candidates[k].is_signed()) recal.push_back(w.f[k]);
  if (!recal.empty()) {
    const auto q = Orthonormal(recal);
    const std::vector<double> rp = ProjectOff(w.r, q);
    for (int k = 0; k < K; ++k) {
      if (ds.candidates[k].is_signed()) continue;
      const std::vector<double> fp = ProjectOff(w.f[k], q);
      const double F = Dot(fp, fp);
      CandidateScore& s = d.candidates[k];
      s.has_net = true;
      if (!(F > 1e-12 * (1.0 + Dot(w.f[k], w.f[k])))) {
        s.theta_net = 0.0;
        s.theta_net_se = std::numeric_limits<double>::infinity();
        s.delta_chi2_net = 0.0;
        s.p_net = 1.0;
        continue;
      }
      s.theta_net = std::max(0.0, Dot(fp, rp) / F);
      s.theta_net_se = 1.0 / std::sqrt(F);
      s.delta_chi2_net = F * s.theta_net * s.theta_net;
      s.p_net = BoundaryPValue(s.delta_chi2_net);
    }
  }
  return Status::Ok();
}

void EvidenceStage(Diagnosis* dp) {
  Diagnosis& d = *dp;
  std::vector<double> log_bf;
  for (const auto& s : d.candidates) log_bf.push_back(s.log_bayes_factor);
  for (const auto& s : d.shifts) log_bf.push_back(s.log_bayes_factor);
  if (log_bf.empty()) {
    d.posterior_none = 1.0;
    return;
  }
  std::vector<double> post;
  Posteriors(log_bf, &d.posterior_none, &post);
  const std::size_t K = d.candidates.size();
  for (std::size_t k = 0; k < K; ++k) d.candidates[k].posterior = post[k];
  for (std::size_t o = 0; o < d.shifts.size(); ++o) d.shifts[o].posterior = post[K + o];
}

void GroupStage(const Dataset& ds, Diagnosis* dp) {
  Diagnosis& d = *dp;
  const int K = static_cast<int>(d.candidates.size());
  d.groups.clear();
  d.similarity.assign(K, std::vector<double>(K, 1.0));
  d.shift_similarity.assign(ds.num_outputs(), std::vector<double>(K, 0.0));
  if (d.num_cells < 2) return;
  const Whitened w = MakeWhitened(ds, d);
  for (int j = 0; j < K; ++j)
    for (int k = j + 1; k < K; ++k)
      d.similarity[j][k] = d.similarity[k][j] = CosineSimilarity(w.f[j], w.f[k]);
  for (int o = 0; o < ds.num_outputs(); ++o)
    for (int k = 0; k < K; ++k) d.shift_similarity[o][k] = CosineSimilarity(w.shift[o], w.f[k]);
  // Single-linkage groups over cos > threshold; a two-sided candidate is alike also when
  // anti-parallel (its sign is free).
  const auto alike = [&](int a, int b) {
    const double c = d.similarity[a][b];
    const bool two = d.candidates[a].is_signed || d.candidates[b].is_signed;
    return c > d.options.similarity_threshold || (two && -c > d.options.similarity_threshold);
  };
  std::vector<int> group_of(K, -1);
  for (int k = 0; k < K; ++k) {
    if (group_of[k] >= 0) continue;
    CandidateGroup g;
    std::vector<int> stack{k};
    group_of[k] = static_cast<int>(d.groups.size());
    while (!stack.empty()) {
      const int j = stack.back();
      stack.pop_back();
      g.members.push_back(j);
      for (int m = 0; m < K; ++m)
        if (group_of[m] < 0 && alike(j, m)) {
          group_of[m] = group_of[k];
          stack.push_back(m);
        }
    }
    std::sort(g.members.begin(), g.members.end(),
              [&](int a, int b) { return d.candidates[a].posterior > d.candidates[b].posterior; });
    std::vector<std::string> names;
    for (int m : g.members) {
      names.push_back(ds.candidates[m].name);
      g.posterior += d.candidates[m].posterior;
    }
    g.name = fmt::format("{}", fmt::join(names, " | "));
    d.groups.push_back(std::move(g));
  }
  for (int k = 0; k < K; ++k) d.candidates[k].group = group_of[k];
}

namespace {

// The residual pattern of e (SE units, over `cells`; NaN where not scored).
ResidualPattern Pattern(const Dataset& ds, const Diagnosis& d, const std::vector<double>& e) {
  ResidualPattern p;
  p.left = e;
  p.outputs.resize(ds.num_outputs());
  const int nf = static_cast<int>(ds.factors.size());
  std::vector<std::pair<double, int>> order;
  for (int o = 0; o < ds.num_outputs(); ++o) {
    auto& po = p.outputs[o];
    std::vector<int> idx;
    for (std::size_t i = 0; i < d.cells.size(); ++i)
      if (d.cells[i].output == o && std::isfinite(e[i])) idx.push_back(static_cast<int>(i));
    if (idx.empty()) continue;
    for (int i : idx) {
      po.mean_z += e[i];
      po.rms_z += e[i] * e[i];
      if (std::abs(e[i]) > 2.0) ++po.beyond_2se;
      order.push_back({-std::abs(e[i]), i});
    }
    po.mean_z /= idx.size();
    po.rms_z = std::sqrt(po.rms_z / idx.size());
    for (int f = 0; f < nf; ++f) {
      double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
      for (int i : idx) {
        const double x = ds.conditions[d.cells[i].condition].factor_numbers[f];
        if (!std::isfinite(x)) continue;
        sx += x;
        sy += e[i];
        sxx += x * x;
        sxy += x * e[i];
        ++n;
      }
      const double vx = sxx - sx * sx / std::max(n, 1.0);
      if (n < 3 || !(vx > 0.0)) {
        po.slope_per_factor.push_back(std::numeric_limits<double>::quiet_NaN());
        po.trend_t.push_back(0.0);
        continue;
      }
      const double slope = (sxy - sx * sy / n) / vx;
      double rss = 0.0;
      const double icpt = (sy - slope * sx) / n;
      for (int i : idx) {
        const double x = ds.conditions[d.cells[i].condition].factor_numbers[f];
        if (!std::isfinite(x)) continue;
        const double res = e[i] - icpt - slope * x;
        rss += res * res;
      }
      // The slope's t with the residual's scatter, but never below the unit noise's SE.
      const double s2 = std::max(1.0, rss / (n - 2.0));
      po.slope_per_factor.push_back(slope);
      po.trend_t.push_back(slope / std::sqrt(s2 / vx));
    }
  }
  std::sort(order.begin(), order.end());
  for (std::size_t j = 0; j < order.size() && j < 5; ++j) {
    const int i = order[j].second;
    p.worst.push_back({d.cells[i].output, d.cells[i].condition});
    p.worst_z.push_back(e[i]);
  }
  return p;
}

}  // namespace

Status VerdictStage(const Dataset& ds, Diagnosis* dp) {
  Diagnosis& d = *dp;
  const DiagnosisOptions& options = d.options;
  const int K = static_cast<int>(d.candidates.size());
  const double alpha = options.gate_alpha;
  VerdictStatement& st = d.statement;
  st = VerdictStatement();
  // The winner by posterior: a group, a shift, or none (ties go to none).
  std::vector<double> post;
  for (const auto& s : d.candidates) post.push_back(s.posterior);
  int win = K > 0 ? WinningGroup(d.posterior_none, post, d.groups, nullptr) : -1;
  double win_p = d.posterior_none;
  if (win >= 0) win_p = d.groups[win].posterior;
  int shift_win = -1;
  for (std::size_t o = 0; o < d.shifts.size(); ++o)
    if (d.shifts[o].posterior > win_p) {
      win_p = d.shifts[o].posterior;
      shift_win = static_cast<int>(o);
    }
  if (shift_win >= 0) win = -1;
  d.chosen = d.chosen_group = d.chosen_shift = -1;
  int best_recal = -1;
  for (int k = 0; k < K; ++k)
    if (ds.candidates[k].is_signed() &&
        (best_recal < 0 || d.candidates[k].posterior > d.candidates[best_recal].posterior))
      best_recal = k;
  if (d.gate_passed) {
    d.verdict = Verdict::kAgrees;
  } else if (shift_win >= 0) {
    d.chosen_shift = shift_win;
    d.verdict = Verdict::kShift;
    st.named.push_back(d.shifts[shift_win].name);
    for (int k = 0; k < K; ++k)
      if (std::abs(d.shift_similarity[shift_win][k]) > options.similarity_threshold) {
        d.verdict = Verdict::kLookAlike;
        st.named.push_back(ds.candidates[k].name);
      }
  } else if (win < 0) {
    d.verdict = Verdict::kNoneExplains;
  } else {
    d.chosen_group = win;
    d.chosen = d.groups[win].members.front();
    bool any_effect = false, any_recal = false;
    for (int m : d.groups[win].members) {
      (ds.candidates[m].is_signed() ? any_recal : any_effect) = true;
      st.named.push_back(ds.candidates[m].name);
    }
    if (any_effect && any_recal) {
      d.verdict = Verdict::kLookAlike;
    } else if (any_recal) {
      d.verdict = Verdict::kRecalibration;
    } else if (best_recal >= 0 && d.candidates[d.chosen].has_net &&
               d.candidates[d.chosen].p_net >= alpha) {
      // The effect explains nothing that the recalibrations do not explain as well.
      d.verdict = Verdict::kLookAlike;
      st.named.push_back(ds.candidates[best_recal].name);
      st.warnings.push_back("effect-not-beyond-recalibration");
    } else {
      d.verdict = d.groups[win].members.size() > 1 ? Verdict::kGroup : Verdict::kEffect;
    }
  }

  // Steps: the first explanation, then whatever explains the rest.
  const Whitened w = MakeWhitened(ds, d);
  d.steps.clear();
  std::vector<double> left_scored = w.r;  // Whitened residual left.
  std::vector<double> e_plain(d.cells.size(), std::numeric_limits<double>::quiet_NaN());
  for (int j = 0; j < d.num_cells; ++j)
    e_plain[d.scoring_cells[j]] = -d.cells[d.scoring_cells[j]].z;
  if (d.verdict != Verdict::kAgrees && d.verdict != Verdict::kNoneExplains && d.num_cells > 1) {
    // Items: candidates 0..K−1, then shifts K..K+O−1.
    const int O = ds.num_outputs();
    const auto column = [&](int item) -> const std::vector<double>& {
      return item < K ? w.f[item] : w.shift[item - K];
    };
    const auto item_signed = [&](int item) { return item >= K || ds.candidates[item].is_signed(); };
    const auto item_name = [&](int item) {
      return item < K ? ds.candidates[item].name : d.shifts[item - K].name;
    };
    std::vector<int> chosen{d.chosen >= 0 ? d.chosen : K + d.chosen_shift};
    // The joint fits carry the fingerprints' noise (a shift's column is exact) and the bed's
    // degrees of freedom: W a_o per output over the scoring cells.
    JointNoise noise;
    noise.v = w.v;
    for (int o = 0; o < O; ++o) {
      std::vector<double> ao(w.a.size(), 0.0);
      for (std::size_t i = 0; i < ao.size(); ++i)
        if (w.output_of[i] == o) ao[i] = w.a[i];
      noise.bed.push_back(Whiten(ao, w.a, w.output_of));
      const int nu = o < static_cast<int>(d.uncertainty.size()) ? d.uncertainty[o].bed_dof : 0;
      noise.bed_dof.push_back(nu > 0 ? nu : std::numeric_limits<double>::infinity());
    }
    // The steps are chosen and tested on the linear joint fit (its Δχ² is the most a column can
    // remove; the misfit left and its pattern are that fit's); the strengths and errors a step
    // reports are the errors-in-variables fit's (the same when the fingerprints are exact).
    const auto joint = [&](const std::vector<int>& items, bool with_noise = false) {
      std::vector<std::vector<double>> cols;
      std::vector<char> sg;
      JointNoise n = noise;
      if (!with_noise) n.v.clear();
      for (int it : items) {
        cols.push_back(column(it));
        sg.push_back(item_signed(it));
        n.noisy.push_back(it < K);
      }
      return FitJointly(cols, sg, w.r, n);
    };
    double chi2_before = d.chi2_scoring;
    JointFit jf = joint(chosen);
    while (true) {
      DiagnosisStep step;
      step.name = item_name(chosen.back());
      step.candidate = chosen.back() < K ? chosen.back() : -1;
      step.shift_output = chosen.back() >= K ? chosen.back() - K : -1;
      for (int it : chosen) step.names.push_back(item_name(it));
      const JointFit reported = joint(chosen, /*with_noise=*/true);
      step.theta = reported.theta;
      step.theta_se = reported.theta_se;
      step.theta_dof = reported.theta_dof;
      step.chi2_before = chi2_before;
      step.chi2_after = jf.chi2;
      const double dchi = chi2_before - jf.chi2;
      step.p_added = item_signed(chosen.back())
                         ? (dchi > 0 ? stats::ChiSquareUpperTail(dchi, 1) : 1.0)
                         : BoundaryPValue(dchi);
      const int dof = d.num_cells - static_cast<int>(chosen.size());
      step.p_left = dof > 0 ? stats::ChiSquareUpperTail(jf.chi2, dof) : 1.0;
      d.steps.push_back(step);
      // The next step is tried whether or not the misfit left passes the omnibus test: that test
      // spreads a one-dimensional remainder over N − p degrees of freedom and misses it (issue
      // 18: liquid bridges with a mis-set friction, χ² 14 over 28 dof left, p 0.99, where the
      // friction removes 8.2 of it at p 0.004). A step is added only when its own Δχ² is
      // significant at α/(number tried) and its Bayes factor above 1, so a spurious step has
      // probability at most α under the noise model.
      if (static_cast<int>(chosen.size()) >= options.max_steps) break;
      // The next: not alike to anything chosen, the largest drop of the joint misfit.
      int best = -1;
      JointFit best_fit;
      int tried = 0;
      for (int it = 0; it < K + O; ++it) {
        if (std::find(chosen.begin(), chosen.end(), it) != chosen.end()) continue;
        bool alike = false;
        for (int c : chosen) {
          const double cs = CosineSimilarity(column(it), column(c));
          if (std::abs(cs) > options.similarity_threshold) alike = true;
        }
        if (alike) continue;
        ++tried;
        std::vector<int> items = chosen;
        items.push_back(it);
        const JointFit f2 = joint(items);
        if (best < 0 || f2.chi2 < best_fit.chi2) {
          best = it;
          best_fit = f2;
        }
      }
      if (best < 0) break;
      const double dchi2 = jf.chi2 - best_fit.chi2;
      const double p = item_signed(best) ? (dchi2 > 0 ? stats::ChiSquareUpperTail(dchi2, 1) : 1.0)
                                         : BoundaryPValue(dchi2);
      // Its evidence given the others: the fingerprint projected off those chosen, the Bayes
      // factor of its conditional strength (a step must also be a plausible strength).
      std::vector<std::vector<double>> others;
      for (int c : chosen) others.push_back(column(c));
      const auto q = Orthonormal(others);
      const std::vector<double> fperp = ProjectOff(column(best), q);
      const double fnorm = std::sqrt(Dot(fperp, fperp));
      const double theta_c = fnorm > 0 ? Dot(fperp, ProjectOff(w.r, q)) / (fnorm * fnorm) : 0.0;
      const double lbf =
          fnorm > 0
              ? (item_signed(best)
                     ? LogBayesFactorSigned(theta_c, 1.0 / fnorm, options.prior,
                                            options.prior_scale)
                     : LogBayesFactor(theta_c, 1.0 / fnorm, options.prior, options.prior_scale))
              : 0.0;
      if (!(p < alpha / tried) || !(lbf > 0.0)) break;
      chosen.push_back(best);
      chi2_before = jf.chi2;
      jf = best_fit;
    }
    // The plain residual left (SE), for the pattern.
    for (int j = 0; j < d.num_cells; ++j) {
      const int i = d.scoring_cells[j];
      double e = -d.cells[i].z;
      for (std::size_t c = 0; c < chosen.size(); ++c) {
        const int it = chosen[c];
        const double raw = it < K ? FingerprintVector(ds, d, it)[j] : ShiftVector(d, it - K)[j];
        e -= jf.theta[c] * raw;
      }
      e_plain[i] = e;
    }
    st.misses_something = d.steps.back().p_left <= alpha;
    for (std::size_t s = 1; s < d.steps.size(); ++s) st.named.push_back(d.steps[s].name);
  } else if (d.verdict == Verdict::kNoneExplains) {
    st.misses_something = true;
  }
  d.pattern = Pattern(ds, d, e_plain);

  // The error budget, and the resolution line.
  d.budget.assign(ds.num_outputs(), ErrorBudgetLine());
  for (int o = 0; o < ds.num_outputs(); ++o) {
    ErrorBudgetLine& b = d.budget[o];
    const OutputUncertainty& u = d.uncertainty[o];
    b.bed = std::hypot(u.bed_cv, u.preparation_cv);
    double sm = 0, sd = 0, sres = 0, srs = 0;
    int n = 0, nr = 0;
    for (int c = 0; c < ds.num_conditions(); ++c) {
      const double y = ds.measured_mean[o][c], yh = ds.baseline[o][c];
      if (!ds.HasCell(o, c) || y == 0.0 || yh == 0.0) continue;
      sm += std::pow(u.se_measured[c] / y, 2);
      sd += std::pow(u.s_dem[c] / yh, 2);
      sres += std::pow((y - yh) / yh, 2);
      ++n;
      if (ds.baseline_resolution && std::isfinite((*ds.baseline_resolution)[o][c])) {
        srs += std::pow(((*ds.baseline_resolution)[o][c] - yh) / yh, 2);
        ++nr;
      }
    }
    if (n > 0) {
      b.measurement = std::sqrt(sm / n);
      b.dem_scatter = std::sqrt(sd / n);
      b.residual = std::sqrt(sres / n);
    }
    if (nr > 0) {
      b.resolution = std::sqrt(srs / nr);
      if (!d.gate_passed && b.resolution >= options.resolution_ratio * b.residual)
        st.resolution_limited = true;
    }
  }

  // Leave one condition out: refit every candidate without it (whitened on the cells kept),
  // predict it, and see whether the winner changes.
  const std::string full_winner = d.chosen_group < 0 ? "none" : d.groups[d.chosen_group].name;
  double none_sum = 0.0;
  std::vector<double> loo_sum(K, 0.0);
  d.loo.clear();
  d.influential_conditions.clear();
  if (options.leave_one_out && K > 0 && d.num_cells > 1) {
    std::vector<int> conds;
    for (int i : d.scoring_cells)
      if (std::find(conds.begin(), conds.end(), d.cells[i].condition) == conds.end())
        conds.push_back(d.cells[i].condition);
    const std::vector<double> r_raw = ResidualVector(d);
    std::vector<std::vector<double>> f_raw;
    for (int k = 0; k < K; ++k) f_raw.push_back(FingerprintVector(ds, d, k));
    for (int c : conds) {
      std::vector<char> mask(d.num_cells, 1);
      for (int i = 0; i < d.num_cells; ++i)
        if (d.cells[d.scoring_cells[i]].condition == c) mask[i] = 0;
      const Whitened wm = MakeWhitened(ds, d, mask);
      LooCondition l;
      l.condition = c;
      std::vector<double> lbf;
      for (int k = 0; k < K; ++k) {
        const Fit fit =
            FitOne(wm.f[k], wm.r, mask, wm.v, 1.0, options, ds.candidates[k].is_signed());
        l.theta.push_back(fit.theta);
        lbf.push_back(fit.log_bf);
        for (int i = 0; i < d.num_cells; ++i)
          if (!mask[i])
            loo_sum[k] +=
                (r_raw[i] - fit.theta * f_raw[k][i]) * (r_raw[i] - fit.theta * f_raw[k][i]);
      }
      for (int i = 0; i < d.num_cells; ++i)
        if (!mask[i]) l.none_error += r_raw[i] * r_raw[i];
      none_sum += l.none_error;
      double pn;
      std::vector<double> pk;
      Posteriors(lbf, &pn, &pk);
      const int wg = WinningGroup(pn, pk, d.groups, nullptr);
      l.winner = wg < 0 ? "none" : d.groups[wg].name;
      l.changes_winner = l.winner != full_winner;
      if (wg >= 0)
        for (int m : d.groups[wg].members) ++d.candidates[m].loo_wins;
      if (l.changes_winner && d.verdict != Verdict::kShift) d.influential_conditions.push_back(c);
      d.loo.push_back(std::move(l));
    }
    d.loo_rms_none = std::sqrt(none_sum / d.num_cells);
    for (int k = 0; k < K; ++k) d.candidates[k].loo_rms = std::sqrt(loo_sum[k] / d.num_cells);
  }

  // Which candidates a screening pass should complete: by posterior until 95 % of the
  // candidates' mass, then whole groups.
  d.leading.clear();
  if (K > 0) {
    std::vector<int> order(K);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return post[a] > post[b]; });
    const double mass = std::accumulate(post.begin(), post.end(), 0.0);
    double cum = 0.0;
    std::vector<char> lead(K, 0);
    for (int k : order) {
      if (mass > 0.0 && cum >= 0.95 * mass) break;
      cum += post[k];
      for (int m : d.groups[d.candidates[k].group].members) lead[m] = 1;
    }
    for (int k = 0; k < K; ++k)
      if (lead[k]) d.leading.push_back(k);
  }

  for (int k = 0; k < K; ++k) {
    CandidateScore& s = d.candidates[k];
    const bool in_steps = std::any_of(d.steps.begin(), d.steps.end(),
                                      [&](const DiagnosisStep& x) { return x.candidate == k; });
    if (d.verdict == Verdict::kAgrees) {
      s.verdict = "not needed";
    } else if (k == d.chosen) {
      s.verdict = "chosen";
    } else if (in_steps) {
      s.verdict = "chosen (next step)";
    } else if (s.group == d.chosen_group) {
      s.verdict = "indistinguishable";
    } else if (std::find(d.statement.named.begin(), d.statement.named.end(), s.name) !=
               d.statement.named.end()) {
      s.verdict = "look-alike";
    } else if (s.fingerprint_noise_norm > 0.0 && s.fingerprint_norm <= s.fingerprint_noise_norm) {
      s.verdict = "below DEM noise";
    } else if (!s.is_signed && s.theta <= 0.0) {
      s.verdict = "wrong sign";
    } else if (s.posterior < d.posterior_none) {
      s.verdict = "weaker than none";
    } else {
      s.verdict = "weaker";
    }
  }
  for (auto& s : d.shifts)
    s.verdict = d.verdict == Verdict::kAgrees      ? "not needed"
                : s.shift_output == d.chosen_shift ? "chosen"
                : s.posterior < d.posterior_none   ? "weaker than none"
                                                   : "weaker";

  // Confirmation run and one secant correction.
  d.confirmation.reset();
  if (ds.confirmation && K > 0 && d.num_cells > 1) {
    const Confirmation& conf = *ds.confirmation;
    const int k = ds.CandidateIndex(conf.candidate);
    const Candidate& cand = ds.candidates[k];
    ConfirmationCheck cc;
    cc.candidate = cand.name;
    cc.theta_run = (conf.value - cand.baseline_value) / cand.ValuePerTheta();
    if (!(cc.theta_run > 0.0) && !cand.is_signed())
      return InvalidArgumentError(fmt::format(
          "the confirmation run of '{}' at {} {} is not an added strength (θ = {:.3g} ≤ 0)",
          cand.name, conf.value, cand.unit, cc.theta_run));
    std::vector<double> g(d.num_cells, 0.0);
    std::vector<char> mask(d.num_cells, 0);
    for (int i = 0; i < d.num_cells; ++i) {
      const ResidualCell& c = d.cells[d.scoring_cells[i]];
      const double y_conf = conf.simulated[c.output][c.condition];
      if (!std::isfinite(y_conf)) continue;
      mask[i] = 1;
      g[i] = (y_conf - c.baseline) / (cc.theta_run * c.se);
    }
    // The rerun's χ² in the whitened metric of the cells it covers.
    std::vector<double> zc(d.num_cells, 0.0), pred(d.num_cells, 0.0);
    const std::vector<double> r_raw = ResidualVector(d);
    const std::vector<double> fk = FingerprintVector(ds, d, k);
    for (int i = 0; i < d.num_cells; ++i) {
      if (!mask[i]) continue;
      const ResidualCell& c = d.cells[d.scoring_cells[i]];
      zc[i] = (c.measured - conf.simulated[c.output][c.condition]) / c.se;
      pred[i] = r_raw[i] - cc.theta_run * fk[i];
    }
    const std::vector<double> wzc = Whiten(zc, w.a, w.output_of, mask);
    const std::vector<double> wpred = Whiten(pred, w.a, w.output_of, mask);
    const std::vector<double> wg = Whiten(g, w.a, w.output_of, mask);
    const std::vector<double> wr = Whiten(r_raw, w.a, w.output_of, mask);
    for (int i = 0; i < d.num_cells; ++i)
      if (mask[i]) {
        cc.chi2_actual += wzc[i] * wzc[i];
        cc.chi2_predicted += wpred[i] * wpred[i];
      }
    cc.agrees =
        std::abs(cc.chi2_actual - cc.chi2_predicted) <=
        std::max(options.confirm_tolerance_abs, options.confirm_tolerance_rel * cc.chi2_predicted);
    const Fit secant = FitOne(wg, wr, mask, w.v, cc.theta_run, options, cand.is_signed());
    cc.theta_corrected = secant.theta;
    cc.theta_corrected_se = secant.se;
    cc.theta_corrected_ci_low = secant.ci_low;
    cc.theta_corrected_ci_high = secant.ci_high;
    cc.value_corrected = cand.StrengthToValue(cc.theta_corrected);
    // Plain Σ e², comparable with chi2_actual of a rerun (one DEM run, whose scatter SE holds).
    cc.chi2_corrected_predicted = MisfitProfile(wr, wg, {}, cc.theta_corrected, cc.theta_run, mask);
    cc.rerun_recommended =
        !cc.agrees && std::abs(cc.theta_corrected - cc.theta_run) > 0.5 * cc.theta_corrected_se;
    d.confirmation = cc;
  }

  // The named effect against effects outside the list (diagnosis.h, OutsideListCheck).
  if (d.chosen >= 0 && !ds.candidates[d.chosen].is_signed() &&
      (d.verdict == Verdict::kEffect || d.verdict == Verdict::kGroup ||
       d.verdict == Verdict::kLookAlike)) {
    st.outside = OutsideListCheck();
    SOILBIN_RETURN_IF_ERROR(CheckOutsideTheList(ds, d, w, d.chosen, &st.outside));
    if (st.outside.evidence)
      st.warnings.push_back("unlisted-look-alike");
    else if (!st.outside.unoffered_alike.empty())
      st.warnings.push_back("untested-alternatives");
    if (st.outside.value_beyond_range) st.warnings.push_back("value-beyond-range");
  }

  // The flags the text states.
  if (!d.influential_conditions.empty() && d.verdict != Verdict::kAgrees)
    st.warnings.push_back("influential-conditions");
  if (d.chosen >= 0 && d.verdict != Verdict::kAgrees && d.candidates[d.chosen].breaks_calibration)
    st.warnings.push_back("breaks-calibration");
  for (const auto& s : d.candidates)
    if (s.verdict == "below DEM noise") {
      st.warnings.push_back("below-dem-noise");
      break;
    }
  if (d.screening) st.warnings.push_back("screening");
  if (!d.gate_passed)
    for (const auto& u : d.uncertainty)
      if (u.preparation_source == "unknown") {
        st.warnings.push_back("preparation-unknown");
        break;
      }
  if (d.confirmation) {
    int covered = 0;
    for (int i : d.scoring_cells) {
      const ResidualCell& c = d.cells[i];
      if (std::isfinite(ds.confirmation->simulated[c.output][c.condition])) ++covered;
    }
    if (covered < d.num_cells) st.warnings.push_back("partial-confirmation");
  }
  if (d.chosen >= 0 && d.verdict != Verdict::kAgrees) {
    const Grid pred = PredictedSimulation(ds, d.chosen, d.candidates[d.chosen].theta);
    for (int o = 0; o < ds.num_outputs(); ++o)
      for (int c = 0; c < ds.num_conditions(); ++c)
        if (pred[o][c] < 0.0 && ds.baseline[o][c] > 0.0) {
          if (std::find(st.warnings.begin(), st.warnings.end(), "negative-prediction") ==
              st.warnings.end())
            st.warnings.push_back("negative-prediction");
        }
  }
  st.verdict = d.verdict;
  st.text = FormatVerdictText(ds, d);
  d.summary = st.text;
  return Status::Ok();
}

Result<Diagnosis> Diagnose(const Dataset& ds, const DiagnosisOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError(error);
  SOILBIN_RETURN_IF_ERROR(ds.Validate());
  // The errors-in-variables correction assumes one fingerprint run paired with a one-run
  // baseline (the covariance v/2 of section 2); averaged runs change it, which is not done yet.
  bool averaged = !ds.baseline_runs.empty();
  for (const auto& c : ds.candidates) averaged = averaged || c.fingerprint_seeds > 1;
  if (averaged && options.fingerprint_correlation < 1.0)
    return InvalidArgumentError(
        "a fingerprint correlation below 1 (the noisy-fingerprint correction) is not supported "
        "with "
        "averaged runs (--average-seeds, a candidate's seed_tables) yet");
  Diagnosis d;
  d.options = options;
  SOILBIN_RETURN_IF_ERROR(UncertaintyStage(ds, &d));
  SOILBIN_RETURN_IF_ERROR(FitStage(ds, &d));
  EvidenceStage(&d);
  GroupStage(ds, &d);
  SOILBIN_RETURN_IF_ERROR(VerdictStage(ds, &d));
  return d;
}

}  // namespace soilbin::diagnose
