// Bed preparation: fill, settle, compact, measure, cache (soil_bin.h, docs/soil-bin.md).
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <thread>

#include "internal.h"
#include "soilbin/core/check.h"
#include "soilbin/core/file_util.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/progress.h"
#include "soilbin/core/sha256.h"
#include "soilbin/soil_bin/soil_bin.h"

namespace soilbin::soil_bin {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The model at the run's particle size (IsValid has checked that it scales), with the mirror
// plane's material when the bin has one.
dem::Scenario RunSizePhysics(const BinSettings& s) {
  dem::Scenario sc = s.physics;
  const Status st = ToRunSize(s, &sc);
  SOILBIN_CHECK(st.ok()) << st.ToString();
  AddMirrorMaterial(s, &sc);
  return sc;
}

double MeanParticleMass(const BinSettings& s, double solid_density) {
  // E[d^3] for d uniform in [a, b]: (b^4 - a^4) / (4 (b - a)).
  const double a = s.particle_diameter * (1 - s.diameter_spread);
  const double b = s.particle_diameter * (1 + s.diameter_spread);
  const double ed3 = b > a ? (std::pow(b, 4) - std::pow(a, 4)) / (4 * (b - a)) : std::pow(a, 3);
  return solid_density * std::numbers::pi / 6.0 * ed3;
}

// The settle stage: lattice fill dropped into the box.
dem::Scenario SettleScenario(const BinSettings& s, double solid_density) {
  dem::Scenario sc = RunSizePhysics(s);
  sc.name = s.name + "_bed_settle";
  sc.particles.clear();
  sc.geometry.clear();
  sc.output = {};
  const double d = s.particle_diameter;
  const double dmax = d * (1 + s.diameter_spread);
  if (s.preparation_friction >= 0) {
    for (auto& p : sc.pairs) {
      if (p.a == s.soil_material && p.b == s.soil_material) {
        p.properties.friction = s.preparation_friction;
      }
    }
  }
  const double m = MeanParticleMass(s, solid_density);
  const long long n =
      std::llround(s.target_bulk_density * s.length * s.SimulatedWidth() * s.bed_height / m);
  const double a = 1.13 * dmax;
  const long long per_layer =
      static_cast<long long>(std::floor((s.length - 0.5 * a) / a)) *
      static_cast<long long>(std::floor((s.SimulatedWidth() - 0.5 * a) / a));
  const long long layers = (n + per_layer - 1) / std::max(1LL, per_layer);
  dem::ParticleSourceSpec src;
  src.kind = dem::ParticleSourceSpec::Kind::kLattice;
  src.material = s.soil_material;
  src.min = Eigen::Vector3d(0.25 * a, s.YMin() + 0.25 * a, 0.25 * a);
  src.max = Eigen::Vector3d(s.length - 0.25 * a, s.width - 0.25 * a, (layers + 0.5) * a);
  src.count = static_cast<int>(n);
  src.diameter.distribution = dem::SizeDistribution::kUniform;
  src.diameter.min = d * (1 - s.diameter_spread);
  src.diameter.max = dmax;
  src.diameter.value = d;
  src.jitter = 0.02 * d;
  sc.particles.push_back(src);
  sc.geometry = BinWalls(s, std::max(s.height, src.max.z() + a), s.tool_material);
  sc.options.domain_min = Eigen::Vector3d(-2 * dmax, s.YMin() - 2 * dmax, -2 * dmax);
  sc.options.domain_max =
      Eigen::Vector3d(s.length + 2 * dmax, s.width + 2 * dmax, src.max.z() + 1.0);
  sc.duration = s.settle_time;
  sc.steps = 0;
  // The bin's `threads` (or --threads), as the runs use; the model file's own count is for the
  // model alone. Not in the cache key: the engine's sums have one fixed order, so the bed is
  // bit-identical on any thread count (BedThreadsTest).
  sc.options.num_threads = s.num_threads;
  return sc;
}

Status RunFor(dem::Simulation* sim, double seconds, ProgressBar* bar) {
  const auto steps = static_cast<std::int64_t>(std::llround(seconds / sim->time_step()));
  constexpr std::int64_t kChunk = 200;
  for (std::int64_t done = 0; done < steps;) {
    const std::int64_t k = std::min(kChunk, steps - done);
    SOILBIN_RETURN_IF_ERROR(sim->Step(k));
    done += k;
    if (bar) bar->Advance(k);
  }
  return Status::Ok();
}

}  // namespace

