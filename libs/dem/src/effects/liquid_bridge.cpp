// Liquid (capillary) bridge for moist soil: the closed form of Willett et al. (2000) for the force
// of a pendular bridge, the rupture distance of Lian et al. (1993), the bridge volume from the
// gravimetric moisture content, and hysteresis (a bridge forms on contact and breaks at rupture).
//
// With gamma the surface tension, theta the contact angle, S = -delta the surface separation,
// R = 2 R* (Willett's radius for unequal spheres, 2 r_1 r_2 / (r_1 + r_2); 2 r for a sphere on a
// wall, which gives the sphere-plate force 4 pi r gamma cos theta) and V the bridge volume:
//   F(S) = 2 pi R gamma cos(theta) / (1 + 2.1 s + 10 s^2),   s = (S / 2) sqrt(R / V)   (S > 0)
//   F    = 2 pi R gamma cos(theta)                                                    (S <= 0)
//   S_c  = (1 + theta / 2) V^(1/3)                              (rupture distance, theta in rad)
// The force is attractive (pulls i toward j). The volume is either given (bridge_volume) or the
// water of the two particles split evenly over their k contacts:
//   V = (w rho_s / rho_w) (4/3 pi) (r_i^3 + r_j^3) / k   (r_j = 0 for a wall: it brings no water)
// with w the gravimetric moisture content (kg water / kg solid), rho_s the solid density and
// rho_w = 1000 kg/m3.
// Hysteresis: state[kBridge] = 1 once the surfaces have touched; the bridge then acts while S < S_c
// and breaks at S_c (state[kBridge] = 0); approaching surfaces feel nothing until they touch again.
// Energy: while the bridge exists the force depends on S alone, so it has the potential
//   U(S) = int_0^S F dS' = F_0 S                                    (S <= 0)
//        = (F_0 / c) (2 / sqrt(D)) [atan((2 b c S + a) / sqrt(D)) - atan(a / sqrt(D))]  (S > 0)
// with a = 2.1, b = 10, D = 4 b - a^2, c = sqrt(R / V) / 2: stored = U, power_in = F v_n. At
// rupture U(S_c), the work it took to stretch the bridge, leaves the ledger as dissipation.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "effects/builtin_effects.h"

