// The contact-effect catalogue: physical effects that are switched on per material pair.
//
// The base contact law (Hertz-Mindlin no-slip with restitution-based damping and a Coulomb limit,
// contact_law.h) is always on. Everything else is a ContactEffect: a self-contained unit with
// named, typed parameters (unit, valid range, literature reference), its force and torque, its
// share of the energy budget and its per-contact state. Effects are enabled per material pair
// (MaterialTable::EnableEffect); a pair without effects never calls into this interface, so an
// effect that is off costs one branch per contact and leaves every result bit-identical.
//
// An effect runs at one of two stages of the contact computation:
//   kNormalLaw  replaces the Hertz normal law: it sets the elastic normal force, the normal
//               stiffness used for damping, the tangential stiffness and the stored energy
//               (at most one per pair; EEPA is one);
//   kForce      adds a normal force and/or a torque after the base law has run (cohesion,
//               rolling resistance, liquid bridges ...).
// Effects may act before touching (InteractionRange > 0), e.g. a capillary bridge. The engine
// widens the neighbour list and the geometry contact search by the largest range of the enabled
// effects, evaluated at the largest particle radius (so a range must not shrink as the radii
// grow); a contact whose separation exceeds every effect's range is dropped and its state cleared.
//
// Energy: the engine books the work of the normal force and torque an effect adds with the
// trapezoidal rule on the half-step velocity (exactly the work the integrator gives the
// particles); an effect reports `stored`, the energy (J) it holds now, and what it has dissipated
// is that work minus stored. `power_in` (the rate at which the particles work on the effect) is
// the effect's own account, used by its tests to check the engine's books.
#ifndef SOILBIN_DEM_EFFECT_H_
#define SOILBIN_DEM_EFFECT_H_

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "soilbin/core/status.h"

namespace soilbin::dem {

// Per-contact scratch state an effect may keep (doubles); all effects of one pair share it.
inline constexpr int kMaxEffectState = 6;
inline constexpr int kMaxEffectParams = 16;
inline constexpr int kMaxEffectsPerPair = 4;

enum class EffectStage { kNormalLaw, kForce };
const char* ToString(EffectStage stage);

// One named parameter: unit, valid closed range, default and meaning.
struct EffectParameterInfo {
  std::string name;  // "coefficient", "surface_energy" (snake_case, as in the scenario file).
  std::string unit;  // "N", "J/m2", "-".
  double min_value;  // Valid range [min_value, max_value].
  double max_value;
  double default_value;
  std::string description;
};

// The compile-time form of a parameter, for an effect's own table: an effect names its
// parameters and its state by enums and reads them by name, never by position:
//   enum Param { kCoefficient, kExponent, kReferenceSpeed, kNumParams };
//   static constexpr EffectParameterSpec kParams[] = {
//       {"coefficient", "Pa", 0.0, 1e10, 0.0, "eta, ..."}, ...};
//   info_.parameters = ParameterList<kNumParams>(kParams);  // static check of the count
//   enum State { kDeltaMax, kNumState };
//   info_.state_size = StateSize<kNumState>();             // static check against the limit
//   ... p[kCoefficient], state[kDeltaMax] ...
struct EffectParameterSpec {
  const char* name;
  const char* unit;
  double min_value;
  double max_value;
  double default_value;
  const char* description;
};

struct EffectInfo {
  std::string name;  // Scenario key: "rolling_constant_torque", "eepa", ...
  std::string title;
  std::string description;
  std::string reference;  // Literature reference the implementation follows.
  EffectStage stage = EffectStage::kForce;
  int state_size = 0;  // Doubles of per-contact state (<= kMaxEffectState).
  // The parameter that scales the effect from zero (off: no force, no range) up, for sweeps and
  // the diagnosis of a missing effect (soilbin-diagnose); empty when there is none.
  std::string strength_parameter;
  std::vector<EffectParameterInfo> parameters;
  // Coarse graining (coarse_graining.h): when the particles are made s times larger than the
  // size the model was calibrated at, parameter `name` becomes value x s^exponent so that the
  // contact forces scale as s^2 and the bulk stresses keep their value. Parameters not listed
  // keep their value (they are dimensionless, or the force they give already scales as s^2).
  std::vector<std::pair<std::string, double>> size_exponents;
};

// The parameter list of EffectInfo from an effect's table; kCount is the enum's count, so a
// table and an enum of different lengths do not compile.
template <int kCount, std::size_t N>
std::vector<EffectParameterInfo> ParameterList(const EffectParameterSpec (&specs)[N]) {
  static_assert(static_cast<int>(N) == kCount, "one parameter spec per enum value");
  static_assert(kCount <= kMaxEffectParams, "too many parameters for one effect");
  std::vector<EffectParameterInfo> out;
  out.reserve(N);
  for (const EffectParameterSpec& s : specs)
    out.push_back({s.name, s.unit, s.min_value, s.max_value, s.default_value, s.description});
  return out;
}

// The per-contact state size of an effect whose state enum counts kCount doubles.
template <int kCount>
constexpr int StateSize() {
  static_assert(kCount >= 0 && kCount <= kMaxEffectState, "per-contact state too large");
  return kCount;
}

// Read-only kinematics of one contact, in SI units. For a particle-geometry contact j is the
// geometry: r_j = 0 (flat), m_eff = m_i, r_eff = r_i.
struct ContactFrame {
  Eigen::Vector3d n;          // Unit normal pointing from j to i (repulsion pushes i along +n).
  double overlap = 0;         // delta = r_i + r_j - distance (m); < 0 before touching.
  double r_i = 0, r_j = 0;    // Radii (m); r_j = 0 for geometry.
  double r_eff = 0;           // R* = r_i r_j / (r_i + r_j) (m).
  double m_eff = 0;           // m* (kg).
  double e_star = 0;          // Effective Young's modulus E* (Pa).
  double g_star = 0;          // Effective shear modulus G* (Pa).
  double vn = 0;              // Normal relative velocity (v_i - v_j).n at the contact (m/s), at
                              // the half step the base law's forces see, whether or not the
                              // energy budget is tracked (so forces never depend on it).
  Eigen::Vector3d omega_rel;  // omega_i - omega_j (rad/s).
  double dt = 0;              // Time step (s).
};

// What the stages compute. The base law fills the first block; a kNormalLaw effect may overwrite
// it; kForce effects add to the second block.
struct ContactTerms {
  // Normal law (positive = repulsive).
  double fn_elastic = 0;     // Elastic (or elasto-plastic) normal force (N).
  double sn = 0;             // Normal stiffness used for the damping coefficient (N/m).
  double st = 0;             // Tangential stiffness (N/m).
  double stored_normal = 0;  // Energy stored by the normal law (J).
  // Additions by kForce effects.
  double fn_extra = 0;        // Added normal force (N), positive = repulsive.
  Eigen::Vector3d torque_i;   // Torque on i (N m); j receives -torque_i.
  double coulomb_normal = 0;  // Normal force that sets the Coulomb limit (N), >= 0.
};

// The effect's contribution to the energy budget of one contact for this step.
struct EffectEnergy {
  double power_in = 0;  // Rate of work done by the particles on this effect (W).
  double stored = 0;    // Energy held by this effect now (J).
};

class ContactEffect {
 public:
  virtual ~ContactEffect() = default;
  virtual const EffectInfo& info() const = 0;

