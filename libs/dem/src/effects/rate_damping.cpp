// Rate-dependent contact damping: an extra normal dashpot that scales with the contact area and
// grows with the normal relative speed,
//   F_r = -eta pi a^2 (|v_n| / v_ref)^p (v_n / v_ref),   a^2 = R* delta (Hertz contact radius),
// while the surfaces overlap (eta a stress, Pa; p >= 0). For p = 0 it is a dashpot proportional
// to the contact area (the delta v_n damping of Kuwabara & Kono 1987 with a linear overlap
// weight); for p > 0 the loss per impact grows faster than the kinetic energy. On a Hertz spring
// the energy it takes from an impact at speed v is, to first order in eta,
//   Delta E / E = eta pi R* delta_max^2 v^(p+1) / (1/2 m* v^2 v_ref^(p+1)) I_p,
//   I_p = 2 int_0^1 u (1 - u^(5/2))^((p+1)/2) du,   delta_max ~ v^(4/5),
// so 1 - e grows as v^(p + 3/5): the restitution falls with impact speed (unlike the base
// law's damping, whose restitution is speed-independent).
// The force uses the half-step velocity the base law's forces see (frame.vn); energy:
// power_in = -F_r v_n >= 0, nothing stored. Normal direction only.
#include <cmath>
#include <numbers>

#include "effects/builtin_effects.h"

namespace soilbin::dem::internal {
namespace {

// The parameters, in the order of p[] (and of `soilbin-dem effects`).
enum Param { kCoefficient, kExponent, kReferenceSpeed, kNumParams };
constexpr EffectParameterSpec kParams[] = {
    {"coefficient", "Pa", 0.0, 1e10, 0.0, "eta, damping stress at v_ref per contact area"},
    {"exponent", "-", 0.0, 3.0, 0.0, "p, extra power of the speed (0: linear dashpot)"},
    {"reference_speed", "m/s", 1e-6, 1e3, 1.0, "v_ref"},
};
// No per-contact state.
enum State { kNumState };

class RateDamping final : public ContactEffect {
 public:
  RateDamping() {
    info_.name = "rate_damping";
    info_.title = "Rate-dependent normal damping (area-scaled, power-law in speed)";
    info_.description =
        "Extra dashpot -eta pi R* delta (|v_n|/v_ref)^p v_n/v_ref while touching; restitution "
        "falls with impact speed. Strength: coefficient.";
    info_.reference =
        "Kuwabara & Kono (1987) Restitution coefficient in a collision between two spheres, Jpn. "
        "J. Appl. Phys. 26:1230-1233; Brilliantov, Spahn, Hertzsch, Poeschel (1996) Model for "
        "collisions in granular gases, Phys. Rev. E 53:5382-5392";
    info_.stage = EffectStage::kForce;
    info_.state_size = StateSize<kNumState>();
    info_.strength_parameter = "coefficient";
    info_.parameters = ParameterList<kNumParams>(kParams);
  }
  const EffectInfo& info() const override { return info_; }

  // dF/dv_n = (p + 1) eta pi R* delta |u|^p / v_ref: the dashpot the time step must resolve.
  double NormalDashpot(const double* p, const ContactFrame& f) const override {
    if (f.overlap <= 0.0 || p[kCoefficient] == 0.0) return 0.0;
    const double u = f.vn / p[kReferenceSpeed];
    return (p[kExponent] + 1.0) * p[kCoefficient] * std::numbers::pi * f.r_eff * f.overlap *
           std::pow(std::fabs(u), p[kExponent]) / p[kReferenceSpeed];
  }

  void Apply(const ContactFrame& f, const double* p, double* /*state*/, ContactTerms* terms,
             EffectEnergy* energy) const override {
    if (f.overlap <= 0.0 || p[kCoefficient] == 0.0) return;
    const double u = f.vn / p[kReferenceSpeed];
    const double force = -p[kCoefficient] * std::numbers::pi * f.r_eff * f.overlap *
                         std::pow(std::fabs(u), p[kExponent]) * u;
    terms->fn_extra += force;
    energy->power_in = -force * f.vn;
    energy->stored = 0.0;
  }

 private:
  EffectInfo info_;
};

}  // namespace

SOILBIN_REGISTER_EFFECT(RateDamping, 80);

}  // namespace soilbin::dem::internal
