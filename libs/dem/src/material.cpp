#include "soilbin/dem/material.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "soilbin/core/strings.h"

namespace soilbin::dem {

const char* ToString(DampingCalibration c) {
  switch (c) {
    case DampingCalibration::kEdem:
      return "edem";
    case DampingCalibration::kExact:
      return "exact";
  }
  return "?";
}

Result<DampingCalibration> DampingCalibrationFromString(std::string_view s) {
  if (s == "edem") return DampingCalibration::kEdem;
  if (s == "exact") return DampingCalibration::kExact;
  return InvalidArgumentError(fmt::format("damping calibration '{}': expected edem or exact", s));
}

Result<int> MaterialTable::AddMaterial(const Material& m) {
  if (m.name.empty()) return InvalidArgumentError("material without a name");
  for (const Material& o : materials_) {
    if (o.name == m.name) return InvalidArgumentError("material '" + m.name + "' defined twice");
  }
  if (!(m.density > 0) || !(m.shear_modulus > 0) || !(m.poisson_ratio >= 0) ||
      !(m.poisson_ratio < 0.5)) {
    return InvalidArgumentError(fmt::format(
        "material '{}': need density > 0, shear_modulus > 0, 0 <= poisson_ratio < 0.5 (got {}, "
        "{}, {})",
        m.name, m.density, m.shear_modulus, m.poisson_ratio));
  }
  const int n = num_materials();
  std::vector<PairProperties> pairs((n + 1) * (n + 1));
  std::vector<bool> set((n + 1) * (n + 1), false);
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      pairs[a * (n + 1) + b] = pairs_[a * n + b];
      set[a * (n + 1) + b] = pair_set_[a * n + b];
    }
  }
  materials_.push_back(m);
  pairs_ = std::move(pairs);
  pair_set_ = std::move(set);
  finalized_ = false;
  return n;
}

Result<int> MaterialTable::IndexOf(std::string_view name) const {
  for (int i = 0; i < num_materials(); ++i) {
    if (materials_[i].name == name) return i;
  }
  return NotFoundError(fmt::format("no material named '{}'", name));
}

Status MaterialTable::SetPair(int a, int b, const PairProperties& p) {
  const int n = num_materials();
  if (a < 0 || b < 0 || a >= n || b >= n) return InvalidArgumentError("pair of unknown materials");
  const std::string what = materials_[a].name + "-" + materials_[b].name;
  if (!(p.restitution > 0) || !(p.restitution <= 1)) {
    return InvalidArgumentError(
        fmt::format("pair {}: restitution {} outside (0, 1]", what, p.restitution));
  }
  if (!(p.friction >= 0) || !(p.rolling_friction >= 0)) {
    return InvalidArgumentError(fmt::format("pair {}: friction coefficients must be >= 0", what));
  }
  pairs_[a * n + b] = p;
  pairs_[b * n + a] = p;
  pair_set_[a * n + b] = pair_set_[b * n + a] = true;
  finalized_ = false;
  return Status::Ok();
}

Status ResolveEffectParameters(const ContactEffect& effect,
                               const std::vector<std::pair<std::string, double>>& given,
                               double* out) {
  const EffectInfo& info = effect.info();
  for (std::size_t k = 0; k < info.parameters.size(); ++k)
    out[k] = info.parameters[k].default_value;
  for (const auto& [name, value] : given) {
    std::size_t k = 0;
    while (k < info.parameters.size() && info.parameters[k].name != name) ++k;
    if (k == info.parameters.size()) {
      std::string known;
      for (const auto& p : info.parameters) known += (known.empty() ? "" : ", ") + p.name;
      return InvalidArgumentError(
          fmt::format("effect '{}': unknown parameter '{}' (known: {})", info.name, name, known));
    }
    const EffectParameterInfo& p = info.parameters[k];
    if (!(value >= p.min_value && value <= p.max_value)) {
      return InvalidArgumentError(fmt::format("effect '{}': {} = {} {} outside [{}, {}]", info.name,
                                              name, value, p.unit, p.min_value, p.max_value));
    }
    out[k] = value;
  }
  return effect.Validate(out);
}

