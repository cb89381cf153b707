#include "soilbin/calibration_tests/bed.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <optional>

#include "soilbin/core/progress.h"
#include "soilbin/dem/material.h"

namespace soilbin::calibration_tests {
namespace {

constexpr double kPouredSolidFraction = 0.59;

// SplitMix64 (Steele, Lea, Flood 2014): the bed's random numbers, from the seed alone.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  double Uniform() {  // [0, 1)
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-53;
  }

 private:
  std::uint64_t state_;
};

std::uint64_t Fnv1a(std::string_view text) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

void AddQuad(std::vector<dem::Triangle>* t, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
             const Eigen::Vector3d& c, const Eigen::Vector3d& d) {
  t->push_back({{a, b, c}});
  t->push_back({{a, c, d}});
}

Eigen::Vector3d Ring(double radius, double angle, double z) {
  return {radius * std::cos(angle), radius * std::sin(angle), z};
}

// A flat annulus (inner radius may be 0: a disk) at height z; `up` orients the normals.
void AddAnnulus(std::vector<dem::Triangle>* t, double r_in, double r_out, double z, int segments,
                bool up) {
  for (int i = 0; i < segments; ++i) {
    const double a0 = 2 * std::numbers::pi * i / segments,
                 a1 = 2 * std::numbers::pi * (i + 1) / segments;
    const Eigen::Vector3d o0 = Ring(r_out, a0, z), o1 = Ring(r_out, a1, z);
    if (r_in <= 0) {
      const Eigen::Vector3d c(0, 0, z);
      if (up) {
        t->push_back({{c, o0, o1}});
      } else {
        t->push_back({{c, o1, o0}});
      }
      continue;
    }
    const Eigen::Vector3d i0 = Ring(r_in, a0, z), i1 = Ring(r_in, a1, z);
    if (up) {
      AddQuad(t, i0, o0, o1, i1);
    } else {
      AddQuad(t, i0, i1, o1, o0);
    }
  }
}

std::string BedText(const dem::Scenario& m, const MaterialRoles& roles, const BedOptions& b,
                    const NumericsOptions& n) {
  dem::Scenario s;
  s.materials = m.materials;
  s.pairs = m.pairs;
  s.options.damping = m.options.damping;
  return fmt::format(
      "{}\nroles {} {}\nbed d={:.17g} spread={:.17g} D={:.17g} H={:.17g} ffs={:.17g} "
      "vs={:.17g} tmin={:.17g} tmax={:.17g} seed={}\nnum rf={:.17g} seg={}\n",
      s.CanonicalText(), roles.soil, roles.ContainerMaterial(), b.particle_diameter,
      b.diameter_spread, b.container_diameter, b.bed_height, b.fill_friction_scale, b.settle_speed,
      b.settle_min_time, b.settle_max_time, b.seed, n.rayleigh_fraction, n.segments);
}

void FinishBed(const BedOptions& b, double solid_density, PreparedBed* bed) {
  const double radius = 0.5 * b.container_diameter;
  double mass = 0, dsum = 0;
  for (const auto& p : bed->particles) {
    mass += solid_density * 4.0 / 3.0 * std::numbers::pi * p.radius * p.radius * p.radius;
    dsum += 2 * p.radius;
  }
  bed->container_diameter = b.container_diameter;
  bed->solid_density = solid_density;
  bed->particle_diameter = bed->particles.empty() ? 0 : dsum / bed->particles.size();
  bed->surface_height = SurfaceHeight(bed->particles, 0.8 * radius, 2 * b.particle_diameter);
  const double volume = std::numbers::pi * radius * radius * bed->surface_height;
  bed->bulk_density = volume > 0 ? mass / volume : 0;
  bed->solid_fraction = bed->bulk_density / solid_density;
}

}  // namespace

bool NumericsOptions::IsValid(std::string* error) const {
  auto fail = [&](std::string m) {
    if (error) *error = std::move(m);
    return false;
  };
  if (!(rayleigh_fraction > 0 && rayleigh_fraction <= 0.5))
    return fail(fmt::format("rayleigh_fraction {} is outside (0, 0.5]", rayleigh_fraction));
  if (segments < 8 || segments > 1024)
    return fail(fmt::format("segments {} is outside 8..1024", segments));
  if (num_threads < 0) return fail("num_threads must be >= 0");
  return true;
}

