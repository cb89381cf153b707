#include "soilbin/dem/simulation.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "contact_law.h"
#include "simulation_impl.h"
#include "soilbin/core/logging.h"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace soilbin::dem {

using internal::ContactEnergyOut;
using internal::ContactInput;
using internal::ContactOut;
using internal::ContactState;

const char* ToString(Precision p) {
  switch (p) {
    case Precision::kDouble:
      return "double";
    case Precision::kMixed:
      return "mixed";
  }
  return "?";
}

Result<Precision> PrecisionFromString(std::string_view s) {
  if (s == "double") return Precision::kDouble;
  if (s == "mixed") return Precision::kMixed;
  return InvalidArgumentError(fmt::format("precision '{}': expected double or mixed", s));
}

void ParticleArrays::Resize(std::size_t n) {
  id.resize(n);
  material.resize(n);
  for (auto* v : {&radius, &inv_mass, &inv_inertia, &x,  &y,  &z,  &vx, &vy, &vz, &wx, &wy,
                  &wz,     &fx,       &fy,          &fz, &tx, &ty, &tz, &x0, &y0, &z0}) {
    v->resize(n, 0.0);
  }
  contacts.resize(n, 0);
}

bool SimulationOptions::IsValid(std::string* error) const {
  auto fail = [&](std::string m) {
    *error = std::move(m);
    return false;
  };
  if (!(time_step >= 0)) return fail("time_step must be >= 0 (0: from the Rayleigh step)");
  if (!(rayleigh_fraction > 0 && rayleigh_fraction <= 1))
    return fail("rayleigh_fraction in (0, 1]");
  if (!(max_rayleigh_fraction > 0 && max_rayleigh_fraction <= 1)) {
    return fail("max_rayleigh_fraction in (0, 1]");
  }
  if (!(dashpot_overlap > 0 && dashpot_overlap <= 1)) return fail("dashpot_overlap in (0, 1]");
  if (!(dashpot_speed > 0) || !std::isfinite(dashpot_speed)) return fail("dashpot_speed > 0");
  if (!gravity.allFinite()) return fail("gravity must be finite");
  if (!(skin >= 0)) return fail("skin must be >= 0");
  if (sort_interval < 0) return fail("sort_interval must be >= 0");
  if (num_threads < 0) return fail("num_threads must be >= 0");
  if (scatter_chunk < 1) return fail("scatter_chunk must be >= 1");
  if (health_interval < 1) return fail("health_interval must be >= 1");
  if (!(max_speed > 0) || !(runaway_factor > 1)) return fail("max_speed > 0, runaway_factor > 1");
  if (precision != Precision::kDouble && precision != Precision::kMixed) {
    return fail("precision must be double or mixed");
  }
  if (!(domain_max.array() > domain_min.array()).all())
    return fail("domain_max must exceed domain_min");
  if (active_zone.enabled &&
      (!(active_zone.rest_speed > 0) || !(active_zone.wake_distance >= 0) ||
       !std::isfinite(active_zone.wake_distance) || active_zone.interval < 1)) {
    return fail("active_zone: rest_speed > 0, wake_distance >= 0 and interval >= 1");
  }
  return true;
}

double EnergyBudget::Total() const {
  double t = kinetic_translational + kinetic_rotational + potential_gravity + elastic_normal +
             elastic_tangential + dissipated_damping + dissipated_friction;
  for (double e : effect_stored) t += e;
  for (double e : effect_dissipated) t += e;
  return t;
}

Simulation::Simulation(MaterialTable materials, SimulationOptions options)
    : materials_(std::move(materials)), options_(options), impl_(std::make_unique<Impl>()) {}

Simulation::~Simulation() = default;

