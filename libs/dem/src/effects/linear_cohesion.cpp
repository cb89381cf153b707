// Linear cohesion (EDEM "Linear Cohesion"): an attractive normal force proportional to the
// contact area,
//   F_c = -k A,   A = pi a^2,   a^2 = R* delta   (Hertz contact radius),
// with k the cohesion energy density (J/m3). It acts while the surfaces overlap. The force is a
// function of the overlap only, so it is conservative: stored U = -k pi R* delta^2 / 2 and
// power_in = -F_c v_n (the work it takes from or gives to the particles); over a complete contact
// it dissipates nothing.
#include <numbers>

#include "effects/builtin_effects.h"

namespace soilbin::dem::internal {
namespace {

// The parameters, in the order of p[] (and of `soilbin-dem effects`).
enum Param { kEnergyDensity, kNumParams };
constexpr EffectParameterSpec kParams[] = {
    {"energy_density", "J/m3", 0.0, 1e9, 0.0, "cohesion energy density k"},
};
// No per-contact state.
enum State { kNumState };

class LinearCohesion final : public ContactEffect {
 public:
  LinearCohesion() {
    info_.name = "linear_cohesion";
    info_.title = "Linear cohesion (force proportional to contact area)";
    info_.description = "Attractive normal force -k pi R* delta while in contact.";
    info_.reference =
        "EDEM Creator theory reference, 'Linear Cohesion' (DEM Solutions, 2011); Hertz contact "
        "area a^2 = R* delta (Johnson, Contact Mechanics, 1985)";
    info_.stage = EffectStage::kForce;
    info_.strength_parameter = "energy_density";
    info_.state_size = StateSize<kNumState>();
    info_.parameters = ParameterList<kNumParams>(kParams);
  }
  const EffectInfo& info() const override { return info_; }

  void Apply(const ContactFrame& f, const double* params, double* /*state*/, ContactTerms* terms,
             EffectEnergy* energy) const override {
    if (f.overlap <= 0.0) return;
    const double fc = -params[kEnergyDensity] * std::numbers::pi * f.r_eff * f.overlap;
    terms->fn_extra += fc;
    energy->power_in = -fc * f.vn;
    energy->stored = 0.5 * fc * f.overlap;
  }

 private:
  EffectInfo info_;
};

}  // namespace

SOILBIN_REGISTER_EFFECT(LinearCohesion, 40);

}  // namespace soilbin::dem::internal