bool BedOptions::IsValid(std::string* error) const {
  auto fail = [&](std::string m) {
    if (error) *error = std::move(m);
    return false;
  };
  if (!(particle_diameter > 0 && particle_diameter < 0.05))
    return fail(fmt::format("bed particle_diameter {} m is outside (0, 0.05)", particle_diameter));
  if (!(diameter_spread >= 0 && diameter_spread < 0.5))
    return fail(fmt::format("bed diameter_spread {} is outside [0, 0.5)", diameter_spread));
  if (!(container_diameter >= 4 * particle_diameter))
    return fail(fmt::format("bed container_diameter {} m is less than 4 particle diameters",
                            container_diameter));
  if (!(bed_height >= 3 * particle_diameter))
    return fail(fmt::format("bed bed_height {} m is less than 3 particle diameters", bed_height));
  if (!(fill_friction_scale >= 0 && fill_friction_scale <= 1))
    return fail(fmt::format("bed fill_friction_scale {} is outside [0, 1]", fill_friction_scale));
  if (!(settle_speed > 0)) return fail("bed settle_speed must be > 0");
  if (!(settle_min_time >= 0 && settle_max_time > settle_min_time))
    return fail("bed settle times must satisfy 0 <= settle_min_time < settle_max_time");
  return true;
}

Result<dem::MaterialTable> MaterialsOf(const dem::Scenario& s) {
  dem::MaterialTable table;
  for (const dem::Material& m : s.materials) {
    auto r = table.AddMaterial(m);
    if (!r.ok()) return r.status().WithContext("soil model '" + s.name + "'");
  }
  for (const dem::Scenario::Pair& p : s.pairs) {
    SOILBIN_ASSIGN_OR_RETURN(const int a, table.IndexOf(p.a));
    SOILBIN_ASSIGN_OR_RETURN(const int b, table.IndexOf(p.b));
    SOILBIN_RETURN_IF_ERROR(table.SetPair(a, b, p.properties));
  }
  Status st = table.Finalize(s.options.damping);
  if (!st.ok()) return st.WithContext("soil model '" + s.name + "'");
  return table;
}

dem::SimulationOptions TestSimulationOptions(const dem::Scenario& soil_model,
                                             const NumericsOptions& n,
                                             const Eigen::Vector3d& domain_min,
                                             const Eigen::Vector3d& domain_max) {
  dem::SimulationOptions o = soil_model.options;
  o.time_step = 0;
  o.rayleigh_fraction = n.rayleigh_fraction * StiffnessStepFactor(soil_model);
  o.max_rayleigh_fraction = std::max(o.max_rayleigh_fraction, n.rayleigh_fraction);
  o.num_threads = n.num_threads;
  o.track_energy = false;
  o.skin = 0;
  o.domain_min = domain_min;
  o.domain_max = domain_max;
  return o;
}

double StiffnessStepFactor(const dem::Scenario& soil_model) {
  double factor = 1.0;
  for (const auto& pair : soil_model.pairs) {
    for (const auto& e : pair.properties.effects) {
      if (e.name != "eepa") continue;
      double lambda = 0.5;  // The catalogue's default contact_plasticity_ratio.
      for (const auto& [k, v] : e.given) {
        if (k == "contact_plasticity_ratio") lambda = v;
      }
      factor = std::min(factor, std::sqrt(1.0 - lambda));
    }
  }
  return factor;
}

double InertialNumber(double speed, double tool_size, double d, double rho, double p) {
  if (!(p > 0) || !(tool_size > 0)) return 0;
  return std::abs(speed) / tool_size * d * std::sqrt(rho / p);
}

