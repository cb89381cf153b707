// The narrow-tine models of tine_model.h. Every equation is in the header comment.
#include "soilbin/tine/tine_model.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>

#include "soilbin/core/numbers.h"

namespace soilbin::tine {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double Cot(double x) { return std::cos(x) / std::sin(x); }

// Minimum of f over [lo, hi]: a grid of `n` points, then golden-section search in the bracket
// around the best grid point. f may be +inf where infeasible.
double MinimizeScalar(const std::function<double(double)>& f, double lo, double hi, int n,
                      double* arg_min) {
  int best = 0;
  double best_value = kInf;
  for (int i = 0; i <= n; ++i) {
    const double x = lo + (hi - lo) * i / n;
    const double v = f(x);
    if (v < best_value) {
      best_value = v;
      best = i;
    }
  }
  double a = lo + (hi - lo) * std::max(0, best - 1) / n;
  double b = lo + (hi - lo) * std::min(n, best + 1) / n;
  double x_best = lo + (hi - lo) * best / n;
  if (std::isfinite(best_value)) {
    const double g = (std::sqrt(5.0) - 1.0) / 2.0;
    double c = b - g * (b - a), d = a + g * (b - a);
    double fc = f(c), fd = f(d);
    for (int it = 0; it < 60 && b - a > 1e-12 * (1.0 + std::abs(a)); ++it) {
      if (fc < fd) {
        b = d;
        d = c;
        fd = fc;
        c = b - g * (b - a);
        fc = f(c);
      } else {
        a = c;
        c = d;
        fc = fd;
        d = a + g * (b - a);
        fd = f(d);
      }
    }
    const double x = 0.5 * (a + b);
    const double v = f(x);
    if (v < best_value) {
      best_value = v;
      x_best = x;
    }
  }
  *arg_min = x_best;
  return best_value;
}

// ∫_0^z p(s) w ds of the lateral zone (the antiderivative F of the header).
double LateralAntiderivative(const SoilProperties& soil, const TineGeometry& tool, double z) {
  const double kq = LateralKq(soil.friction_angle_deg);
  const double kc = LateralKc(soil.friction_angle_deg);
  return tool.width *
         (kq * (0.5 * soil.unit_weight * z * z + soil.surcharge * z) + soil.cohesion * kc * z);
}

CrescentForce CrescentAt(const SoilProperties& soil, const TineGeometry& tool, double depth,
                         double speed, const TineOptions& options, double beta) {
  CrescentForce out;
  out.factors = FactorsAt(soil, tool, options.model, depth, beta);
  if (!out.factors.feasible) {
    out.draft = kInf;
    return out;
  }
  const WedgeFactors& f = out.factors;
  const double alpha = tool.rake_angle_deg * kRadPerDeg;
  const double delta = soil.tool_friction_angle_deg * kRadPerDeg;
  const double w = tool.width, d = depth;
  const double dyn = options.inertia_factor * soil.unit_weight * speed * speed / kGravity;
  double p_weight, p_cohesion, p_surcharge, p_adhesion, p_inertia;
  if (options.model == FailureModel::kMcKyesAli) {
    p_weight = w * soil.unit_weight * d * d * f.n_gamma;
    p_cohesion = w * soil.cohesion * d * f.n_c;
    p_surcharge = w * soil.surcharge * d * f.n_q;
    p_adhesion = w * soil.adhesion * d * f.n_ca;
    p_inertia = w * dyn * d * f.n_a;
  } else {
    p_weight = f.effective_width * soil.unit_weight * d * d * f.n_gamma;
    p_cohesion = f.effective_width * soil.cohesion * d * f.n_c;
    p_surcharge = f.effective_width * soil.surcharge * d * f.n_q;
    p_adhesion = w * soil.adhesion * d * f.n_ca;
    p_inertia = (w + 0.6 * d) * dyn * d * f.n_a;
  }
  const double s = std::sin(alpha + delta), c = std::cos(alpha + delta);
  out.force = p_weight + p_cohesion + p_surcharge + p_adhesion + p_inertia;
  out.draft = out.force * s;
  out.vertical = out.force * c;
  out.draft_weight = p_weight * s;
  out.draft_cohesion = p_cohesion * s;
  out.draft_surcharge = p_surcharge * s;
  out.draft_adhesion = p_adhesion * s;
  out.draft_inertia = p_inertia * s;
  return out;
}

}  // namespace

const char* ToString(FailureModel model) {
  switch (model) {
    case FailureModel::kGodwinSpoor:
      return "godwin-spoor";
    case FailureModel::kMcKyesAli:
      return "mckyes-ali";
  }
  return "?";
}

