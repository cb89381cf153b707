// Rolling resistance, elastic-plastic spring-dashpot (EPSD, EDEM's "type C"; Ai et al. 2011,
// model C; LIGGGHTS `rolling_friction epsd` / `epsd3` without their rolling dashpot. Not epsd2,
// whose spring is k_t R*^2: docs/scale-out.md#liggghts-over-mpi).
//
// A rolling spring accumulates the relative rolling rotation:
//   M_k <- M_k - ((M_k.n) n) - k_r w_r dt,     k_r = f_k mu_r^2 R*^2 k_n,
// with k_n = F_n / delta the secant normal stiffness, f_k the stiffness factor (2.25 in Ai et al.
// and LIGGGHTS epsd; epsd3's rollingStiffness), and it is capped at the full mobilisation torque
//   |M_k| <= M_max = mu_r R* |F_n|    (plastic rolling once the cap is reached).
// No rolling dashpot (epsd3 with coefficientRollingViscousDamping 0). Energy: stored 1/2 |M_k|^2 /
// k_r; power_in = -M_k.w_r.
#include <cmath>

#include "effects/builtin_effects.h"

namespace soilbin::dem::internal {
namespace {

// The parameters, in the order of p[] (and of `soilbin-dem effects`).
enum Param { kCoefficient, kStiffnessFactor, kNumParams };
constexpr EffectParameterSpec kParams[] = {
    {"coefficient", "-", 0.0, 1.0, 0.0,
     "rolling friction coefficient mu_r (default: the pair's rolling_friction)"},
    {"stiffness_factor", "-", 0.0, 100.0, 2.25, "f_k in k_r = f_k mu_r^2 R*^2 k_n"},
};
// The per-contact state, in the order of state[].
enum State { kTorqueX, kTorqueY, kTorqueZ, kNumState };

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
    if (f.overlap <= 0.0) {
      state[kTorqueX] = state[kTorqueY] = state[kTorqueZ] = 0.0;
      return;
    }
    const double mu_r = params[kCoefficient];
    const double kn = std::fabs(terms->fn_elastic) / f.overlap;
    const double kr = params[kStiffnessFactor] * mu_r * mu_r * f.r_eff * f.r_eff * kn;
    const Eigen::Vector3d wr = f.omega_rel - f.omega_rel.dot(f.n) * f.n;
    Eigen::Vector3d m(state[kTorqueX], state[kTorqueY], state[kTorqueZ]);
    m -= m.dot(f.n) * f.n;
    m -= kr * f.dt * wr;
    const double m_max = mu_r * f.r_eff * terms->coulomb_normal;
    const double mag2 = m.squaredNorm();
    if (mag2 > m_max * m_max) m *= m_max / std::sqrt(mag2);
    state[kTorqueX] = m.x();
    state[kTorqueY] = m.y();
    state[kTorqueZ] = m.z();
    terms->torque_i += m;
    energy->power_in = -m.dot(wr);
    energy->stored = kr > 0.0 ? 0.5 * m.squaredNorm() / kr : 0.0;
  }

 private:
  EffectInfo info_;
};

}  // namespace

SOILBIN_REGISTER_EFFECT(RollingEpsd, 20);

}  // namespace soilbin::dem::internal