  // Separation (m, >= 0) below which the effect acts before the surfaces touch; 0 by default.
  virtual double InteractionRange(const double* /*params*/, const ContactFrame& /*frame*/) const {
    return 0.0;
  }

  // The normal dashpot the effect adds at a contact in the frame's state (its overlap and normal
  // speed frame.vn): c = |dF_n/dv_n| (N s/m, >= 0); 0 by default (no dashpot). An explicit
  // integrator is stable on a damped contact only below (2/omega)(sqrt(1 + zeta^2) - zeta),
  // zeta = c_total / (2 sqrt(S m*)), so a strong dashpot needs a smaller step than the Rayleigh
  // criterion gives: the engine scales the Rayleigh step by that bound's ratio with and without
  // the effects' dashpots (SimulationOptions::dashpot_overlap, dashpot_speed; simulation.h).
  virtual double NormalDashpot(const double* /*params*/, const ContactFrame& /*frame*/) const {
    return 0.0;
  }

  // Checks a parameter set beyond the per-parameter ranges (e.g. relations between them).
  virtual Status Validate(const double* /*params*/) const { return Status::Ok(); }

  // Checks a parameter set against the elastic law of the pair it is enabled on (e_star: the
  // pair's effective Young's modulus E*, Pa): an error where the effect's forces would overwhelm
  // the contact's stiffness (e.g. an attraction that pulls a particle deeper than its radius
  // before the Hertz force can hold it). Called by MaterialTable::Finalize on pairs whose normal
  // force is Hertz's (not on a pair with a normal-law effect, whose stiffness is its own).
  virtual Status CheckStiffness(const double* /*params*/, double /*e_star*/) const {
    return Status::Ok();
  }

  // Whether size_exponents make this parameter set scale-invariant; an error says why not (e.g.
  // a normal law whose stiffness the engine derives from E* with a non-Hertzian exponent).
  virtual Status CheckCoarseGraining(const double* /*params*/) const { return Status::Ok(); }

  // Computes the effect for one contact. `params` are in the order of info().parameters;
  // `state` holds info().state_size doubles, zero when the contact first forms; `terms` is read
  // and updated. Must be thread-safe, allocation-free and deterministic.
  virtual void Apply(const ContactFrame& frame, const double* params, double* state,
                     ContactTerms* terms, EffectEnergy* energy) const = 0;
};

// The catalogue of built-in effects. Each effect registers itself in its own source file
// (libs/dem/src/effects/*.cpp, SOILBIN_REGISTER_EFFECT(Class, order)); the build collects them
// in the order of their keys, which is the order effects run in within a contact (after the
// normal laws), so a key is part of the results: a new effect takes a key after the others.
class EffectCatalogue {
 public:
  static const EffectCatalogue& Get();
  const std::vector<std::unique_ptr<ContactEffect>>& effects() const { return effects_; }
  // nullptr when no effect has that name.
  const ContactEffect* Find(std::string_view name) const;
  // Index in effects() or -1.
  int IndexOf(std::string_view name) const;

 private:
  EffectCatalogue();
  std::vector<std::unique_ptr<ContactEffect>> effects_;
};

// Resolves a parameter map (name -> value) against an effect's parameter list: unknown names and
// out-of-range values are errors (message names the effect and parameter); missing ones take
// their default. Writes info().parameters.size() values into `out`.
Status ResolveEffectParameters(const ContactEffect& effect,
                               const std::vector<std::pair<std::string, double>>& given,
                               double* out);

}  // namespace soilbin::dem

#endif  // SOILBIN_DEM_EFFECT_H_