Result<FailureModel> FailureModelFromString(std::string_view s) {
  if (s == "godwin-spoor") return FailureModel::kGodwinSpoor;
  if (s == "mckyes-ali") return FailureModel::kMcKyesAli;
  return InvalidArgumentError(
      fmt::format("unknown tine model '{}' (expected godwin-spoor or mckyes-ali)", s));
}

bool SoilProperties::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (!(unit_weight > 0 && std::isfinite(unit_weight)))
    return fail(fmt::format("unit weight must be > 0 N/m³, got {}", unit_weight));
  if (!(cohesion >= 0 && std::isfinite(cohesion)))
    return fail(fmt::format("cohesion must be >= 0 Pa, got {}", cohesion));
  if (!(adhesion >= 0 && std::isfinite(adhesion)))
    return fail(fmt::format("adhesion must be >= 0 Pa, got {}", adhesion));
  if (!(surcharge >= 0 && std::isfinite(surcharge)))
    return fail(fmt::format("surcharge must be >= 0 Pa, got {}", surcharge));
  if (!(friction_angle_deg >= 0 && friction_angle_deg <= 50))
    return fail(
        fmt::format("internal friction angle must be in [0, 50] deg, got {}", friction_angle_deg));
  if (!(tool_friction_angle_deg >= 0 && tool_friction_angle_deg <= 45))
    return fail(fmt::format("soil-tool friction angle must be in [0, 45] deg, got {}",
                            tool_friction_angle_deg));
  return true;
}

bool TineGeometry::IsValid(std::string* error) const {
  if (!(width > 0 && std::isfinite(width))) {
    if (error) *error = fmt::format("tool width must be > 0 m, got {}", width);
    return false;
  }
  if (!(rake_angle_deg >= 5 && rake_angle_deg <= 90)) {
    if (error) *error = fmt::format("rake angle must be in [5, 90] deg, got {}", rake_angle_deg);
    return false;
  }
  return true;
}

bool TineOptions::IsValid(std::string* error) const {
  if (!(inertia_factor >= 0 && std::isfinite(inertia_factor))) {
    if (error) *error = fmt::format("inertia factor must be >= 0, got {}", inertia_factor);
    return false;
  }
  if (!(lateral_share >= 0 && lateral_share <= 1)) {
    if (error) *error = fmt::format("lateral share must be in [0, 1], got {}", lateral_share);
    return false;
  }
  return true;
}

WedgeFactors FactorsAt(const SoilProperties& soil, const TineGeometry& tool, FailureModel model,
                       double depth, double beta) {
  WedgeFactors f;
  f.beta = beta;
  const double alpha = tool.rake_angle_deg * kRadPerDeg;
  const double phi = soil.friction_angle_deg * kRadPerDeg;
  const double delta = soil.tool_friction_angle_deg * kRadPerDeg;
  const double cot_a = Cot(alpha), cot_b = Cot(beta), cot_bp = Cot(beta + phi);
  const double denom = std::cos(alpha + delta) + std::sin(alpha + delta) * cot_bp;
  if (!(denom > 1e-9) || !(beta + phi < std::numbers::pi)) return f;
  f.feasible = true;
  const double ng0 = (cot_a + cot_b) / (2.0 * denom);
  const double nc0 = (1.0 + cot_b * cot_bp) / denom;
  const double nq0 = (cot_a + cot_b) / denom;
  f.n_ca = (1.0 - cot_a * cot_bp) / denom;
  const double na0 = (std::tan(beta) + cot_bp) / (denom * (1.0 + std::tan(beta) * cot_a));
  const double m = cot_a + cot_b;
  f.rupture_distance = depth * m;
  f.side_angle = std::acos(std::clamp(cot_a / m, 0.0, 1.0));
  if (model == FailureModel::kMcKyesAli) {
    const double side = f.rupture_distance / tool.width * std::sin(f.side_angle);
    f.n_gamma = ng0 * (1.0 + 2.0 / 3.0 * side);
    f.n_c = nc0 * (1.0 + side);
    f.n_q = nq0 * (1.0 + side);
    f.n_a = na0 * (1.0 + side);
    f.effective_width = tool.width;
  } else {
    f.n_gamma = ng0;
    f.n_c = nc0;
    f.n_q = nq0;
    f.n_a = na0;
    f.effective_width = tool.width + depth * (m - (m - 1.0) / 3.0);
  }
  return f;
}

CrescentForce SolveCrescent(const SoilProperties& soil, const TineGeometry& tool, double depth,
                            double speed, const TineOptions& options) {
  if (depth <= 0) {
    CrescentForce zero;
    zero.factors = FactorsAt(soil, tool, options.model, 0.0, std::numbers::pi / 4);
    return zero;
  }
  double beta = 0.0;
  MinimizeScalar([&](double b) { return CrescentAt(soil, tool, depth, speed, options, b).draft; },
                 0.5 * kRadPerDeg, 89.5 * kRadPerDeg, 89, &beta);
  return CrescentAt(soil, tool, depth, speed, options, beta);
}