Status Simulation::AddParticle(const ParticleSpec& s) {
  if (initialized_) return FailedPreconditionError("particles are added before Initialize()");
  if (s.material < 0 || s.material >= materials_.num_materials()) {
    return InvalidArgumentError(fmt::format("particle: unknown material index {}", s.material));
  }
  if (!(s.radius > 0) || !s.position.allFinite() || !s.velocity.allFinite()) {
    return InvalidArgumentError("particle: radius must be > 0 and the state finite");
  }
  const std::size_t i = p_.size();
  p_.Resize(i + 1);
  const Material& m = materials_.material(s.material);
  const double mass = m.density * 4.0 / 3.0 * std::numbers::pi * s.radius * s.radius * s.radius;
  p_.id[i] = static_cast<std::int64_t>(i);
  p_.material[i] = s.material;
  p_.radius[i] = s.radius;
  p_.inv_mass[i] = 1.0 / mass;
  p_.inv_inertia[i] = 1.0 / (0.4 * mass * s.radius * s.radius);
  p_.x[i] = p_.x0[i] = s.position.x();
  p_.y[i] = p_.y0[i] = s.position.y();
  p_.z[i] = p_.z0[i] = s.position.z();
  p_.vx[i] = s.velocity.x();
  p_.vy[i] = s.velocity.y();
  p_.vz[i] = s.velocity.z();
  p_.wx[i] = s.angular_velocity.x();
  p_.wy[i] = s.angular_velocity.y();
  p_.wz[i] = s.angular_velocity.z();
  return Status::Ok();
}

Status Simulation::AddGeometry(Geometry g) {
  if (initialized_) return FailedPreconditionError("geometry is added before Initialize()");
  if (g.material < 0 || g.material >= materials_.num_materials()) {
    return InvalidArgumentError(fmt::format("geometry '{}': unknown material", g.name));
  }
  if (g.kind == Geometry::Kind::kPlane) {
    if (!(g.normal.norm() > 0)) return InvalidArgumentError("plane '" + g.name + "': zero normal");
    g.normal.normalize();
  } else if (!g.mesh) {
    return InvalidArgumentError("mesh geometry '" + g.name + "' without a mesh");
  }
  geometries_.push_back(std::move(g));
  return Status::Ok();
}

double Simulation::DashpotStepFactor(std::string* limiting) const {
  // The smallest sphere of each particle material: the lightest, so the most damped contact
  // (c grows with R* delta ~ r^2, sqrt(S m*) with r^(5/2)).
  const int nm = materials_.num_materials();
  std::vector<double> r_small(nm, std::numeric_limits<double>::infinity()), m_small(nm, 0.0);
  for (std::size_t i = 0; i < p_.size(); ++i) {
    const int a = p_.material[i];
    if (p_.radius[i] < r_small[a]) {
      r_small[a] = p_.radius[i];
      m_small[a] = 1.0 / p_.inv_mass[i];
    }
  }
  auto bound = [](double z) { return std::sqrt(1.0 + z * z) - z; };
  double factor = 1.0;
  // One contact of particle material a with material b (rb = 0: geometry, flat and immobile).
  auto check = [&](int a, int b, double rb, double mb) {
    const PairModel& pm = materials_.model(a, b);
    if (pm.num_effects == 0) return;
    const double ra = r_small[a], ma = m_small[a];
    ContactFrame f;
    f.n = Eigen::Vector3d::UnitZ();
    f.omega_rel = Eigen::Vector3d::Zero();
    f.r_i = ra;
    f.r_j = rb;
    f.r_eff = rb > 0 ? ra * rb / (ra + rb) : ra;
    f.m_eff = mb > 0 ? ma * mb / (ma + mb) : ma;
    f.overlap = options_.dashpot_overlap * (rb > 0 ? std::min(ra, rb) : ra);
    f.e_star = pm.e_star;
    f.g_star = pm.g_star;
    f.vn = -options_.dashpot_speed;  // Approaching.
    double c = 0.0;
    for (int k = 0; k < pm.num_effects; ++k) {
      c += pm.effects[k].effect->NormalDashpot(pm.effects[k].params.data(), f);
    }
    if (!(c > 0.0)) return;
    const double stiffness = 2.0 * pm.e_star * std::sqrt(f.r_eff * f.overlap);
    const double z0 = 0.5 * pm.damping;  // F_d = -c0 sqrt(S m*) v: damping ratio c0 / 2.
    const double z = z0 + c / (2.0 * std::sqrt(stiffness * f.m_eff));
    const double ratio = bound(z) / bound(z0);
    if (ratio < factor) {
      factor = ratio;
      *limiting = fmt::format(
          "the effects' normal dashpot on {}-{} contacts, {:.4g} N s/m at {:.3g} mm overlap and "
          "{:.3g} m/s, takes the damping ratio from {:.3g} to {:.3g}",
          materials_.material(a).name,
          rb > 0 ? materials_.material(b).name : materials_.material(b).name + " (geometry)", c,
          1e3 * f.overlap, options_.dashpot_speed, z0, z);
    }
  };
  for (int a = 0; a < nm; ++a) {
    if (!std::isfinite(r_small[a])) continue;
    for (int b = 0; b < nm; ++b) {
      if (std::isfinite(r_small[b])) check(a, b, r_small[b], m_small[b]);
    }
  }
  for (const Geometry& g : geometries_) {
    for (int a = 0; a < nm; ++a) {
      if (std::isfinite(r_small[a])) check(a, g.material, 0.0, 0.0);
    }
  }
  return factor;
}