Status MaterialTable::Finalize(DampingCalibration calibration) {
  const int n = num_materials();
  if (n == 0) return InvalidArgumentError("no materials");
  models_.assign(n * n, PairModel{});
  active_effects_.clear();
  const EffectCatalogue& catalogue = EffectCatalogue::Get();
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      if (!pair_set_[a * n + b]) {
        return InvalidArgumentError(fmt::format("no contact properties for the pair {}-{}",
                                                materials_[a].name, materials_[b].name));
      }
      const Material& ma = materials_[a];
      const Material& mb = materials_[b];
      const PairProperties& pp = pairs_[a * n + b];
      PairModel& m = models_[a * n + b];
      const double nua = ma.poisson_ratio, nub = mb.poisson_ratio;
      m.e_star =
          1.0 / ((1 - nua * nua) / ma.YoungsModulus() + (1 - nub * nub) / mb.YoungsModulus());
      m.g_star = 1.0 / ((2 - nua) / ma.shear_modulus + (2 - nub) / mb.shear_modulus);
      m.damping = calibration == DampingCalibration::kEdem ? EdemDampingCoefficient(pp.restitution)
                                                           : DampingForRestitution(pp.restitution);
      m.friction = pp.friction;
      m.rolling_friction = pp.rolling_friction;
      if (static_cast<int>(pp.effects.size()) > kMaxEffectsPerPair) {
        return InvalidArgumentError(
            fmt::format("pair {}-{}: more than {} effects", ma.name, mb.name, kMaxEffectsPerPair));
      }
      // Normal laws first, then the rest in the order of the catalogue (a fixed order).
      std::vector<int> order;
      for (const EffectSetting& s : pp.effects) {
        const int idx = catalogue.IndexOf(s.name);
        if (idx < 0) {
          return InvalidArgumentError(
              fmt::format("pair {}-{}: unknown effect '{}' (soilbin-dem effects lists them)",
                          ma.name, mb.name, s.name));
        }
        if (std::find(order.begin(), order.end(), idx) != order.end()) {
          return InvalidArgumentError(
              fmt::format("pair {}-{}: effect '{}' enabled twice", ma.name, mb.name, s.name));
        }
        order.push_back(idx);
      }
      std::sort(order.begin(), order.end(), [&](int x, int y) {
        const bool nx = catalogue.effects()[x]->info().stage == EffectStage::kNormalLaw;
        const bool ny = catalogue.effects()[y]->info().stage == EffectStage::kNormalLaw;
        if (nx != ny) return nx;
        return x < y;
      });
      int state_offset = 0;
      int normal_laws = 0;
      bool has_normal_law = false;
      for (int idx : order)
        has_normal_law |= catalogue.effects()[idx]->info().stage == EffectStage::kNormalLaw;
      for (int idx : order) {
        const ContactEffect* e = catalogue.effects()[idx].get();
        const EffectSetting* setting = nullptr;
        for (const EffectSetting& s : pp.effects) {
          if (s.name == e->info().name) setting = &s;
        }
        std::vector<std::pair<std::string, double>> given = setting->given;
        // Rolling-resistance effects default their coefficient to the pair's rolling friction.
        bool has_coefficient = false;
        for (const auto& g : given) has_coefficient |= g.first == "coefficient";
        for (const auto& pinfo : e->info().parameters) {
          if (pinfo.name == "coefficient" && !has_coefficient) {
            given.emplace_back("coefficient", pp.rolling_friction);
          }
        }
        EffectBinding& bnd = m.effects[m.num_effects++];
        bnd.effect = e;
        bnd.kernel =
            e->info().name == "rolling_epsd" ? EffectKernel::kRollingEpsd : EffectKernel::kVirtual;
        bnd.catalogue_index = idx;
        bnd.state_offset = state_offset;
        state_offset += e->info().state_size;
        if (state_offset > kMaxEffectState) {
          return InvalidArgumentError(fmt::format(
              "pair {}-{}: the enabled effects need more than {} doubles of contact state", ma.name,
              mb.name, kMaxEffectState));
        }
        Status st = ResolveEffectParameters(*e, given, bnd.params.data());
        // The Hertz stiffness E* resists an effect's pull only when no normal law replaces it.
        if (st.ok() && !has_normal_law) st = e->CheckStiffness(bnd.params.data(), m.e_star);
        if (!st.ok()) return st.WithContext(fmt::format("pair {}-{}", ma.name, mb.name));
        if (e->info().stage == EffectStage::kNormalLaw) ++normal_laws;
        if (std::find(active_effects_.begin(), active_effects_.end(), idx) ==
            active_effects_.end()) {
          active_effects_.push_back(idx);
        }
      }
      if (normal_laws > 1) {
        return InvalidArgumentError(
            fmt::format("pair {}-{}: more than one normal-law effect enabled", ma.name, mb.name));
      }
      m.has_normal_law = normal_laws == 1;
    }
  }
  std::sort(active_effects_.begin(), active_effects_.end());
  finalized_ = true;
  return Status::Ok();
}