BedMeasure MeasureBed(const dem::ParticleArrays& p, const BinSettings& s, double solid_density) {
  BedMeasure m;
  const double cell = s.particle_diameter;
  const int nx = std::max(1, static_cast<int>(s.length / cell));
  const double y_min = s.YMin(), width = s.SimulatedWidth();
  const int ny = std::max(1, static_cast<int>(width / cell));
  std::vector<double> top(static_cast<std::size_t>(nx) * ny, -1.0);
  double mass = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius[i];
    mass += solid_density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    const int cx = std::clamp(static_cast<int>(p.x[i] / cell), 0, nx - 1);
    const int cy = std::clamp(static_cast<int>((p.y[i] - y_min) / cell), 0, ny - 1);
    double& t = top[static_cast<std::size_t>(cy) * nx + cx];
    t = std::max(t, p.z[i] + r);
  }
  double sum = 0;
  int cols = 0;
  for (double t : top) {
    if (t > 0) {
      sum += t;
      ++cols;
    }
  }
  m.mass = mass;
  m.surface_height = cols > 0 ? sum / cols : 0.0;
  m.bulk_density = m.surface_height > 0 ? mass / (s.length * width * m.surface_height) : 0.0;
  // Core: the middle half in x and y, 20-80 % of the height; particles by their centres.
  const double x0 = 0.25 * s.length, x1 = 0.75 * s.length, y0 = y_min + 0.25 * width,
               y1 = y_min + 0.75 * width, z0 = 0.2 * m.surface_height, z1 = 0.8 * m.surface_height;
  double core = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.x[i] >= x0 && p.x[i] < x1 && p.y[i] >= y0 && p.y[i] < y1 && p.z[i] >= z0 && p.z[i] < z1) {
      const double r = p.radius[i];
      core += solid_density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    }
  }
  const double vol = (x1 - x0) * (y1 - y0) * (z1 - z0);
  m.core_bulk_density = vol > 0 ? core / vol : 0.0;
  return m;
}

double SolidDensity(const BinSettings& s) {
  for (const auto& mat : s.physics.materials) {
    if (mat.name == s.soil_material) return mat.density;
  }
  return 0.0;
}

dem::Scenario BedScenario(const BinSettings& s) {
  // The settle scenario plus the compaction settings in its name: one hash for the whole
  // preparation (the compaction stage is derived from it deterministically).
  dem::Scenario sc = SettleScenario(s, SolidDensity(s));
  sc.name = fmt::format(
      "{}_bed;target={};H={};compact={};plate={};hold={};relax={};pf={};presses={};tol={};v2",
      s.name, s.target_bulk_density, s.bed_height, s.compact, s.plate_speed, s.hold_time,
      s.relax_time, s.preparation_friction, s.max_presses, s.density_tolerance);
  return sc;
}

std::uint64_t BedHash(const BinSettings& s) {
  // Scenario::Hash() leaves the name out, so the preparation settings (in the name) are hashed
  // with the canonical text (which holds the model's seed: a new seed is a new bed).
  const dem::Scenario key = BedScenario(s);
  const std::string hex = Sha256Hex(key.CanonicalText() + "\n" + key.name);
  return std::stoull(hex.substr(0, 16), nullptr, 16);
}

std::string BedSummary::ToString() const {
  return fmt::format(
      "bed {:016x}: {} particles, surface {:.1f} mm, bulk density {:.0f} kg/m3 (target {:.0f}; "
      "core {:.0f}), porosity {:.3f}{}",
      bed_hash, particles, 1e3 * surface_height, bulk_density, target_bulk_density,
      core_bulk_density, porosity,
      reused ? ", reused" : fmt::format(", prepared in {:.1f} s", wall_seconds));
}