double LateralKc(double friction_angle_deg) {
  const double phi = friction_angle_deg * kRadPerDeg;
  const double tp = std::tan(phi);
  double nc;
  if (phi < 1e-6) {
    nc = std::numbers::pi + 2.0;
  } else {
    const double t = std::tan(std::numbers::pi / 4 + phi / 2);
    const double nq = std::exp(std::numbers::pi * tp) * t * t;
    nc = (nq - 1.0) / tp;
  }
  return nc * (1.58 + 4.09 * tp * tp * tp * tp);
}

double LateralKq(double friction_angle_deg) {
  const double phi = friction_angle_deg * kRadPerDeg;
  return LateralKc(friction_angle_deg) * (1.0 - std::sin(phi)) * std::tan(phi);
}

double CriticalDepth(const SoilProperties& soil, const TineGeometry& tool, double speed,
                     const TineOptions& options, double max_depth) {
  // d_c minimises H_crescent(z) − F(z): the total force at any depth d ≥ z is that plus F(d).
  auto g = [&](double z) {
    return SolveCrescent(soil, tool, z, speed, options).draft -
           LateralAntiderivative(soil, tool, z);
  };
  double z = 0.0;
  MinimizeScalar(g, 0.0, max_depth, 100, &z);
  if (z >= max_depth * (1.0 - 1e-9)) return kInf;
  return z;
}

Result<TinePrediction> PredictTine(const SoilProperties& soil, const TineGeometry& tool,
                                   double depth, double speed, const TineOptions& options) {
  std::string why;
  if (!soil.IsValid(&why)) return InvalidArgumentError("soil: " + why);
  if (!tool.IsValid(&why)) return InvalidArgumentError("tool: " + why);
  if (!options.IsValid(&why)) return InvalidArgumentError("options: " + why);
  if (!(depth >= 0 && std::isfinite(depth)))
    return InvalidArgumentError(fmt::format("depth must be >= 0 m, got {}", depth));
  if (!(speed >= 0 && std::isfinite(speed)))
    return InvalidArgumentError(fmt::format("speed must be >= 0 m/s, got {}", speed));

  TinePrediction out;
  out.rupture_height = depth;
  if (depth == 0) {
    out.critical_depth = kInf;
    return out;
  }
  const double lambda = options.lateral_share;
  const double d_c =
      lambda > 0 ? CriticalDepth(soil, tool, speed, options, std::max(2.0, 4 * depth)) : kInf;
  out.critical_depth = d_c;
  const CrescentForce full = SolveCrescent(soil, tool, depth, speed, options);
  const bool lateral = lambda > 0 && d_c < depth;
  const CrescentForce top = lateral ? SolveCrescent(soil, tool, d_c, speed, options) : full;
  const double h_lat =
      lateral ? LateralAntiderivative(soil, tool, depth) - LateralAntiderivative(soil, tool, d_c)
              : 0.0;
  const double wl = lateral ? lambda : 0.0, wf = 1.0 - wl;
  auto mix = [&](double a, double b) { return wf * a + wl * b; };
  out.draft = mix(full.draft, top.draft + h_lat);
  out.vertical = mix(full.vertical, top.vertical);
  out.draft_weight = mix(full.draft_weight, top.draft_weight);
  out.draft_cohesion = mix(full.draft_cohesion, top.draft_cohesion);
  out.draft_surcharge = mix(full.draft_surcharge, top.draft_surcharge);
  out.draft_adhesion = mix(full.draft_adhesion, top.draft_adhesion);
  out.draft_inertia = mix(full.draft_inertia, top.draft_inertia);
  out.draft_lateral = wl * h_lat;

  // Crescent geometry: spread s = r_c sin ρ beyond each side, area w d + s d_c.
  auto geometry = [&](const CrescentForce& c, double crescent_depth, double* width, double* area) {
    const double s = c.factors.rupture_distance * std::sin(c.factors.side_angle);
    *width = tool.width + 2.0 * s;
    *area = tool.width * depth + s * crescent_depth;
  };
  double w_full, a_full, w_top, a_top;
  geometry(full, depth, &w_full, &a_full);
  geometry(top, lateral ? d_c : depth, &w_top, &a_top);
  out.rupture_width = mix(w_full, w_top);
  out.rupture_area = mix(a_full, a_top);
  out.crescent_depth = mix(depth, lateral ? d_c : depth);
  const CrescentForce& shown = wl >= 0.5 ? top : full;
  out.failure_angle_deg = shown.factors.beta / kRadPerDeg;
  out.rupture_distance = shown.factors.rupture_distance;
  return out;
}

}  // namespace soilbin::tine