namespace soilbin::dem::internal {
namespace {

// The parameters, in the order of p[] (and of `soilbin-dem effects`).
enum Param {
  kSurfaceTension,
  kContactAngle,
  kMoistureContent,
  kCoordinationNumber,
  kSolidDensity,
  kBridgeVolume,
  kNumParams
};
constexpr EffectParameterSpec kParams[] = {
    {"surface_tension", "N/m", 0.0, 1.0, 0.072, "gamma (water at 20 C: 0.072); 0 = off"},
    {"contact_angle", "rad", 0.0, 1.5, 0.0, "theta, solid-liquid contact angle"},
    {"moisture_content", "kg/kg", 0.0, 1.0, 0.1, "w, gravimetric water content of the soil"},
    {"coordination_number", "-", 1.0, 20.0, 6.0, "k, contacts sharing a particle's water"},
    {"solid_density", "kg/m3", 100.0, 2e4, 2650.0, "rho_s, particle density for V"},
    {"bridge_volume", "m3", 0.0, 1e-3, 0.0, "V per bridge; 0 = from moisture_content"},
};
// The per-contact state, in the order of state[].
enum State { kBridge, kNumState };

constexpr double kWaterDensity = 1000.0;  // kg/m3.
constexpr double kA = 2.1, kB = 10.0;     // Willett et al. (2000), simplified closed form.

struct Bridge {
  double volume;   // V (m3).
  double rupture;  // S_c (m).
  double f0;       // Force at contact (N).
  double c;        // sqrt(R / V) / 2 (1/m).
};

Bridge BridgeOf(const ContactFrame& f, const double* p) {
  Bridge b;
  const double gamma = p[kSurfaceTension], theta = p[kContactAngle], w = p[kMoistureContent],
               k = p[kCoordinationNumber], rho_s = p[kSolidDensity], given = p[kBridgeVolume];
  b.volume = given > 0.0 ? given
                         : w * rho_s / kWaterDensity * (4.0 / 3.0) * std::numbers::pi *
                               (f.r_i * f.r_i * f.r_i + f.r_j * f.r_j * f.r_j) / k;
  const double r = 2.0 * f.r_eff;
  b.rupture = (1.0 + 0.5 * theta) * std::cbrt(b.volume);
  b.f0 = 2.0 * std::numbers::pi * r * gamma * std::cos(theta);
  b.c = b.volume > 0.0 ? 0.5 * std::sqrt(r / b.volume) : 0.0;
  return b;
}

class LiquidBridge final : public ContactEffect {
 public:
  LiquidBridge() {
    info_.name = "liquid_bridge";
    info_.title = "Liquid (capillary) bridge, Willett closed form with hysteresis";
    info_.description =
        "Attractive 2 pi R gamma cos(theta) / (1 + 2.1 s + 10 s^2), s = S/2 sqrt(R/V); forms on "
        "contact, breaks at S_c = (1 + theta/2) V^(1/3). Strength: surface_tension.";
    info_.reference =
        "Willett, Adans, Johnson, Seville (2000) Capillary bridges between two spherical bodies, "
        "Langmuir 16:9396-9405; Lian, Thornton, Adams (1993) A theoretical study of the liquid "
        "bridge forces between two rigid spherical bodies, J. Colloid Interface Sci. 161:138-147";
    info_.stage = EffectStage::kForce;
    info_.state_size = StateSize<kNumState>();
    info_.strength_parameter = "surface_tension";
    info_.parameters = ParameterList<kNumParams>(kParams);
    // The bridge's volume scales with the particle volume (s^3: automatic from the moisture
    // content, a given volume is scaled) and its force 2 pi R gamma cos(theta) with R (s): the
    // capillary cohesion of the bulk, ~ F / d^2, would fall as 1/s. Scaling gamma by s makes
    // the force ~ s^2 and keeps the bulk's cohesion (Chan & Washino 2018).
    info_.size_exponents = {{"surface_tension", 1.0}, {"bridge_volume", 3.0}};
  }
  const EffectInfo& info() const override { return info_; }

  double InteractionRange(const double* p, const ContactFrame& f) const override {
    if (p[kSurfaceTension] == 0.0)
      return 0.0;  // Strength zero: off, and the neighbour list is untouched.
    return BridgeOf(f, p).rupture;
  }

  void Apply(const ContactFrame& f, const double* p, double* state, ContactTerms* terms,
             EffectEnergy* energy) const override {
    if (f.overlap > 0.0) state[kBridge] = 1.0;  // Touching: the bridge forms (or persists).
    if (state[kBridge] == 0.0) return;          // No bridge: approaching surfaces feel nothing.
    const Bridge b = BridgeOf(f, p);
    const double s = -f.overlap;
    if (s >= b.rupture || b.volume <= 0.0) {
      state[kBridge] = 0.0;  // Ruptured; re-forms only on the next touch.
      return;
    }
    double force = b.f0, stored = b.f0 * s;
    if (s > 0.0) {
      const double x = b.c * s;
      force = b.f0 / (1.0 + x * (kA + kB * x));
      const double sd = std::sqrt(4.0 * kB - kA * kA);
      stored = b.f0 / b.c * (2.0 / sd) * (std::atan((2.0 * kB * x + kA) / sd) - std::atan(kA / sd));
    }
    terms->fn_extra -= force;
    energy->power_in = force * f.vn;
    energy->stored = stored;
  }

 private:
  EffectInfo info_;
};

}  // namespace

SOILBIN_REGISTER_EFFECT(LiquidBridge, 50);

}  // namespace soilbin::dem::internal
