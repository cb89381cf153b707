// Plastic hysteresis in the normal contact: the linear hysteretic spring of Walton & Braun (1986)
// as formulated by Luding (2008), a normal law replacing Hertz (EDEM's "Hysteretic Spring", used
// for tilled soil by Ucgul et al. 2014).
//
// With k1 the loading stiffness, k2 = k1 / (1 - lambda_p) the unloading/reloading stiffness,
// delta_max the largest overlap of this contact (state[kDeltaMax]) and delta_0 = lambda_p delta_max
// the plastic overlap where the unloading branch reaches zero force:
//   F_n = min(k1 delta, k2 (delta - delta_0)),   clipped at F_n >= 0,
// i.e. virgin loading along k1 delta, unloading and reloading along the steeper k2 line through
// (delta_max, k1 delta_max), no force below delta_0 (the surfaces have been flattened). Without
// viscous damping a head-on impact rebounds with e = sqrt(k1 / k2) = sqrt(1 - lambda_p), at any
// speed. The damping coefficient of the pair sees S_n = the slope of the current branch (0 where
// F_n = 0); tangential stiffness S_t = lambda_t k1.
// Energy: stored = k2 (delta - delta_0)^2 / 2 for delta > delta_0 (what unloading gives back),
// power_in = F_n (-v_n); a loading-unloading cycle to delta_max dissipates the loop area
// k1 delta_max^2 lambda_p / 2.
#include <algorithm>

#include "effects/builtin_effects.h"

namespace soilbin::dem::internal {
namespace {

// The parameters, in the order of p[] (and of `soilbin-dem effects`).
enum Param { kLoadingStiffness, kPlasticityRatio, kTangentialStiffnessRatio, kNumParams };
constexpr EffectParameterSpec kParams[] = {
    {"loading_stiffness", "N/m", 1.0, 1e10, 1e5, "k1, slope of the virgin loading branch"},
    {"plasticity_ratio", "-", 0.0, 0.99, 0.0, "lambda_p = 1 - k1/k2 (0: elastic, no hysteresis)"},
    {"tangential_stiffness_ratio", "-", 0.0, 10.0, 2.0 / 7.0, "lambda_t = S_t / k1"},
};
// The per-contact state, in the order of state[].
enum State { kDeltaMax, kNumState };

class HystereticSpring final : public ContactEffect {
 public:
  HystereticSpring() {
    info_.name = "hysteretic_spring";
    info_.title = "Hysteretic spring (Walton-Braun / Luding plastic normal law)";
    info_.description =
        "Normal law min(k1 delta, k2 (delta - delta_0)) >= 0, k2 = k1/(1 - lambda_p), delta_0 = "
        "lambda_p delta_max; restitution sqrt(1 - lambda_p). Strength: plasticity_ratio.";
    info_.reference =
        "Walton & Braun (1986) Viscosity, granular-temperature, and stress calculations for "
        "shearing assemblies of inelastic, frictional disks, J. Rheol. 30:949-980; Luding (2008) "
        "Cohesive, frictional powders: contact models for tension, Granular Matter 10:235-246; "
        "Ucgul, Fielke, Saunders (2014) Soil Tillage Res. 144:220-227";
    info_.stage = EffectStage::kNormalLaw;
    info_.state_size = StateSize<kNumState>();
    info_.strength_parameter = "plasticity_ratio";
    info_.parameters = ParameterList<kNumParams>(kParams);
    // A linear spring gives F = k1 delta ~ k1 s at the same strain: k1 ~ s keeps F ~ s^2
    // (Thakur, Ooi & Ahmadian 2016; Feng et al. 2009 for linear springs).
    info_.size_exponents = {{"loading_stiffness", 1.0}};
  }
  const EffectInfo& info() const override { return info_; }

  void Apply(const ContactFrame& f, const double* p, double* state, ContactTerms* terms,
             EffectEnergy* energy) const override {
    const double k1 = p[kLoadingStiffness], lambda_p = p[kPlasticityRatio],
                 lt = p[kTangentialStiffnessRatio];
    const double k2 = k1 / (1.0 - lambda_p);
    const double delta = f.overlap;
    double& delta_max = state[kDeltaMax];
    delta_max = std::max(delta_max, delta);
    const double delta_0 = lambda_p * delta_max;
    const double f_load = k1 * delta, f_unload = k2 * (delta - delta_0);
    double fn = 0.0, sn = 0.0;
    if (f_load <= f_unload) {
      fn = f_load;
      sn = k1;
    } else if (f_unload > 0.0) {
      fn = f_unload;
      sn = k2;
    }
    terms->fn_elastic = fn;
    terms->sn = sn;
    terms->st = lt * k1;
    const double stored = delta > delta_0 ? 0.5 * k2 * (delta - delta_0) * (delta - delta_0) : 0.0;
    terms->stored_normal = stored;
    energy->power_in = fn * (-f.vn);
    energy->stored = stored;
  }

 private:
  EffectInfo info_;
};

}  // namespace

SOILBIN_REGISTER_EFFECT(HystereticSpring, 70);

}  // namespace soilbin::dem::internal