double MeanSpeed(const dem::Simulation& sim) {
  const dem::ParticleArrays& p = sim.particles();
  if (p.size() == 0) return 0;
  double s = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    s += std::sqrt(p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
  return s / static_cast<double>(p.size());
}

double Trapezoid(const std::vector<double>& x, const std::vector<double>& y) {
  double sum = 0;
  for (std::size_t i = 1; i < x.size() && i < y.size(); ++i)
    sum += 0.5 * (y[i] + y[i - 1]) * (x[i] - x[i - 1]);
  return sum;
}

double SurfaceHeight(const std::vector<dem::ParticleSpec>& particles, double radius, double cell) {
  std::map<std::pair<int, int>, double> top;
  for (const auto& p : particles) {
    const int i = static_cast<int>(std::floor(p.position.x() / cell));
    const int j = static_cast<int>(std::floor(p.position.y() / cell));
    const double cx = (i + 0.5) * cell, cy = (j + 0.5) * cell;
    if (cx * cx + cy * cy > radius * radius) continue;
    const double h = p.position.z() + p.radius;
    auto [it, inserted] = top.emplace(std::make_pair(i, j), h);
    if (!inserted) it->second = std::max(it->second, h);
  }
  if (top.empty()) return 0;
  double s = 0;
  for (const auto& [k, h] : top) s += h;
  return s / static_cast<double>(top.size());
}

std::vector<dem::Triangle> CylinderTube(double radius, double z0, double z1, int segments) {
  std::vector<dem::Triangle> t;
  for (int i = 0; i < segments; ++i) {
    const double a0 = 2 * std::numbers::pi * i / segments,
                 a1 = 2 * std::numbers::pi * (i + 1) / segments;
    AddQuad(&t, Ring(radius, a0, z0), Ring(radius, a1, z0), Ring(radius, a1, z1),
            Ring(radius, a0, z1));
  }
  return t;
}

std::vector<dem::Triangle> ClosedCylinder(double radius, double thickness, int segments) {
  std::vector<dem::Triangle> t = CylinderTube(radius, 0, thickness, segments);
  AddAnnulus(&t, 0, radius, 0, segments, false);
  AddAnnulus(&t, 0, radius, thickness, segments, true);
  return t;
}

std::vector<dem::Triangle> ConeOnShaft(double base_radius, double apex_angle_deg,
                                       double shaft_radius, double shaft_length, int segments) {
  const double h = base_radius / std::tan(0.5 * apex_angle_deg * std::numbers::pi / 180.0);
  std::vector<dem::Triangle> t;
  const Eigen::Vector3d apex(0, 0, 0);
  for (int i = 0; i < segments; ++i) {
    const double a0 = 2 * std::numbers::pi * i / segments,
                 a1 = 2 * std::numbers::pi * (i + 1) / segments;
    t.push_back({{apex, Ring(base_radius, a1, h), Ring(base_radius, a0, h)}});
  }
  if (shaft_radius < base_radius) AddAnnulus(&t, shaft_radius, base_radius, h, segments, true);
  std::vector<dem::Triangle> shaft = CylinderTube(shaft_radius, h, h + shaft_length, segments);
  t.insert(t.end(), shaft.begin(), shaft.end());
  AddAnnulus(&t, 0, shaft_radius, h + shaft_length, segments, true);
  return t;
}

Result<PreparedBed> PrepareBed(const dem::Scenario& soil_model, const MaterialRoles& roles,
                               const BedOptions& b, const NumericsOptions& n) {
  std::string why;
  if (!b.IsValid(&why) || !n.IsValid(&why)) return InvalidArgumentError(why);
  const auto wall_start = std::chrono::steady_clock::now();
  // The fill uses the soil model with the soil-soil friction scaled.
  dem::Scenario fill = soil_model;
  for (auto& p : fill.pairs) {
    if (p.a == roles.soil && p.b == roles.soil) p.properties.friction *= b.fill_friction_scale;
  }
  SOILBIN_ASSIGN_OR_RETURN(dem::MaterialTable table, MaterialsOf(fill));
  SOILBIN_ASSIGN_OR_RETURN(const int soil, table.IndexOf(roles.soil));
  SOILBIN_ASSIGN_OR_RETURN(const int wall, table.IndexOf(roles.ContainerMaterial()));
  const double solid_density = table.material(soil).density;

  PreparedBed bed;
  bed.hash = Fnv1a(BedText(soil_model, roles, b, n));
  std::filesystem::path cache;
  if (!b.cache_directory.empty()) {
    cache = b.cache_directory / fmt::format("bed_{:016x}.ckpt", bed.hash);
    std::error_code ec;
    if (std::filesystem::exists(cache, ec)) {
      auto parts = dem::ReadCheckpointParticles(cache);
      if (!parts.ok()) return parts.status().WithContext("bed cache " + cache.string());
      bed.particles = std::move(parts).value();
      for (auto& p : bed.particles) p.material = soil;
      bed.from_cache = true;
      FinishBed(b, solid_density, &bed);
      return bed;
    }
  }

  // Loose staggered lattice: xy spacing 1.2 d_max, layers d_max apart, alternate layers shifted
  // by half a spacing, jittered by up to 0.08 d_max in x and y.
  const double d = b.particle_diameter;
  const double d_max = d * (1 + b.diameter_spread);
  const double radius = 0.5 * b.container_diameter;
  const double mean_volume =
      std::numbers::pi / 6 * d * d * d * (1 + b.diameter_spread * b.diameter_spread);
  const auto target = static_cast<std::size_t>(std::llround(
      kPouredSolidFraction * std::numbers::pi * radius * radius * b.bed_height / mean_volume));
  const double s = 1.2 * d_max;
  const double r_allowed = radius - 0.5 * d_max - 0.1 * d_max;
  SplitMix64 rng(b.seed);
  std::vector<dem::ParticleSpec> specs;
  double z = 0.5 * d_max + 0.1 * d_max;
  for (int layer = 0; specs.size() < target; ++layer) {
    const double shift = (layer % 2) * 0.5 * s;
    const int k = static_cast<int>(std::ceil(radius / s)) + 1;
    for (int i = -k; i <= k && specs.size() < target; ++i) {
      for (int j = -k; j <= k && specs.size() < target; ++j) {
        const double x = i * s + shift, y = j * s + shift;
        if (x * x + y * y > r_allowed * r_allowed) continue;
        dem::ParticleSpec p;
        const double u = rng.Uniform();
        p.radius = 0.5 * d * (1 + b.diameter_spread * (2 * u - 1));
        const double jx = 0.08 * d_max * (2 * rng.Uniform() - 1);
        const double jy = 0.08 * d_max * (2 * rng.Uniform() - 1);
        p.position = {x + jx, y + jy, z};
        if (p.position.head<2>().norm() > r_allowed) p.position.head<2>() *= 0.98;
        p.material = soil;
        specs.push_back(p);
      }
    }
    z += d_max;
  }
  const double column_top = z + d_max;
  const double margin = 2 * d_max;
  auto sim = std::make_unique<dem::Simulation>(
      table, TestSimulationOptions(
                 fill, n, Eigen::Vector3d(-radius - margin, -radius - margin, -margin),
                 Eigen::Vector3d(radius + margin, radius + margin, column_top + margin)));
  dem::Geometry floor;
  floor.name = "floor";
  floor.material = wall;
  SOILBIN_RETURN_IF_ERROR(sim->AddGeometry(floor));
  SOILBIN_ASSIGN_OR_RETURN(dem::TriangleMesh tube, dem::TriangleMesh::FromTriangles(CylinderTube(
                                                       radius, 0, column_top, n.segments)));
  dem::Geometry wall_geo;
  wall_geo.name = "container";
  wall_geo.kind = dem::Geometry::Kind::kMesh;
  wall_geo.material = wall;
  wall_geo.mesh = std::make_shared<const dem::TriangleMesh>(std::move(tube));
  SOILBIN_RETURN_IF_ERROR(sim->AddGeometry(wall_geo));
  for (const auto& p : specs) SOILBIN_RETURN_IF_ERROR(sim->AddParticle(p));
  SOILBIN_RETURN_IF_ERROR(sim->Initialize());

  const std::int64_t chunk = 200;
  const auto max_steps = static_cast<std::int64_t>(std::ceil(b.settle_max_time / sim->time_step()));
  std::optional<ProgressBar> bar;
  if (n.progress) bar.emplace(max_steps, "settling steps");
  bool settled = false;
  while (sim->step_count() < max_steps) {
    Status st = sim->Step(chunk);
    if (!st.ok()) return st.WithContext("settling the bed");
    if (bar) bar->Advance(chunk);
    if (sim->time() >= b.settle_min_time && MeanSpeed(*sim) < b.settle_speed) {
      settled = true;
      break;
    }
  }
  if (!settled) {
    return FailedPreconditionError(fmt::format(
        "the bed did not settle within {} s (mean speed {:.3g} m/s, wanted < {} m/s); raise "
        "settle_max_time or settle_speed",
        b.settle_max_time, MeanSpeed(*sim), b.settle_speed));
  }
  if (!cache.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(b.cache_directory, ec);
    SOILBIN_RETURN_IF_ERROR(sim->SaveCheckpoint(cache, bed.hash));
  }
  const dem::ParticleArrays& pa = sim->particles();
  // In id order, so the bed is the same sequence whatever the spatial sorting did.
  std::vector<std::size_t> order(pa.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t c) { return pa.id[a] < pa.id[c]; });
  bed.particles.reserve(pa.size());
  for (std::size_t i : order) {
    dem::ParticleSpec p;
    p.position = {pa.x[i], pa.y[i], pa.z[i]};
    p.velocity = {pa.vx[i], pa.vy[i], pa.vz[i]};
    p.angular_velocity = {pa.wx[i], pa.wy[i], pa.wz[i]};
    p.radius = pa.radius[i];
    p.material = soil;
    bed.particles.push_back(p);
  }
  bed.settle_time = sim->time();
  bed.steps = sim->step_count();
  bed.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  FinishBed(b, solid_density, &bed);
  return bed;
}

}  // namespace soilbin::calibration_tests
