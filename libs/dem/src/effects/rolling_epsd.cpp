// Rolling resistance, elastic-plastic spring-dashpot (EPSD, type C): the catalogue's entry. The
// model, its equations and its arithmetic are in rolling_epsd.h.
#include "effects/rolling_epsd.h"

#include "effects/builtin_effects.h"

namespace soilbin::dem::internal {
namespace {

using rolling_epsd::kNumParams;
using rolling_epsd::kNumState;

// In the order of rolling_epsd::Param.
constexpr EffectParameterSpec kParams[] = {
    {"coefficient", "-", 0.0, 1.0, 0.0,
     "rolling friction coefficient mu_r (default: the pair's rolling_friction)"},
    {"stiffness_factor", "-", 0.0, 100.0, 2.25, "f_k in k_r = f_k mu_r^2 R*^2 k_n"},
};

class RollingEpsd final : public ContactEffect {
 public:
  RollingEpsd() {
    info_.name = "rolling_epsd";
    info_.title = "Rolling resistance, elastic-plastic spring-dashpot (EPSD, type C)";
    info_.description =
        "Rolling spring k_r = f_k mu_r^2 R*^2 k_n capped at mu_r R* |F_n|; static equilibrium "
        "on slopes below the rolling angle.";
    info_.reference =
        "Ai, Chen, Rotter, Ooi (2011) Powder Technology 206:269-282 (model C); Iwashita & Oda "
        "(1998); LIGGGHTS rolling_friction epsd3 (no rolling dashpot)";
    info_.stage = EffectStage::kForce;
    info_.strength_parameter = "coefficient";
    info_.state_size = StateSize<kNumState>();
    info_.parameters = ParameterList<kNumParams>(kParams);
  }
  const EffectInfo& info() const override { return info_; }

  void Apply(const ContactFrame& f, const double* params, double* state, ContactTerms* terms,
             EffectEnergy* energy) const override {
    rolling_epsd::Apply<true>(f, params, state, terms, energy);
  }

 private:
  EffectInfo info_;
};

}  // namespace

SOILBIN_REGISTER_EFFECT(RollingEpsd, 20);

}  // namespace soilbin::dem::internal
