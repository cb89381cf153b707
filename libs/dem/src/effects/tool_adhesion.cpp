// Soil-tool adhesion: an attractive normal force proportional to the largest contact area the
// contact has reached, on particle-geometry contacts (the soil-steel pair), after the soil-metal
// adhesion of Fountaine (1954) and its DEM form in Ucgul, Fielke & Saunders (2015).
//
// With sigma_a the adhesive stress, a^2 = R* delta the Hertz contact radius and delta_max the
// largest overlap of this contact (state[kDeltaMax]):
//   F_a = -sigma_a pi R* delta_max          while the surfaces overlap (attractive),
// so soil pressed onto the tool keeps the patch it was pressed to: a particle resting on a plate
// at overlap delta_0 needs an extra pull of sigma_a pi R* delta_0 to come off (the Hertz force
// vanishes as delta -> 0). On the virgin loading branch (delta = delta_max) this is the linear
// cohesion force -sigma_a pi R* delta.
// With geometry_only = 1 the effect is inert on particle-particle contacts (r_j > 0), so it may
// be enabled on a pair whose two materials are also used in the bulk.
// Energy: dU/d delta = -sigma_a pi R* delta_max gives
//   stored U = sigma_a pi R* delta_max (delta_max / 2 - delta),   power_in = -F_a v_n,
// continuous with the loading potential -sigma_a pi R* delta^2 / 2; what is left at separation,
// sigma_a pi R* delta_max^2 / 2, is the work lost to pulling the patch off (dissipated).
// The stiffness limit: with nothing else pressing, a touching particle is pulled in until the
// Hertz force (4/3) E* sqrt(R*) delta^(3/2) balances sigma_a pi R* delta, at
//   delta_eq / R* = (3 pi sigma_a / (4 E*))^2,
// whatever the size. For sigma_a >= 4 E* / (3 pi) that is a radius or more: the particle is
// pulled into the tool, which then drags a body of soil stuck inside its surface instead of
// cutting it (issue 18's 10 MPa shank on the reduced-stiffness bin, E* 8.2 MPa: the draft fell by
// 47 % and most ruptures vanished). CheckStiffness refuses that; the Hertz law's usual range,
// delta <= 0.1 R*, ends at sigma_a = 0.134 E*.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "effects/builtin_effects.h"

namespace soilbin::dem::internal {
namespace {

// The parameters, in the order of p[] (and of `soilbin-dem effects`).
enum Param { kAdhesionStress, kGeometryOnly, kNumParams };
constexpr EffectParameterSpec kParams[] = {
    {"adhesion_stress", "Pa", 0.0, 1e8, 0.0, "sigma_a, adhesive force per contact area"},
    {"geometry_only", "-", 0.0, 1.0, 1.0,
     "1: particle-geometry contacts only; 0: particle-particle contacts as well"},
};
// The per-contact state, in the order of state[].
enum State { kDeltaMax, kNumState };

class ToolAdhesion final : public ContactEffect {
 public:
  ToolAdhesion() {
    info_.name = "tool_adhesion";
    info_.title = "Soil-tool adhesion (pull-off proportional to the largest contact area)";
    info_.description =
        "Attractive -sigma_a pi R* delta_max while touching, on particle-geometry contacts "
        "(geometry_only = 1). Strength: adhesion_stress.";
    info_.reference =
        "Fountaine (1954) Investigations into the mechanism of soil adhesion, J. Soil Sci. "
        "5:251-263; Ucgul, Fielke, Saunders (2015) Three-dimensional discrete element modelling "
        "of tillage: accounting for soil cohesion and adhesion, Biosystems Eng. 129:298-306";
    info_.stage = EffectStage::kForce;
    info_.state_size = StateSize<kNumState>();
    info_.strength_parameter = "adhesion_stress";
    info_.parameters = ParameterList<kNumParams>(kParams);
  }
  const EffectInfo& info() const override { return info_; }

  Status CheckStiffness(const double* p, double e_star) const override {
    const double sigma = p[kAdhesionStress];
    if (!(sigma > 0.0) || !(e_star > 0.0)) return Status::Ok();
    const double x = 3.0 * std::numbers::pi * sigma / (4.0 * e_star);
    if (x * x < 1.0) return Status::Ok();
    return InvalidArgumentError(fmt::format(
        "tool_adhesion: adhesion_stress = {:g} Pa against the pair's E* = {:g} Pa pulls a "
        "touching particle to an overlap of (3 pi sigma_a / (4 E*))^2 = {:.3g} radii before the "
        "Hertz force holds it: it would be pulled into the tool. Keep adhesion_stress below "
        "4 E* / (3 pi) = {:.4g} Pa (a tenth of a radius: {:.4g} Pa), or stiffen the pair",
        sigma, e_star, x * x, 4.0 * e_star / (3.0 * std::numbers::pi),
        4.0 * std::sqrt(0.1) * e_star / (3.0 * std::numbers::pi)));
  }

  void Apply(const ContactFrame& f, const double* p, double* state, ContactTerms* terms,
             EffectEnergy* energy) const override {
    if (f.overlap <= 0.0) {
      state[kDeltaMax] = 0.0;
      return;
    }
    if (p[kGeometryOnly] != 0.0 && f.r_j > 0.0) return;
    double& delta_max = state[kDeltaMax];
    delta_max = std::max(delta_max, f.overlap);
    const double c = p[kAdhesionStress] * std::numbers::pi * f.r_eff * delta_max;
    terms->fn_extra -= c;
    energy->power_in = c * f.vn;
    energy->stored = c * (0.5 * delta_max - f.overlap);
  }

 private:
  EffectInfo info_;
};

}  // namespace

SOILBIN_REGISTER_EFFECT(ToolAdhesion, 60);

}  // namespace soilbin::dem::internal