std::string MaterialTable::CanonicalText() const {
  std::string s;
  for (const Material& m : materials_) {
    s +=
        fmt::format("material {} {} {} {}\n", m.name, FormatDoubleRoundTrip(m.density),
                    FormatDoubleRoundTrip(m.shear_modulus), FormatDoubleRoundTrip(m.poisson_ratio));
  }
  const int n = num_materials();
  for (int a = 0; a < n; ++a) {
    for (int b = a; b < n; ++b) {
      if (!pair_set_[a * n + b]) continue;
      const PairProperties& p = pairs_[a * n + b];
      s += fmt::format("pair {} {} {} {} {}\n", materials_[a].name, materials_[b].name,
                       FormatDoubleRoundTrip(p.restitution), FormatDoubleRoundTrip(p.friction),
                       FormatDoubleRoundTrip(p.rolling_friction));
      for (const EffectSetting& e : p.effects) {
        s += " effect " + e.name;
        for (const auto& [k, v] : e.given) s += " " + k + "=" + FormatDoubleRoundTrip(v);
        s += "\n";
      }
    }
  }
  return s;
}

double EdemDampingCoefficient(double e) {
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return 2.0 * std::sqrt(5.0 / 6.0) * std::fabs(l) /
         std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

// Dimensionless Hertz impact: x'' = -x^1.5 - c sqrt(1.5) x^0.25 x', x(0) = 0, x'(0) = 1 (m* = 1,
// k = 4/3 E* sqrt(R*) = 1, so S_n = 1.5 x^0.5). RK4 in the variable s = time; the contact ends
// when x returns to 0; the restitution is -x'(end).
double RestitutionForDamping(double c) {
  const double g = c * std::sqrt(1.5);
  auto acc = [g](double x, double v) {
    const double xp = std::max(x, 0.0);
    return -xp * std::sqrt(xp) - g * std::sqrt(std::sqrt(xp)) * v;
  };
  double x = 0, v = 1;
  const double h = 2e-4;  // The contact lasts about 3.2 time units.
  for (int it = 0; it < 1000000; ++it) {
    const double k1x = v, k1v = acc(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
    const double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (xn <= 0.0 && it > 0) {
      // Linear interpolation of the exit velocity at x = 0.
      const double f = x / (x - xn);
      return -(v + f * (vn - v));
    }
    if (vn >= 0 && xn > 0 && v < 0 && std::fabs(vn) < 1e-12) return 0.0;
    x = xn;
    v = vn;
    if (it > 10 && v > -1e-9 && v <= 0 && x > 0 && acc(x, v) >= 0) return 0.0;  // Stuck.
  }
  return 0.0;
}

double DampingForRestitution(double e) {
  if (e >= 1.0) return 0.0;
  double lo = 0.0, hi = 1.0;
  while (RestitutionForDamping(hi) > e && hi < 1e3) hi *= 2.0;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (RestitutionForDamping(mid) > e) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

double RayleighTimeStep(double radius, const Material& m) {
  return std::numbers::pi * radius * std::sqrt(m.density / m.shear_modulus) /
         (0.1631 * m.poisson_ratio + 0.8766);
}

}  // namespace soilbin::dem
