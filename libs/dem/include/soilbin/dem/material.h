// Materials and material pairs: what the contact law needs to know about two touching bodies.
//
// Per material (particles and geometry alike): solid density rho (kg/m3), shear modulus G (Pa)
// and Poisson's ratio nu (-); Young's modulus E = 2 G (1 + nu). Per pair (a, b), symmetric:
// coefficient of restitution e, static (sliding) friction mu_s, rolling friction mu_r, and the
// effects enabled for the pair with their parameters, as in EDEM and DEM-Engine.
//
// Effective properties (Hertz-Mindlin, as in EDEM):
//   1/E* = (1 - nu_a^2)/E_a + (1 - nu_b^2)/E_b,   1/G* = (2 - nu_a)/G_a + (2 - nu_b)/G_b.
// Damping: F_d = -c sqrt(S m*) v, with S the current contact stiffness; EDEM's choice
//   c = 2 sqrt(5/6) |beta|,  beta = ln e / sqrt(ln^2 e + pi^2)        (DampingCalibration::kEdem)
// is velocity independent with the Hertz spring; integrating the dimensionless damped Hertz
// impact (RestitutionForDamping) shows it returns e to about 1e-4 over e = 0.01 ... 0.9.
// kExact keeps the same force law and solves for the c whose dimensionless impact returns exactly
// e (DampingForRestitution); it agrees with kEdem to four digits and is kept as the check.
#ifndef SOILBIN_DEM_MATERIAL_H_
#define SOILBIN_DEM_MATERIAL_H_

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "soilbin/core/status.h"
#include "soilbin/dem/effect.h"

namespace soilbin::dem {

enum class DampingCalibration { kEdem, kExact };
const char* ToString(DampingCalibration c);
Result<DampingCalibration> DampingCalibrationFromString(std::string_view s);

struct Material {
  std::string name;
  double density = 2500;       // Solid density (kg/m3).
  double shear_modulus = 1e7;  // G (Pa).
  double poisson_ratio = 0.3;  // nu (-), in [0, 0.5).
  double YoungsModulus() const { return 2.0 * shear_modulus * (1.0 + poisson_ratio); }
};

struct EffectSetting {
  std::string name;                                   // Catalogue name.
  std::vector<std::pair<std::string, double>> given;  // Parameters set in the scenario.
};

struct PairProperties {
  double restitution = 0.5;       // e in (0, 1].
  double friction = 0.5;          // Static (sliding) friction mu_s >= 0.
  double rolling_friction = 0.0;  // mu_r >= 0; the default "coefficient" of rolling effects.
  std::vector<EffectSetting> effects;
};

// One bound effect of a pair, with resolved parameters.
// How the contact law calls a bound effect: through ContactEffect::Apply (any effect), or, for
// the built-ins on the hot path of the usual bed, an inline copy of the same arithmetic with the
// energy terms compiled out when the ledger is off (set by MaterialTable::Finalize by name; the
// results are the same bits either way).
enum class EffectKernel { kVirtual, kRollingEpsd };

struct EffectBinding {
  const ContactEffect* effect = nullptr;
  EffectKernel kernel = EffectKernel::kVirtual;
  int catalogue_index = -1;
  int state_offset = 0;  // Into the contact's effect state.
  std::array<double, kMaxEffectParams> params{};
};

// Everything the kernel needs for one pair, precomputed (no lookups per contact).
struct PairModel {
  double e_star = 0, g_star = 0;
  double damping = 0;  // c in F_d = -c sqrt(S m*) v.
  double friction = 0;
  double rolling_friction = 0;
  double interaction_range_factor = 0;  // Unused by built-ins (range comes from effects).
  int num_effects = 0;
  bool has_normal_law = false;
  std::array<EffectBinding, kMaxEffectsPerPair> effects{};
};

class MaterialTable {
 public:
  MaterialTable() = default;

  // Adds a material; returns its index. Names must be unique.
  Result<int> AddMaterial(const Material& m);
  // Sets the pair (a, b) (and (b, a)). Unset pairs are an error at Finalize().
  Status SetPair(int a, int b, const PairProperties& p);
  Result<int> IndexOf(std::string_view name) const;

  // Validates, resolves effect parameters and precomputes every PairModel.
  Status Finalize(DampingCalibration calibration);

  int num_materials() const { return static_cast<int>(materials_.size()); }
  const Material& material(int i) const { return materials_[i]; }
  const PairProperties& pair(int a, int b) const { return pairs_[a * num_materials() + b]; }
  bool finalized() const { return finalized_; }
  const PairModel& model(int a, int b) const { return models_[a * num_materials() + b]; }
  // Catalogue indices of the effects enabled in any pair (sorted, unique).
  const std::vector<int>& active_effects() const { return active_effects_; }
  // Canonical text of everything in the table (for the scenario hash).
  std::string CanonicalText() const;

 private:
  std::vector<Material> materials_;
  std::vector<PairProperties> pairs_;
  std::vector<bool> pair_set_;
  std::vector<PairModel> models_;
  std::vector<int> active_effects_;
  bool finalized_ = false;
};

// EDEM's damping coefficient c = 2 sqrt(5/6) |ln e| / sqrt(ln^2 e + pi^2).
double EdemDampingCoefficient(double restitution);
// Restitution of a Hertz impact with damping F_d = -c sqrt(S m*) v (dimensionless, exact up to
// the integrator's 1e-6 accuracy; independent of impact speed, masses and stiffness).
double RestitutionForDamping(double c);
// Inverse of RestitutionForDamping by bisection (e in (0, 1]).
double DampingForRestitution(double restitution);

// Rayleigh time step (s) of a sphere: pi R sqrt(rho / G) / (0.1631 nu + 0.8766).
double RayleighTimeStep(double radius, const Material& m);

}  // namespace soilbin::dem

#endif  // SOILBIN_DEM_MATERIAL_H_
