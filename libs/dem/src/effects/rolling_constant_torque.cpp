// Rolling resistance, constant directional torque (EDEM's "type A"; Ai et al. 2011, model A).
//
//   M_i = -mu_r R* |F_n| w_r / max(|w_r|, w_0),   M_j = -M_i,
// with w_r = (w_i - w_j) - ((w_i - w_j).n) n the relative rolling angular velocity (twist
// removed), R* the effective radius and F_n the normal contact force. The regularisation w_0
// turns the torque off smoothly near rest (model A has no static equilibrium otherwise: the
// torque would flip sign each step). Purely dissipative: power_in = -M_i.w_r >= 0, nothing stored.
#include <cmath>

#include "effects/builtin_effects.h"

namespace soilbin::dem::internal {
namespace {

// The parameters, in the order of p[] (and of `soilbin-dem effects`).
enum Param { kCoefficient, kRegularisationSpeed, kNumParams };
constexpr EffectParameterSpec kParams[] = {
    {"coefficient", "-", 0.0, 1.0, 0.0,
     "rolling friction coefficient mu_r (default: the pair's rolling_friction)"},
    {"regularisation_speed", "rad/s", 0.0, 1e3, 1e-3,
     "w_0: below this rolling speed the torque falls linearly to zero"},
};
// No per-contact state.
enum State { kNumState };

class RollingConstantTorque final : public ContactEffect {
 public:
  RollingConstantTorque() {
    info_.name = "rolling_constant_torque";
    info_.title = "Rolling resistance, constant directional torque (type A)";
    info_.description =
        "Torque -mu_r R* |F_n| w_r/|w_r| against the relative rolling velocity; dissipative.";
    info_.reference =
        "Ai, Chen, Rotter, Ooi (2011) Assessment of rolling resistance models in discrete element "
        "simulations, Powder Technology 206:269-282 (model A); EDEM 'RVD/CDT rolling friction'";
    info_.stage = EffectStage::kForce;
    info_.strength_parameter = "coefficient";
    info_.state_size = StateSize<kNumState>();
    info_.parameters = ParameterList<kNumParams>(kParams);
    // Angular speeds at the same travel speed scale as 1/s (omega ~ v / r); mu_r is a length
    // ratio (the torque mu_r R* F_n ~ s^3 already).
    info_.size_exponents = {{"regularisation_speed", -1.0}};
  }
  const EffectInfo& info() const override { return info_; }

  void Apply(const ContactFrame& f, const double* params, double* /*state*/, ContactTerms* terms,
             EffectEnergy* energy) const override {
    if (f.overlap <= 0.0) return;
    const Eigen::Vector3d wr = f.omega_rel - f.omega_rel.dot(f.n) * f.n;
    const double wmag = wr.norm();
    if (wmag == 0.0) return;
    const double scale = params[kCoefficient] * f.r_eff * terms->coulomb_normal /
                         std::max(wmag, params[kRegularisationSpeed]);
    const Eigen::Vector3d m = -scale * wr;
    terms->torque_i += m;
    energy->power_in = -m.dot(wr);
    energy->stored = 0.0;
  }

 private:
  EffectInfo info_;
};

}  // namespace

SOILBIN_REGISTER_EFFECT(RollingConstantTorque, 10);

}  // namespace soilbin::dem::internal
