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
//
// The arithmetic is here, inline, so the contact law calls it directly (no virtual call) for a
// binding with EffectKernel::kRollingEpsd, and with kEnergy = false skips the energy terms (the
// division by k_r); the catalogue's class (rolling_epsd.cpp) calls the same function with
// kEnergy = true, so both paths give the same force and torque bit for bit.
#ifndef SOILBIN_DEM_SRC_EFFECTS_ROLLING_EPSD_H_
#define SOILBIN_DEM_SRC_EFFECTS_ROLLING_EPSD_H_

#include <Eigen/Core>
#include <cmath>

#include "soilbin/dem/effect.h"

namespace soilbin::dem::internal::rolling_epsd {

// The parameters, in the order of p[] (and of `soilbin-dem effects`).
enum Param { kCoefficient, kStiffnessFactor, kNumParams };
// The per-contact state, in the order of state[].
enum State { kTorqueX, kTorqueY, kTorqueZ, kNumState };

// One contact (ContactEffect::Apply's contract); `energy` is written only with kEnergy.
template <bool kEnergy>
[[gnu::always_inline]] inline void Apply(const ContactFrame& f, const double* params, double* state,
                                         ContactTerms* terms, EffectEnergy* energy) {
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
  if constexpr (kEnergy) {
    energy->power_in = -m.dot(wr);
    energy->stored = kr > 0.0 ? 0.5 * m.squaredNorm() / kr : 0.0;
  } else {
    (void)energy;
  }
}

}  // namespace soilbin::dem::internal::rolling_epsd

#endif  // SOILBIN_DEM_SRC_EFFECTS_ROLLING_EPSD_H_
