// EEPA, the Edinburgh elasto-plastic adhesion model (Morrissey 2013; Thakur et al. 2014), as a
// normal law replacing Hertz. With delta the overlap, n the slope exponent, chi the tensile
// exponent, lambda_p the contact plasticity ratio, f0 the constant pull-off force (<= 0) and
// Delta-gamma the surface energy:
//   K1 = 4/3 E* sqrt(R*)                          (virgin loading, Hertz for n = 3/2)
//   K2 = K1 / (1 - lambda_p)                      (unloading / reloading)
//   delta_p = lambda_p^(1/n) delta_max            (plastic overlap; the unloading branch through
//                                                  the largest overlap reached meets 0 there)
//   F_adh = 3/2 pi Delta-gamma a,  a = sqrt(R* delta_max)   (adhesion grows with the contact
//                                                  patch flattened at the largest load)
//   delta_min^n = delta_p^n - F_adh / K2          (where unloading reaches f_min = f0 - F_adh;
//                                                  if that is <= 0 the adhesive branch is taken
//                                                  through (delta_p, f_min) instead)
//   k_adh = F_adh / delta_min^chi
//   f_hys = K1 delta^n                            if delta >= delta_max (loading; delta_max grows)
//         = max(K2 (delta^n - delta_p^n), -k_adh delta^chi)   otherwise (unloading/adhesive)
//   F_n = f0 + f_hys.
// Damping and tangential stiffness use the loading slope S_n = n K1 delta^(n-1) and
// S_t = lambda_t S_n (lambda_t the tangential stiffness multiplier).
// Energy: power_in = F_n (-v_n); stored = f0 delta + the elastic energy of the unloading branch
// above delta_p, K2 [(delta^(n+1) - delta_p^(n+1))/(n+1) - delta_p^n (delta - delta_p)].
// State: delta_max (one double), kept while the contact lasts.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "effects/builtin_effects.h"

namespace soilbin::dem::internal {
namespace {

// The parameters, in the order of p[] (and of `soilbin-dem effects`).
enum Param {
  kConstantPullOffForce,
  kSurfaceEnergy,
  kContactPlasticityRatio,
  kSlopeExponent,
  kTensileExponent,
  kTangentialStiffnessMultiplier,
  kNumParams
};
constexpr EffectParameterSpec kParams[] = {
    {"constant_pull_off_force", "N", -10.0, 0.0, 0.0, "f0, the constant adhesive force"},
    {"surface_energy", "J/m2", 0.0, 1e3, 0.0, "Delta-gamma, sets F_adh = 3/2 pi dgamma a"},
    {"contact_plasticity_ratio", "-", 0.0, 0.99, 0.5, "lambda_p = 1 - K1/K2"},
    {"slope_exponent", "-", 1.0, 3.0, 1.5, "n, exponent of the loading/unloading branches"},
    {"tensile_exponent", "-", 1.0, 3.0, 1.5, "chi, exponent of the adhesive branch"},
    {"tangential_stiffness_multiplier", "-", 0.0, 10.0, 2.0 / 3.0, "lambda_t = S_t / S_n"},
};
// The per-contact state, in the order of state[].
enum State { kDeltaMax, kNumState };

class Eepa final : public ContactEffect {
 public:
  Eepa() {
    info_.name = "eepa";
    info_.title = "Edinburgh elasto-plastic adhesion (EEPA)";
    info_.description =
        "Hysteretic normal law: loading K1 delta^n, unloading K2 (delta^n - delta_p^n), adhesive "
        "branch down to f0 - 3/2 pi dgamma a, constant pull-off f0.";
    info_.reference =
        "Thakur, Morrissey, Sun, Chen, Ooi (2014) Micromechanical analysis of cohesive granular "
        "materials using the discrete element method with an adhesive elasto-plastic contact "
        "model, Granular Matter 16:383-400; Morrissey (2013) PhD thesis, Univ. of Edinburgh";
    info_.stage = EffectStage::kNormalLaw;
    info_.strength_parameter = "surface_energy";
    info_.state_size = StateSize<kNumState>();
    info_.parameters = ParameterList<kNumParams>(kParams);
    // Thakur, Ooi & Ahmadian (2016): the pull-off force scales with the contact area (s^2), the
    // surface energy with s (F_adh = 3/2 pi dgamma sqrt(R* delta_max) ~ dgamma s); K1 comes from
    // E* and sqrt(R*), which for n = 3/2 already gives K1 delta^n ~ s^2.
    info_.size_exponents = {{"constant_pull_off_force", 2.0}, {"surface_energy", 1.0}};
  }

  Status CheckCoarseGraining(const double* p) const override {
    if (std::fabs(p[kSlopeExponent] - 1.5) > 1e-12) {
      return InvalidArgumentError(
          "eepa: slope_exponent " + std::to_string(p[kSlopeExponent]) +
          " is not scale-invariant: K1 = 4/3 E* sqrt(R*) makes K1 delta^n scale as s^(n + 1/2), "
          "not s^2, unless n = 1.5 (a linear EEPA needs its own stiffness to coarse-grain)");
    }
    return Status::Ok();
  }
  const EffectInfo& info() const override { return info_; }

  void Apply(const ContactFrame& f, const double* p, double* state, ContactTerms* terms,
             EffectEnergy* energy) const override {
    const double f0 = p[kConstantPullOffForce], dgamma = p[kSurfaceEnergy],
                 lambda_p = p[kContactPlasticityRatio], n = p[kSlopeExponent],
                 chi = p[kTensileExponent], lt = p[kTangentialStiffnessMultiplier];
    const double delta = f.overlap;
    const double k1 = (4.0 / 3.0) * f.e_star * std::sqrt(f.r_eff);
    const double k2 = k1 / (1.0 - lambda_p);
    const double dn = std::pow(delta, n);
    double& delta_max = state[kDeltaMax];
    double f_hys;
    double dp = 0.0, dpn = 0.0;
    if (delta >= delta_max) {
      delta_max = delta;
      f_hys = k1 * dn;
      dpn = lambda_p * dn;
      dp = std::pow(dpn, 1.0 / n);
    } else {
      dpn = lambda_p * std::pow(delta_max, n);
      dp = std::pow(dpn, 1.0 / n);
      const double f_unload = k2 * (dn - dpn);
      double f_adh_branch = 0.0;
      const double f_adh = 1.5 * std::numbers::pi * dgamma * std::sqrt(f.r_eff * delta_max);
      if (f_adh > 0.0) {
        const double dmin_n = dpn - f_adh / k2;
        const double dmin = dmin_n > 0.0 ? std::pow(dmin_n, 1.0 / n) : dp;
        const double k_adh = f_adh / std::pow(dmin, chi);
        f_adh_branch = -k_adh * std::pow(delta, chi);
      }
      f_hys = std::max(f_unload, f_adh_branch);
    }
    terms->fn_elastic = f0 + f_hys;
    terms->sn = n * k1 * dn / delta;
    terms->st = lt * terms->sn;
    double stored = f0 * delta;
    if (delta > dp) {
      stored +=
          k2 * ((std::pow(delta, n + 1) - std::pow(dp, n + 1)) / (n + 1) - dpn * (delta - dp));
    }
    terms->stored_normal = stored;
    energy->power_in = terms->fn_elastic * (-f.vn);
    energy->stored = stored;
  }

 private:
  EffectInfo info_;
};

}  // namespace

SOILBIN_REGISTER_EFFECT(Eepa, 30);

}  // namespace soilbin::dem::internal
