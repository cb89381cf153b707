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

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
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
                             double theta_hat, double sigma, const DiagnosisOptions& o) {
  const bool half_normal = o.prior == ThetaPrior::kHalfNormal;
  const double tau = o.prior_scale;
  double hi = half_normal ? 8.0 * tau : tau;
  if (half_normal && std::isfinite(sigma)) hi = std::max(hi, theta_hat + 12.0 * sigma);
  // Steps resolve the likelihood's peak (σ/8) and the prior's bulk (1 % of its scale).
  double step_max = half_normal ? tau / 100.0 : tau / 2000.0;
  if (std::isfinite(sigma) && sigma > 0.0) step_max = std::min(step_max, sigma / 8.0);
  int n = static_cast<int>(std::ceil(hi / step_max));
  n = std::clamp(n, 2000, 200000);
  if (n % 2) ++n;
  const double h = hi / n;
  std::vector<double> l(n + 1);
  double lmax = -std::numeric_limits<double>::infinity();
  for (int i = 0; i <= n; ++i) {
    const double th = h * i;
    const double log_prior =
        half_normal ? std::log(2.0 / (tau * std::sqrt(2.0 * M_PI))) - th * th / (2.0 * tau * tau)
                    : -std::log(tau);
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
           const DiagnosisOptions& o) {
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
    fit.theta = std::max(0.0, fit.theta_u);
    fit.se = se_ls;
    fit.dchi2 = fit.F * fit.theta * fit.theta;
    const double half =
        std::sqrt((fit.theta - fit.theta_u) * (fit.theta - fit.theta_u) + o.profile_delta / fit.F);
    fit.ci_low = std::max(0.0, fit.theta_u - half);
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
      fit.theta = std::max(0.0, theta_ls);
      fit.se = std::numeric_limits<double>::infinity();
      fit.ci_low = 0.0;
      fit.ci_high = std::numeric_limits<double>::infinity();
    } else {
      fit.theta_u = (fit.b - 0.5 * sv / unit) / denom;
      fit.theta = std::max(0.0, fit.theta_u);
      // Sandwich SE of the estimating equation Σ f_i e_i(θ) + Σ v_i (θ/u − ½)/u = 0, whose
      // terms have variance f_i² V_i(θ) and whose slope is −denom.
      double meat = 0.0;
      const double uu = fit.theta_u / unit;
      for (std::size_t i = 0; i < f.size(); ++i)
        if (mask[i]) meat += f[i] * f[i] * std::max(0.0, 1.0 + v[i] * uu * (uu - 1.0));
      fit.se = std::sqrt(meat) / denom;
      const double half = std::sqrt((fit.theta - fit.theta_u) * (fit.theta - fit.theta_u) +
                                    o.profile_delta * fit.se * fit.se);
      fit.ci_low = std::max(0.0, fit.theta_u - half);
      fit.ci_high = fit.theta_u + half;
    }
    // The misfit the prediction at θ̂ removes, in plain Σ e².
    fit.profile_min = MisfitProfile(r, f, {}, fit.theta, unit, mask);
    fit.dchi2 = chi2_0 - fit.profile_min;
  }
  fit.log_bf = exact ? LogBayesFactor(fit.theta_u, fit.se, o.prior, o.prior_scale)
                     : LogBayesFactorNumeric(
                           [&](double th) { return Deviance(r, f, v, th, unit, mask, true); },
                           chi2_0, fit.theta, fit.se, o);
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