Status Simulation::Initialize() {
  if (initialized_) return FailedPreconditionError("Initialize() called twice");
  std::string error;
  if (!options_.IsValid(&error)) return InvalidArgumentError("simulation options: " + error);
  if (!materials_.finalized()) return FailedPreconditionError("material table not finalized");
  rayleigh_dt_ = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p_.size(); ++i) {
    rayleigh_dt_ =
        std::min(rayleigh_dt_, RayleighTimeStep(p_.radius[i], materials_.material(p_.material[i])));
  }
  std::string limiting;
  stable_dt_ = rayleigh_dt_ * DashpotStepFactor(&limiting);
  dt_ = options_.time_step > 0 ? options_.time_step : options_.rayleigh_fraction * stable_dt_;
  if (!std::isfinite(dt_)) return InvalidArgumentError("no particles and no time_step given");
  if (dt_ > options_.max_rayleigh_fraction * stable_dt_) {
    if (stable_dt_ < rayleigh_dt_) {
      return InvalidArgumentError(fmt::format(
          "time step {:.4g} s is {:.0f}% of the stable step {:.4g} s ({}; the Rayleigh step is "
          "{:.4g} s); the largest allowed (max_rayleigh_fraction {}) is {:.4g} s",
          dt_, 100.0 * dt_ / stable_dt_, stable_dt_, limiting, rayleigh_dt_,
          options_.max_rayleigh_fraction, options_.max_rayleigh_fraction * stable_dt_));
    }
    return InvalidArgumentError(fmt::format(
        "time step {:.4g} s is {:.0f}% of the Rayleigh time step {:.4g} s; the largest allowed "
        "(max_rayleigh_fraction {}) is {:.4g} s",
        dt_, 100.0 * dt_ / rayleigh_dt_, rayleigh_dt_, options_.max_rayleigh_fraction,
        options_.max_rayleigh_fraction * rayleigh_dt_));
  }
  loads_.assign(geometries_.size(), GeometryLoad{});
  SOILBIN_RETURN_IF_ERROR(impl_->Setup(this));
  impl_->ComputeForces(this, /*accumulate=*/false);
  initial_energy_ = Energy().Total();
  initialized_ = true;
  return Status::Ok();
}

Status Simulation::Step(std::int64_t steps) {
  if (!initialized_) return FailedPreconditionError("Step() before Initialize()");
  for (std::int64_t s = 0; s < steps; ++s) {
    SOILBIN_RETURN_IF_ERROR(impl_->Advance(this));
    ++step_;
    time_ = static_cast<double>(step_) * dt_;
    ++stats_.steps;
    if (step_ % options_.health_interval == 0) SOILBIN_RETURN_IF_ERROR(impl_->CheckHealth(this));
  }
  return Status::Ok();
}

EnergyBudget Simulation::Energy() const { return impl_->Energy(this); }

const std::vector<std::uint8_t>& Simulation::frozen() const { return impl_->zone.frozen; }

double Simulation::BytesPerParticle() const {
  if (p_.size() == 0) return 0.0;
  return static_cast<double>(impl_->Bytes(this)) / static_cast<double>(p_.size());
}

}  // namespace soilbin::dem