Result<BedSummary> PrepareBed(const BinSettings& s, const fs::path& cache_dir, bool progress) {
  std::string error;
  if (!s.IsValid(&error)) return InvalidArgumentError(s.name + ": " + error);
  const double rho_s = SolidDensity(s);
  BedSummary b;
  b.bed_hash = BedHash(s);
  b.target_bulk_density = s.target_bulk_density;
  b.solid_density = rho_s;
  const std::string stem = fmt::format("bed_{:016x}", b.bed_hash);
  b.checkpoint = cache_dir / (stem + ".ckpt");
  const fs::path meta = cache_dir / (stem + ".json");
  std::error_code ec;
  if (fs::exists(b.checkpoint, ec) && fs::exists(meta, ec)) {
    auto text = ReadFileToString(meta);
    if (text.ok()) {
      try {
        const json j = json::parse(*text);
        b.particles = j.at("particles").get<std::size_t>();
        b.particle_mass = j.at("particle_mass_kg").get<double>();
        b.surface_height = j.at("surface_height_m").get<double>();
        b.bulk_density = j.at("bulk_density_kg_m3").get<double>();
        b.core_bulk_density = j.at("core_bulk_density_kg_m3").get<double>();
        b.porosity = j.at("porosity").get<double>();
        b.steps = j.at("steps").get<std::int64_t>();
        b.presses = j.value("presses", 0);
        b.warning = j.value("warning", std::string());
        b.reused = true;
        return b;
      } catch (const json::exception& e) {
        LogWarning("{}: unreadable ({}); preparing the bed again", meta.string(), e.what());
      }
    }
  }
  const auto t0 = std::chrono::steady_clock::now();
  // The stage checkpoints are this preparation's own: several processes (ctest -j, parallel
  // planned runs) may prepare the same bed into one cache at once, and one must not read or
  // remove another's intermediate file. The finished bed is written atomically; every writer
  // writes the same bytes.
  const std::string owner = fmt::format(
      "{}-{:x}", ::getpid(), std::hash<std::thread::id>{}(std::this_thread::get_id()) & 0xffffff);
  // Stage 1: fill and settle.
  dem::Scenario settle = SettleScenario(s, rho_s);
  SOILBIN_ASSIGN_OR_RETURN(auto sim, dem::BuildSimulation(settle));
  const double dt = sim->time_step();
  const double u = s.plate_speed, tr = 0.005;
  std::optional<ProgressBar> bar;
  if (progress) {
    bar.emplace(
        static_cast<std::int64_t>(
            (s.settle_time + (s.compact ? s.max_presses * (0.1 + s.hold_time + s.relax_time) : 0)) /
            dt),
        "bed steps");
  }
  SOILBIN_RETURN_IF_ERROR(RunFor(sim.get(), s.settle_time, bar ? &*bar : nullptr));
  BedMeasure m = MeasureBed(sim->particles(), s, rho_s);
  std::int64_t steps = sim->step_count();
  int presses = 0;
  if (s.compact) {
    // Stage 2: the settled particles (velocities kept) under a plate that descends from just
    // above the surface to the height h_press, holds, and leaves; measured after relaxing. The
    // first press goes to the height where the particle mass gives the target density; the bed
    // springs back a little, so while the density is short of the target by more than
    // density_tolerance the next press goes deeper in proportion, h <- h rho_b / rho_target.
    double h_press = m.mass / (s.target_bulk_density * s.length * s.SimulatedWidth());
    while (presses < s.max_presses) {
      ++presses;
      const double z_top = [&] {
        double z = 0;
        const auto& p = sim->particles();
        for (std::size_t i = 0; i < p.size(); ++i) z = std::max(z, p.z[i] + p.radius[i]);
        return z + 0.2 * s.particle_diameter;
      }();
      const fs::path tmp = cache_dir / fmt::format("{}.{}.stage{}.ckpt", stem, owner, presses);
      SOILBIN_RETURN_IF_ERROR(sim->SaveCheckpoint(tmp, settle.Hash()));
      // The tamper works on the soil with its own friction (which locks the compacted packing
      // in); only the settling uses the preparation friction.
      dem::Scenario press = settle;
      press.pairs = RunSizePhysics(s).pairs;
      press.name = fmt::format("{}_bed_press{}", s.name, presses);
      press.particles.clear();
      dem::ParticleSourceSpec src;
      src.kind = dem::ParticleSourceSpec::Kind::kCheckpoint;
      src.file = tmp;
      press.particles.push_back(src);
      dem::GeometrySpec plate;
      plate.name = "plate";
      plate.kind = dem::GeometrySpec::Kind::kPlane;
      plate.material = s.tool_material;
      plate.point = Eigen::Vector3d(0, 0, z_top);
      plate.normal = -Eigen::Vector3d::UnitZ();
      const double travel = std::max(0.0, z_top - h_press);
      // Ramp to -u in tr, constant, ramp back to 0 in tr: displacement u (tr + t_const).
      const double t_const = std::max(0.0, travel / u - tr);
      const double t1 = tr, t2 = t1 + t_const, t3 = t2 + tr, t4 = t3 + s.hold_time, t5 = t4 + tr;
      plate.motion_times = {0.0, t1, t2, t3, t4, t5};
      plate.motion_velocities = {Eigen::Vector3d::Zero(),   Eigen::Vector3d(0, 0, -u),
                                 Eigen::Vector3d(0, 0, -u), Eigen::Vector3d::Zero(),
                                 Eigen::Vector3d::Zero(),   Eigen::Vector3d(0, 0, u)};
      press.geometry.push_back(plate);
      SOILBIN_ASSIGN_OR_RETURN(auto sim2, dem::BuildSimulation(press));
      SOILBIN_RETURN_IF_ERROR(RunFor(sim2.get(), t5 + s.relax_time, bar ? &*bar : nullptr));
      steps += sim2->step_count();
      fs::remove(tmp, ec);
      sim = std::move(sim2);
      m = MeasureBed(sim->particles(), s, rho_s);
      LogDebug("{}: press {} to {:.1f} mm: bulk density {:.0f} kg/m3", s.name, presses,
               1e3 * h_press, m.bulk_density);
      if (m.bulk_density >= s.target_bulk_density * (1.0 - s.density_tolerance)) break;
      h_press *= m.bulk_density / s.target_bulk_density;
    }
  }
  {
    // Stage 3: the runs import the particles without their contact histories (the shank's
    // geometry differs), so the bed is let settle once more from a history-free start with the
    // model's friction; the runs then start from a bed that is at rest without it.
    const fs::path tmp = cache_dir / fmt::format("{}.{}.final.ckpt", stem, owner);
    SOILBIN_RETURN_IF_ERROR(sim->SaveCheckpoint(tmp, settle.Hash()));
    dem::Scenario rest = settle;
    rest.name = s.name + "_bed_rest";
    rest.pairs = RunSizePhysics(s).pairs;
    rest.particles.clear();
    dem::ParticleSourceSpec src;
    src.kind = dem::ParticleSourceSpec::Kind::kCheckpoint;
    src.file = tmp;
    rest.particles.push_back(src);
    SOILBIN_ASSIGN_OR_RETURN(auto sim3, dem::BuildSimulation(rest));
    // Velocities reset too: the run starts from rest.
    SOILBIN_RETURN_IF_ERROR(RunFor(sim3.get(), s.relax_time, bar ? &*bar : nullptr));
    steps += sim3->step_count();
    fs::remove(tmp, ec);
    sim = std::move(sim3);
    m = MeasureBed(sim->particles(), s, rho_s);
  }
  bar.reset();
  SOILBIN_RETURN_IF_ERROR(sim->SaveCheckpoint(b.checkpoint, b.bed_hash));
  b.particles = sim->particles().size();
  b.particle_mass = m.mass;
  b.surface_height = m.surface_height;
  b.bulk_density = m.bulk_density;
  b.core_bulk_density = m.core_bulk_density;
  b.porosity = rho_s > 0 ? 1.0 - m.bulk_density / rho_s : 0.0;
  b.steps = steps;
  b.presses = presses;
  if (std::abs(b.bulk_density / s.target_bulk_density - 1.0) > s.density_tolerance) {
    b.warning = fmt::format(
        "bulk density {:.0f} kg/m3 misses the target {:.0f} kg/m3 by more than {:.0f} %",
        b.bulk_density, s.target_bulk_density, 100 * s.density_tolerance);
    LogWarning("{}: {}", s.name, b.warning);
  }
  b.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const json j = {{"bed_hash", fmt::format("{:016x}", b.bed_hash)},
                  {"particles", b.particles},
                  {"particle_mass_kg", b.particle_mass},
                  {"solid_density_kg_m3", rho_s},
                  {"surface_height_m", b.surface_height},
                  {"bulk_density_kg_m3", b.bulk_density},
                  {"core_bulk_density_kg_m3", b.core_bulk_density},
                  {"porosity", b.porosity},
                  {"target_bulk_density_kg_m3", b.target_bulk_density},
                  {"steps", b.steps},
                  {"presses", b.presses},
                  {"warning", b.warning},
                  {"wall_seconds", b.wall_seconds}};
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(meta, j.dump(2) + "\n"));
  LogInfo("{}", b.ToString());
  return b;
}

}  // namespace soilbin::soil_bin