Result<Diagnosis> Diagnose(const Dataset& ds, const DiagnosisOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return InvalidArgumentError(error);
  SOILBIN_RETURN_IF_ERROR(ds.Validate());
  Diagnosis d;
  d.options = options;
  SOILBIN_ASSIGN_OR_RETURN(d.uncertainty, ComputeUncertainty(ds, options.uncertainty));

  // Residual map over every cell; the scoring cells are those every candidate covers.
  for (int o = 0; o < ds.num_outputs(); ++o)
    for (int c = 0; c < ds.num_conditions(); ++c) {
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
      for (const auto& cand : ds.candidates) all = all && std::isfinite(cand.simulated[o][c]);
      if (all) d.scoring_cells.push_back(static_cast<int>(d.cells.size()));
      d.cells.push_back(cell);
    }
  const int n_all = static_cast<int>(d.cells.size());
  d.chi2_baseline_p = stats::ChiSquareUpperTail(d.chi2_baseline, n_all);
  d.gate_passed = d.chi2_baseline_p > options.gate_alpha;
  d.num_cells = static_cast<int>(d.scoring_cells.size());
  d.screening = d.num_cells < n_all;
  const int K = static_cast<int>(ds.candidates.size());
  if (K > 0 && d.num_cells < 2)
    return DataError(fmt::format(
        "only {} (output, condition) cell(s) are covered by every fingerprint table; a diagnosis "
        "needs at least 2",
        d.num_cells));

  const std::vector<double> r = ResidualVector(d);
  for (double v : r) d.chi2_scoring += v * v;
  double noise_norm2 = 0.0;  // Σ 2 s²_DEM/SE²: one run's scatter, for the "below noise" flag.
  for (int i : d.scoring_cells) {
    const ResidualCell& c = d.cells[i];
    const double v_uncorrelated = 2.0 * c.s_dem * c.s_dem / (c.se * c.se);
    noise_norm2 += v_uncorrelated;
    d.fingerprint_noise.push_back((1.0 - options.fingerprint_correlation) * v_uncorrelated);
  }
  const std::vector<double>& v = d.fingerprint_noise;
  d.aicc_none = Aicc(d.chi2_scoring, 0, d.num_cells);
  std::vector<std::vector<double>> f(K);
  for (int k = 0; k < K; ++k) f[k] = FingerprintVector(ds, d, k);

  // Fit every candidate on all scoring cells.
  const std::vector<char> all_mask(d.num_cells, 1);
  std::vector<double> log_bf;
  for (int k = 0; k < K; ++k) {
    const Fit fit = FitOne(f[k], r, all_mask, v, 1.0, options);
    const Candidate& cand = ds.candidates[k];
    CandidateScore s;
    s.name = cand.name;
    s.num_cells = d.num_cells;
    s.fingerprint_norm = std::sqrt(fit.F);
    s.fingerprint_noise_norm = std::sqrt(noise_norm2);
    s.theta_unclipped = fit.theta_u;
    s.theta = fit.theta;
    s.theta_se = fit.se;
    s.profile_min = fit.profile_min;
    s.theta_ci_low = fit.ci_low;
    s.theta_ci_high = fit.ci_high;
    s.value = cand.StrengthToValue(s.theta);
    s.value_se = s.theta_se * std::abs(cand.ValuePerTheta());
    const double v1 = cand.StrengthToValue(s.theta_ci_low),
                 v2 = cand.StrengthToValue(s.theta_ci_high);
    s.value_ci_low = std::min(v1, v2);
    s.value_ci_high = std::max(v1, v2);
    s.delta_chi2 = fit.dchi2;
    s.chi2 = d.chi2_scoring - fit.dchi2;
    s.chi2_p = d.num_cells > 1 ? stats::ChiSquareUpperTail(s.chi2, d.num_cells - 1) : 1.0;
    s.share_explained = d.chi2_scoring > 0.0 ? fit.dchi2 / d.chi2_scoring : 0.0;
    s.p_boundary = BoundaryPValue(fit.dchi2);
    s.aicc = Aicc(s.chi2, 1, d.num_cells);
    s.log_bayes_factor = fit.log_bf;
    log_bf.push_back(fit.log_bf);
    d.candidates.push_back(s);
  }
  std::vector<double> post;
  if (K > 0) {
    Posteriors(log_bf, &d.posterior_none, &post);
  } else {
    d.posterior_none = 1.0;
  }
  for (int k = 0; k < K; ++k) d.candidates[k].posterior = post[k];

  // Identifiability: single-linkage groups over cos > threshold.
  d.similarity.assign(K, std::vector<double>(K, 1.0));
  for (int j = 0; j < K; ++j)
    for (int k = j + 1; k < K; ++k)
      d.similarity[j][k] = d.similarity[k][j] = CosineSimilarity(f[j], f[k]);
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
        if (group_of[m] < 0 && d.similarity[j][m] > options.similarity_threshold) {
          group_of[m] = group_of[k];
          stack.push_back(m);
        }
    }
    std::sort(g.members.begin(), g.members.end(), [&](int a, int b) { return post[a] > post[b]; });
    std::vector<std::string> names;
    for (int m : g.members) {
      names.push_back(ds.candidates[m].name);
      g.posterior += post[m];
    }
    g.name = fmt::format("{}", fmt::join(names, " | "));
    d.groups.push_back(std::move(g));
  }
  for (int k = 0; k < K; ++k) d.candidates[k].group = group_of[k];

  // The verdict.
  const int win = K > 0 ? WinningGroup(d.posterior_none, post, d.groups, nullptr) : -1;
  if (d.gate_passed) {
    d.verdict = Verdict::kAgrees;
  } else if (win < 0) {
    d.verdict = Verdict::kNoneExplains;
  } else {
    d.chosen_group = win;
    d.chosen = d.groups[win].members.front();
    d.verdict = d.groups[win].members.size() > 1 ? Verdict::kGroup : Verdict::kEffect;
  }

  // Leave one condition out: refit every candidate without it, predict it, and see whether the
  // winner changes.
  const std::string full_winner = win < 0 ? "none" : d.groups[win].name;
  double none_sum = 0.0;
  std::vector<double> loo_sum(K, 0.0);
  if (options.leave_one_out && K > 0) {
    std::vector<int> conds;
    for (int i : d.scoring_cells)
      if (std::find(conds.begin(), conds.end(), d.cells[i].condition) == conds.end())
        conds.push_back(d.cells[i].condition);
    for (int c : conds) {
      std::vector<char> mask(d.num_cells, 1);
      for (int i = 0; i < d.num_cells; ++i)
        if (d.cells[d.scoring_cells[i]].condition == c) mask[i] = 0;
      LooCondition l;
      l.condition = c;
      std::vector<double> lbf;
      for (int k = 0; k < K; ++k) {
        const Fit fit = FitOne(f[k], r, mask, v, 1.0, options);
        l.theta.push_back(fit.theta);
        lbf.push_back(fit.log_bf);
        for (int i = 0; i < d.num_cells; ++i)
          if (!mask[i]) loo_sum[k] += (r[i] - fit.theta * f[k][i]) * (r[i] - fit.theta * f[k][i]);
      }
      for (int i = 0; i < d.num_cells; ++i)
        if (!mask[i]) l.none_error += r[i] * r[i];
      none_sum += l.none_error;
      double pn;
      std::vector<double> pk;
      Posteriors(lbf, &pn, &pk);
      const int w = WinningGroup(pn, pk, d.groups, nullptr);
      l.winner = w < 0 ? "none" : d.groups[w].name;
      l.changes_winner = l.winner != full_winner;
      if (w >= 0)
        for (int m : d.groups[w].members) ++d.candidates[m].loo_wins;
      if (l.changes_winner) d.influential_conditions.push_back(c);
      d.loo.push_back(std::move(l));
    }
    d.loo_rms_none = std::sqrt(none_sum / d.num_cells);
    for (int k = 0; k < K; ++k) d.candidates[k].loo_rms = std::sqrt(loo_sum[k] / d.num_cells);
  }

  // Which candidates a screening pass should complete: by posterior until 95 % of the
  // candidates' mass, then whole groups.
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
      for (int m : d.groups[group_of[k]].members) lead[m] = 1;
    }
    for (int k = 0; k < K; ++k)
      if (lead[k]) d.leading.push_back(k);
  }

  for (int k = 0; k < K; ++k) {
    CandidateScore& s = d.candidates[k];
    if (d.verdict == Verdict::kAgrees) {
      s.verdict = "not needed";
    } else if (k == d.chosen) {
      s.verdict = "chosen";
    } else if (group_of[k] == d.chosen_group) {
      s.verdict = "indistinguishable";
    } else if (s.fingerprint_noise_norm > 0.0 && s.fingerprint_norm <= s.fingerprint_noise_norm) {
      s.verdict = "below DEM noise";
    } else if (s.theta <= 0.0) {
      s.verdict = "wrong sign";
    } else if (s.posterior < d.posterior_none) {
      s.verdict = "weaker than none";
    } else {
      s.verdict = "weaker";
    }
  }

  // Confirmation run and one secant correction.
  if (ds.confirmation && K > 0) {
    const Confirmation& conf = *ds.confirmation;
    const int k = ds.CandidateIndex(conf.candidate);
    const Candidate& cand = ds.candidates[k];
    ConfirmationCheck cc;
    cc.candidate = cand.name;
    cc.theta_run = (conf.value - cand.baseline_value) / cand.ValuePerTheta();
    if (!(cc.theta_run > 0.0))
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
      const double z_conf = (y_conf - c.measured) / c.se;
      cc.chi2_actual += z_conf * z_conf;
      const double pred = r[i] - cc.theta_run * f[k][i];
      cc.chi2_predicted += pred * pred;
      g[i] = (y_conf - c.baseline) / (cc.theta_run * c.se);
    }
    cc.agrees =
        std::abs(cc.chi2_actual - cc.chi2_predicted) <=
        std::max(options.confirm_tolerance_abs, options.confirm_tolerance_rel * cc.chi2_predicted);
    const Fit secant = FitOne(g, r, mask, v, cc.theta_run, options);
    cc.theta_corrected = secant.theta;
    cc.theta_corrected_se = secant.se;
    cc.theta_corrected_ci_low = secant.ci_low;
    cc.theta_corrected_ci_high = secant.ci_high;
    cc.value_corrected = cand.StrengthToValue(cc.theta_corrected);
    // Plain Σ e², comparable with chi2_actual of a rerun (one DEM run, whose scatter SE holds).
    cc.chi2_corrected_predicted = MisfitProfile(r, g, {}, cc.theta_corrected, cc.theta_run, mask);
    cc.rerun_recommended =
        !cc.agrees && std::abs(cc.theta_corrected - cc.theta_run) > 0.5 * cc.theta_corrected_se;
    d.confirmation = cc;
  }

  // The verdict in words.
  const auto pct = [](double p) { return fmt::format("{:.1f} %", 100.0 * p); };
  switch (d.verdict) {
    case Verdict::kAgrees:
      d.summary = fmt::format(
          "The baseline agrees with the measurements within their uncertainties (χ² = {:.1f} "
          "over {} cells, p = {:.3g} > {:g}): no effect is needed, and none is proposed.",
          d.chi2_baseline, n_all, d.chi2_baseline_p, options.gate_alpha);
      break;
    case Verdict::kNoneExplains:
      d.summary = fmt::format(
          "The baseline misses the measurements (χ² = {:.1f} over {} cells, p = {:.3g}), but no "
          "candidate explains the misfit better than 'none' (posterior of none {}). The missing "
          "physics is not among the candidates, or their fingerprints are too weak.",
          d.chi2_baseline, n_all, d.chi2_baseline_p, pct(d.posterior_none));
      break;
    case Verdict::kEffect:
    case Verdict::kGroup: {
      const CandidateScore& s = d.candidates[d.chosen];
      const Candidate& cand = ds.candidates[d.chosen];
      d.summary = fmt::format(
          "The baseline misses the measurements (χ² = {:.1f} over {} cells, p = {:.3g}). {} "
          "(posterior {}, none {}): strength θ = {:.3g} ± {:.2g} of the reference, i.e. {} = "
          "{:.4g}{} (95 % interval {:.4g}–{:.4g}); it removes {} of the misfit.",
          d.chi2_baseline, n_all, d.chi2_baseline_p,
          d.verdict == Verdict::kGroup
              ? fmt::format("The missing effect is one of the group [{}], which these outputs "
                            "cannot tell apart; its strongest member is {}",
                            d.groups[d.chosen_group].name, s.name)
              : fmt::format("The missing effect is most probably {}", s.name),
          pct(d.verdict == Verdict::kGroup ? d.groups[d.chosen_group].posterior : s.posterior),
          pct(d.posterior_none), s.theta, s.theta_se, cand.parameter, s.value,
          cand.unit.empty() || cand.unit == "-" ? "" : " " + cand.unit, s.value_ci_low,
          s.value_ci_high, pct(s.share_explained));
      if (s.chi2_p < options.gate_alpha)
        d.summary += fmt::format(
            " The misfit left (χ² = {:.1f}, p = {:.3g}) is still beyond the uncertainties: a "
            "second effect may be missing.",
            s.chi2, s.chi2_p);
      if (!d.influential_conditions.empty())
        d.summary += fmt::format(" Leaving out {} condition(s) changes the winner: check them.",
                                 d.influential_conditions.size());
      break;
    }
  }
  if (d.confirmation) {
    int covered = 0;
    for (int i : d.scoring_cells) {
      const ResidualCell& c = d.cells[i];
      if (std::isfinite(ds.confirmation->simulated[c.output][c.condition])) ++covered;
    }
    if (covered < d.num_cells)
      d.summary += fmt::format(
          " The confirmation rerun covers {} of the {} scored cells (the others failed or were "
          "not run): its χ² compares on those only, and the 'confirmed' stage is over fewer "
          "conditions than the baseline's.",
          covered, d.num_cells);
  }
  if (d.chosen >= 0) {
    const Grid pred = PredictedSimulation(ds, d.chosen, d.candidates[d.chosen].theta);
    int negative = 0;
    for (int o = 0; o < ds.num_outputs(); ++o)
      for (int c = 0; c < ds.num_conditions(); ++c)
        if (pred[o][c] < 0.0 && ds.baseline[o][c] > 0.0) ++negative;
    if (negative > 0)
      d.summary += fmt::format(
          " The linear prediction at θ̂ is negative in {} cell(s), which a draft or an area "
          "cannot be: the response is not linear that far from the runs; trust the rerun, not "
          "the prediction.",
          negative);
  }
  std::vector<std::string> weak;
  for (const auto& s : d.candidates)
    if (s.verdict == "below DEM noise") weak.push_back(s.name);
  if (!weak.empty())
    d.summary += weak.size() == 1
                     ? fmt::format(
                           " The fingerprint of {} is no larger than its own DEM noise: rerun it "
                           "at a higher reference strength before ruling it out.",
                           weak[0])
                     : fmt::format(
                           " The fingerprints of {} are no larger than their own DEM noise: rerun "
                           "them at a higher reference strength before ruling them out.",
                           fmt::join(weak, ", "));
  if (d.screening)
    d.summary += fmt::format(" Screening: scored on {} of {} cells.", d.num_cells, n_all);
  return d;
}

}  // namespace soilbin::diagnose
