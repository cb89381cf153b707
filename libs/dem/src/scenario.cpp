#include "soilbin/dem/scenario.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "soilbin/core/file_util.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/progress.h"
#include "soilbin/core/strings.h"

namespace soilbin::dem {

const char* ToString(SizeDistribution d) {
  switch (d) {
    case SizeDistribution::kFixed:
      return "fixed";
    case SizeDistribution::kUniform:
      return "uniform";
    case SizeDistribution::kNormal:
      return "normal";
  }
  return "?";
}

Result<SizeDistribution> SizeDistributionFromString(std::string_view s) {
  if (s == "fixed") return SizeDistribution::kFixed;
  if (s == "uniform") return SizeDistribution::kUniform;
  if (s == "normal") return SizeDistribution::kNormal;
  return InvalidArgumentError(
      fmt::format("diameter distribution '{}': expected fixed, uniform or normal", s));
}

double DiameterSpec::Draw(double u1, double u2) const {
  switch (distribution) {
    case SizeDistribution::kFixed:
      return value;
    case SizeDistribution::kUniform:
      return min + (max - min) * u1;
    case SizeDistribution::kNormal: {
      // Box-Muller, truncated to [min, max] by clamping (documented in docs/dem-scenario.md).
      const double z = std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(2 * std::numbers::pi * u2);
      return std::clamp(mean + sd * z, min, max);
    }
  }
  return value;
}

double DiameterSpec::Largest() const {
  return distribution == SizeDistribution::kFixed ? value : max;
}

namespace {

std::string V(const Eigen::Vector3d& v) {
  return FormatDoubleRoundTrip(v.x()) + "," + FormatDoubleRoundTrip(v.y()) + "," +
         FormatDoubleRoundTrip(v.z());
}
std::string D(double x) { return FormatDoubleRoundTrip(x); }

// SplitMix64: the bed's random numbers (portable, unlike std:: distributions).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : s_(seed) {}
  std::uint64_t Next() {
    std::uint64_t z = (s_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }

 private:
  std::uint64_t s_;
};

// Input files named relative: from the working directory when they exist there, otherwise from
// the scenario file's directory.
std::filesystem::path Resolve(const std::filesystem::path& p, const Scenario& s) {
  if (p.is_absolute() || std::filesystem::exists(p) || s.source.empty()) return p;
  return s.source.parent_path() / p;
}

Result<std::shared_ptr<const TriangleMesh>> MeshOf(const GeometrySpec& g, const Scenario& s) {
  std::vector<Triangle> tris;
  if (g.kind == GeometrySpec::Kind::kShank) {
    std::string error;
    if (!g.shank.IsValid(&error)) {
      return InvalidArgumentError(fmt::format("geometry '{}': shank: {}", g.name, error));
    }
    tris = GenerateShank(g.shank);
  } else {
    const std::filesystem::path p = Resolve(g.stl, s);
    SOILBIN_ASSIGN_OR_RETURN(tris, ReadStl(p));
    for (Triangle& t : tris) {
      for (auto& v : t.v) v = v * g.scale + g.offset;
    }
  }
  if (!g.write_stl.empty()) {
    SOILBIN_RETURN_IF_ERROR(WriteStlAscii(g.write_stl, tris, g.name));
  }
  auto mesh = TriangleMesh::FromTriangles(tris);
  if (!mesh.ok()) return mesh.status().WithContext("geometry '" + g.name + "'");
  return std::shared_ptr<const TriangleMesh>(std::make_shared<TriangleMesh>(std::move(*mesh)));
}

double DistanceToMesh(const TriangleMesh& m, const Eigen::Vector3d& x) {
  double best = std::numeric_limits<double>::infinity();
  for (int t = 0; t < m.num_triangles(); ++t) {
    const auto& v = m.triangle_vertices(t);
    MeshFeature f;
    int idx;
    const Eigen::Vector3d c =
        ClosestPointOnTriangle(x, m.vertex(v[0]), m.vertex(v[1]), m.vertex(v[2]), &f, &idx);
    best = std::min(best, (x - c).norm());
  }
  return best;
}

}  // namespace

std::string Scenario::CanonicalText() const {
  std::string s = "soilbin-dem scenario v1\n";
  MaterialTable t;
  for (const Material& m : materials) {
    s += fmt::format("material {} {} {} {}\n", m.name, D(m.density), D(m.shear_modulus),
                     D(m.poisson_ratio));
  }
  for (const Pair& p : pairs) {
    s += fmt::format("pair {} {} {} {} {}\n", p.a, p.b, D(p.properties.restitution),
                     D(p.properties.friction), D(p.properties.rolling_friction));
    for (const EffectSetting& e : p.properties.effects) {
      s += " effect " + e.name;
      for (const auto& [k, v] : e.given) s += " " + k + "=" + D(v);
      s += "\n";
    }
  }
  const SimulationOptions& o = options;
  s += fmt::format(
      "options dt={} fraction={} max_fraction={} g={} skin={} sort={} damping={} "
      "domain={};{}\n",
      D(o.time_step), D(o.rayleigh_fraction), D(o.max_rayleigh_fraction), V(o.gravity), D(o.skin),
      o.sort_interval, ToString(o.damping), V(o.domain_min), V(o.domain_max));
  // The dashpot check sets the automatic step; hashed only when changed, so the hashes (and the
  // checkpoints carrying them) of scenarios that leave it alone stay what they were.
  const SimulationOptions defaults;
  if (o.dashpot_overlap != defaults.dashpot_overlap || o.dashpot_speed != defaults.dashpot_speed) {
    s += fmt::format("dashpot {} {}\n", D(o.dashpot_overlap), D(o.dashpot_speed));
  }
  if (o.precision != defaults.precision) s += fmt::format("precision {}\n", ToString(o.precision));
  if (o.active_zone.enabled) {
    s += fmt::format("active_zone {} {} {}\n", D(o.active_zone.rest_speed),
                     D(o.active_zone.wake_distance), o.active_zone.interval);
  }
  s += fmt::format("seed {} duration {} steps {}\n", seed, D(duration), steps);
  for (const ParticleSourceSpec& p : particles) {
    s += fmt::format("particles {} {} {} {} {} {} {} {} {} {} {} {} {}\n", static_cast<int>(p.kind),
                     p.material, V(p.min), V(p.max), p.count, ToString(p.diameter.distribution),
                     D(p.diameter.value), D(p.diameter.min), D(p.diameter.max), D(p.diameter.mean),
                     D(p.diameter.sd), D(p.jitter), p.file.string());
  }
  for (const GeometrySpec& g : geometry) {
    s += fmt::format("geometry {} {} {} {} {} {} {} {} {} {} {} {} {} {} {} {} {}", g.name,
                     static_cast<int>(g.kind), g.material, V(g.point), V(g.normal), V(g.box_min),
                     V(g.box_max), g.open_top, g.stl.string(), D(g.scale), V(g.offset),
                     D(g.shank.rake_angle_deg), D(g.shank.thickness), D(g.shank.fore_aft_width),
                     D(g.shank.length), V(g.shank.tip), D(g.carve_distance));
    for (std::size_t k = 0; k < g.motion_times.size(); ++k) {
      s += " " + D(g.motion_times[k]) + ":" + V(g.motion_velocities[k]);
    }
    s += " ref " + V(g.reference_point) + "\n";
  }
  return s;
}

std::uint64_t Scenario::Hash() const {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : CanonicalText()) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  return h == 0 ? 1 : h;
}

Result<std::vector<ParticleSpec>> ReadLiggghtsDump(const std::filesystem::path& path,
                                                   int material) {
  SOILBIN_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(path));
  std::vector<ParticleSpec> out;
  const auto lines = Split(text, '\n');
  bool in_atoms = false;
  int cols[6] = {-1, -1, -1, -1, -1, -1};  // id type radius x y z
  for (std::size_t ln = 0; ln < lines.size(); ++ln) {
    const std::string_view line = Trim(lines[ln]);
    if (line.empty()) continue;
    if (StartsWith(line, "ITEM: ATOMS")) {
      in_atoms = true;
      std::vector<std::string_view> names;
      for (auto tok : Split(line.substr(11), ' ')) {
        if (!Trim(tok).empty()) names.push_back(Trim(tok));
      }
      const char* want[6] = {"id", "type", "radius", "x", "y", "z"};
      for (int k = 0; k < 6; ++k) {
        for (std::size_t c = 0; c < names.size(); ++c) {
          if (names[c] == want[k]) cols[k] = static_cast<int>(c);
        }
      }
      if (cols[2] < 0 || cols[3] < 0 || cols[4] < 0 || cols[5] < 0) {
        return ParseError(fmt::format("{}:{}: need columns radius x y z", path.string(), ln + 1));
      }
      continue;
    }
    if (StartsWith(line, "ITEM:")) {
      in_atoms = false;
      continue;
    }
    if (!in_atoms) continue;
    std::vector<double> v;
    for (auto tok : Split(line, ' ')) {
      if (Trim(tok).empty()) continue;
      const auto d = ParseDouble(tok);
      if (!d) {
        return ParseError(fmt::format("{}:{}: expected a number, found '{}'", path.string(), ln + 1,
                                      std::string(tok)));
      }
      v.push_back(*d);
    }
    ParticleSpec p;
    const int need = std::max({cols[2], cols[3], cols[4], cols[5]});
    if (static_cast<int>(v.size()) <= need) {
      return ParseError(fmt::format("{}:{}: too few columns", path.string(), ln + 1));
    }
    p.radius = v[cols[2]];
    p.position = Eigen::Vector3d(v[cols[3]], v[cols[4]], v[cols[5]]);
    p.material = material;
    out.push_back(p);
  }
  if (out.empty()) return ParseError(path.string() + ": no particles (expected ITEM: ATOMS)");
  return out;
}

Result<std::unique_ptr<Simulation>> BuildSimulation(const Scenario& s) {
  MaterialTable table;
  for (const Material& m : s.materials) {
    auto r = table.AddMaterial(m);
    if (!r.ok()) return r.status();
  }
  for (const Scenario::Pair& p : s.pairs) {
    SOILBIN_ASSIGN_OR_RETURN(const int a, table.IndexOf(p.a));
    SOILBIN_ASSIGN_OR_RETURN(const int b, table.IndexOf(p.b));
    SOILBIN_RETURN_IF_ERROR(table.SetPair(a, b, p.properties));
  }
  if (Status st = table.Finalize(s.options.damping); !st.ok())
    return s.source.empty() ? st : st.WithContext(s.source.string());
  auto sim = std::make_unique<Simulation>(table, s.options);
  // Geometry first: carving needs the meshes.
  std::vector<std::pair<std::shared_ptr<const TriangleMesh>, double>> carvers;
  for (const GeometrySpec& g : s.geometry) {
    SOILBIN_ASSIGN_OR_RETURN(const int mat, table.IndexOf(g.material));
    MotionProfile motion;
    if (!g.motion_times.empty()) {
      auto m = MotionProfile::FromKnots(g.motion_times, g.motion_velocities);
      if (!m.ok()) return m.status().WithContext("geometry '" + g.name + "'");
      motion = *m;
    }
    if (g.kind == GeometrySpec::Kind::kPlane || g.kind == GeometrySpec::Kind::kBox) {
      std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> planes;
      if (g.kind == GeometrySpec::Kind::kPlane) {
        planes.push_back({g.point, g.normal});
      } else {
        const Eigen::Vector3d& lo = g.box_min;
        const Eigen::Vector3d& hi = g.box_max;
        planes = {
            {lo, {0, 0, 1}}, {lo, {1, 0, 0}}, {hi, {-1, 0, 0}}, {lo, {0, 1, 0}}, {hi, {0, -1, 0}}};
        if (!g.open_top) planes.push_back({hi, {0, 0, -1}});
      }
      int k = 0;
      for (const auto& [pt, nrm] : planes) {
        Geometry geo;
        geo.name = planes.size() == 1 ? g.name : fmt::format("{}.{}", g.name, k++);
        geo.kind = Geometry::Kind::kPlane;
        geo.material = mat;
        geo.point = pt;
        geo.normal = nrm;
        geo.motion = motion;
        geo.reference_point = g.reference_point;
        SOILBIN_RETURN_IF_ERROR(sim->AddGeometry(geo));
      }
      continue;
    }
    SOILBIN_ASSIGN_OR_RETURN(auto mesh, MeshOf(g, s));
    Geometry geo;
    geo.name = g.name;
    geo.kind = Geometry::Kind::kMesh;
    geo.material = mat;
    geo.mesh = mesh;
    geo.motion = motion;
    geo.reference_point = g.reference_point;
    if (g.carve_distance > 0) carvers.emplace_back(mesh, g.carve_distance);
    SOILBIN_RETURN_IF_ERROR(sim->AddGeometry(geo));
  }
  Rng rng(s.seed);
  std::size_t carved = 0;
  auto add = [&](const ParticleSpec& p) -> Status {
    for (const auto& [mesh, d] : carvers) {
      if (DistanceToMesh(*mesh, p.position) < d) {
        ++carved;
        return Status::Ok();
      }
    }
    return sim->AddParticle(p);
  };
  for (const ParticleSourceSpec& src : s.particles) {
    int mat = 0;
    if (src.kind != ParticleSourceSpec::Kind::kCheckpoint) {
      SOILBIN_ASSIGN_OR_RETURN(mat, table.IndexOf(src.material));
    }
    const std::filesystem::path file = Resolve(src.file, s);
    if (src.kind == ParticleSourceSpec::Kind::kLiggghtsDump) {
      SOILBIN_ASSIGN_OR_RETURN(const auto ps, ReadLiggghtsDump(file, mat));
      for (const ParticleSpec& p : ps) SOILBIN_RETURN_IF_ERROR(add(p));
    } else if (src.kind == ParticleSourceSpec::Kind::kCheckpoint) {
      SOILBIN_ASSIGN_OR_RETURN(const auto ps, ReadCheckpointParticles(file));
      for (const ParticleSpec& p : ps) SOILBIN_RETURN_IF_ERROR(add(p));
    } else {
      const double a = 1.13 * src.diameter.Largest();
      const Eigen::Vector3d ext = src.max - src.min;
      const int nx = std::max(1, static_cast<int>(std::floor(ext.x() / a)));
      const int ny = std::max(1, static_cast<int>(std::floor(ext.y() / a)));
      const int nz = std::max(1, static_cast<int>(std::floor(ext.z() / a)));
      const long long capacity = static_cast<long long>(nx) * ny * nz;
      if (src.count > capacity) {
        return InvalidArgumentError(fmt::format(
            "lattice fill of {} particles does not fit: the box holds {} at spacing {:.4g} m",
            src.count, capacity, a));
      }
      const long long n = src.count > 0 ? src.count : capacity;
      for (long long k = 0; k < n; ++k) {
        const long long layer = k / (static_cast<long long>(nx) * ny), r = k % (nx * ny);
        ParticleSpec p;
        p.material = mat;
        const double u1 = rng.Uniform(), u2 = rng.Uniform();
        p.radius = 0.5 * src.diameter.Draw(u1, u2);
        const Eigen::Vector3d jit(rng.Uniform() - 0.5, rng.Uniform() - 0.5, rng.Uniform() - 0.5);
        p.position = src.min +
                     Eigen::Vector3d((r % nx + 0.5) * a, (r / nx + 0.5) * a, (layer + 0.5) * a) +
                     2.0 * src.jitter * jit;
        p.velocity = src.velocity;
        SOILBIN_RETURN_IF_ERROR(add(p));
      }
    }
  }
  if (carved > 0) LogInfo("{}: removed {} particles near carving geometry", s.name, carved);
  SOILBIN_RETURN_IF_ERROR(sim->Initialize());
  return sim;
}

std::string EnergyCsvHeader(const Simulation& sim) {
  std::string h =
      "time_s,kinetic_translational_J,kinetic_rotational_J,potential_gravity_J,elastic_normal_J,"
      "elastic_tangential_J,dissipated_damping_J,dissipated_friction_J";
  for (int idx : sim.materials().active_effects()) {
    const std::string& n = EffectCatalogue::Get().effects()[idx]->info().name;
    h += fmt::format(",{}_stored_J,{}_dissipated_J", n, n);
  }
  h += ",work_geometry_J,balance_J\n";
  return h;
}

std::string EnergyCsvRow(const EnergyBudget& e) {
  std::string r = fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}", e.time,
                              e.kinetic_translational, e.kinetic_rotational, e.potential_gravity,
                              e.elastic_normal, e.elastic_tangential, e.dissipated_damping,
                              e.dissipated_friction);
  for (std::size_t k = 0; k < e.effect_stored.size(); ++k) {
    r += fmt::format(",{:.9g},{:.9g}", e.effect_stored[k], e.effect_dissipated[k]);
  }
  r += fmt::format(",{:.9g},{:.9g}\n", e.work_geometry, e.Total() - e.work_geometry);
  return r;
}

std::string ForcesCsvHeader(const Simulation& sim) {
  std::string h = "time_s";
  for (const Geometry& g : sim.geometries()) {
    for (const char* c : {"fx_N", "fy_N", "fz_N", "tx_Nm", "ty_Nm", "tz_Nm", "contacts"}) {
      h += "," + g.name + "." + c;
    }
  }
  return h + "\n";
}

std::string ForcesCsvRow(const Simulation& sim) {
  std::string r = fmt::format("{:.9g}", sim.time());
  for (const GeometryLoad& l : sim.geometry_loads()) {
    r += fmt::format(",{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{}", l.force.x(), l.force.y(),
                     l.force.z(), l.torque.x(), l.torque.y(), l.torque.z(), l.contacts);
  }
  return r + "\n";
}

Status WriteVtk(const std::filesystem::path& path, const Simulation& sim) {
  // Legacy VTK polydata (ASCII), which ParaView opens: one vertex per particle.
  const ParticleArrays& p = sim.particles();
  const std::size_t n = p.size();
  std::string o = fmt::format(
      "# vtk DataFile Version 3.0\nsoilbin-dem particles t={:.9g} s\nASCII\nDATASET POLYDATA\n"
      "POINTS {} double\n",
      sim.time(), n);
  for (std::size_t i = 0; i < n; ++i)
    o += fmt::format("{:.9g} {:.9g} {:.9g}\n", p.x[i], p.y[i], p.z[i]);
  o += fmt::format("VERTICES {} {}\n", n, 2 * n);
  for (std::size_t i = 0; i < n; ++i) o += fmt::format("1 {}\n", i);
  o += fmt::format("POINT_DATA {}\nSCALARS id int 1\nLOOKUP_TABLE default\n", n);
  for (std::size_t i = 0; i < n; ++i) o += fmt::format("{}\n", p.id[i]);
  o += "SCALARS radius double 1\nLOOKUP_TABLE default\n";
  for (std::size_t i = 0; i < n; ++i) o += fmt::format("{:.9g}\n", p.radius[i]);
  o += "SCALARS material int 1\nLOOKUP_TABLE default\n";
  for (std::size_t i = 0; i < n; ++i) o += fmt::format("{}\n", p.material[i]);
  o += "SCALARS contact_count int 1\nLOOKUP_TABLE default\n";
  for (std::size_t i = 0; i < n; ++i) o += fmt::format("{}\n", p.contacts[i]);
  o += "VECTORS velocity double\n";
  for (std::size_t i = 0; i < n; ++i)
    o += fmt::format("{:.9g} {:.9g} {:.9g}\n", p.vx[i], p.vy[i], p.vz[i]);
  o += "VECTORS displacement double\n";
  for (std::size_t i = 0; i < n; ++i) {
    o +=
        fmt::format("{:.9g} {:.9g} {:.9g}\n", p.x[i] - p.x0[i], p.y[i] - p.y0[i], p.z[i] - p.z0[i]);
  }
  o += "VECTORS angular_velocity double\n";
  for (std::size_t i = 0; i < n; ++i)
    o += fmt::format("{:.9g} {:.9g} {:.9g}\n", p.wx[i], p.wy[i], p.wz[i]);
  return WriteFileAtomically(path, o);
}

std::string RunSummary::ToString() const {
  const std::string of =
      stable_time_step > 0 && stable_time_step < rayleigh_time_step
          ? fmt::format("{:.0f}% of the dashpot-limited step, {:.0f}% of Rayleigh",
                        100 * time_step / stable_time_step, 100 * time_step / rayleigh_time_step)
          : fmt::format("{:.0f}% of Rayleigh", 100 * time_step / rayleigh_time_step);
  return fmt::format(
      "{} steps, {} particles, dt {:.4g} s ({}), loop {:.3f} s, {:.4g} particle-steps/s, {:.0f} "
      "B/particle, energy balance error {:.3g}",
      steps, particles, time_step, of, wall_seconds, particle_steps_per_second, bytes_per_particle,
      energy_balance_error);
}

Result<RunSummary> RunScenario(const Scenario& s, const RunOptions& ro) {
  Scenario sc = s;
  if (ro.num_threads >= 0) sc.options.num_threads = ro.num_threads;
  const std::filesystem::path dir =
      ro.output_directory.empty() ? sc.output.directory : ro.output_directory;
  for (GeometrySpec& g : sc.geometry) {
    if (!g.write_stl.empty() && g.write_stl.is_relative()) g.write_stl = dir / g.write_stl;
  }
  SOILBIN_ASSIGN_OR_RETURN(std::unique_ptr<Simulation> sim, BuildSimulation(sc));
  RunSummary sum;
  sum.scenario_hash = sc.Hash();
  if (!ro.restart.empty()) {
    SOILBIN_RETURN_IF_ERROR(sim->LoadCheckpoint(ro.restart, sum.scenario_hash));
  }
  std::int64_t total =
      sc.steps > 0 ? sc.steps
                   : static_cast<std::int64_t>(std::llround(sc.duration / sim->time_step()));
  if (ro.steps_override > 0) total = ro.steps_override;
  const std::int64_t start = sim->step_count();
  const std::int64_t todo = std::max<std::int64_t>(0, total - start);
  std::string energy = EnergyCsvHeader(*sim), forces = ForcesCsvHeader(*sim);
  const bool want_energy = sc.output.energy_interval > 0;
  const bool want_forces = sc.output.force_interval > 0 && !sim->geometries().empty();
  if (want_energy) energy += EnergyCsvRow(sim->Energy());
  if (want_forces) forces += ForcesCsvRow(*sim);
  int snapshot = 0;
  auto vtk = [&]() -> Status {
    if (!sc.output.vtk) return Status::Ok();
    const auto path = dir / fmt::format("particles_{:06d}.vtk", snapshot++);
    sum.outputs.push_back(path);
    return WriteVtk(path, *sim);
  };
  SOILBIN_RETURN_IF_ERROR(vtk());
  // The loop runs in chunks up to the next output step; only the stepping is timed.
  std::int64_t next_stop = 0;
  double loop = 0;
  {
    std::optional<ProgressBar> bar;
    if (ro.progress) bar.emplace(todo, "steps");
    std::int64_t done = 0;
    while (done < todo) {
      std::int64_t chunk = todo - done;
      for (std::int64_t iv :
           {sc.output.energy_interval, sc.output.force_interval, sc.output.vtk_interval}) {
        if (iv > 0) {
          const std::int64_t now = start + done;
          chunk = std::min(chunk, iv - now % iv);
        }
      }
      chunk = std::min<std::int64_t>(chunk, 1000);
      const auto t0 = std::chrono::steady_clock::now();
      const Status st = sim->Step(chunk);
      loop += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (!st.ok()) return st.WithContext(sc.name);
      done += chunk;
      if (bar) bar->Advance(chunk);
      const std::int64_t now = start + done;
      if (want_energy && now % sc.output.energy_interval == 0)
        energy += EnergyCsvRow(sim->Energy());
      if (want_forces && now % sc.output.force_interval == 0) forces += ForcesCsvRow(*sim);
      if (sc.output.vtk_interval > 0 && now % sc.output.vtk_interval == 0 && done < todo) {
        SOILBIN_RETURN_IF_ERROR(vtk());
      }
    }
    (void)next_stop;
  }
  SOILBIN_RETURN_IF_ERROR(vtk());
  if (want_energy) {
    sum.outputs.push_back(dir / "energy.csv");
    SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(dir / "energy.csv", energy));
  }
  if (want_forces) {
    sum.outputs.push_back(dir / "geometry_forces.csv");
    SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(dir / "geometry_forces.csv", forces));
  }
  if (!sc.output.checkpoint.empty()) {
    const auto path =
        sc.output.checkpoint.is_relative() ? dir / sc.output.checkpoint : sc.output.checkpoint;
    sum.outputs.push_back(path);
    SOILBIN_RETURN_IF_ERROR(sim->SaveCheckpoint(path, sum.scenario_hash));
  }
  sum.steps = todo;
  sum.particles = sim->particles().size();
  sum.time_step = sim->time_step();
  sum.rayleigh_time_step = sim->rayleigh_time_step();
  sum.stable_time_step = sim->stable_time_step();
  sum.stats = sim->stats();
  sum.wall_seconds = loop;
  sum.particle_steps_per_second =
      loop > 0 ? static_cast<double>(sum.particles) * static_cast<double>(todo) / loop : 0.0;
  sum.bytes_per_particle = sim->BytesPerParticle();
  sum.final_energy = sim->Energy();
  const double scale = std::max(std::fabs(sim->initial_energy()), 1e-300);
  sum.energy_balance_error =
      (sum.final_energy.Total() - sum.final_energy.work_geometry - sim->initial_energy()) / scale;
  return sum;
}

}  // namespace soilbin::dem
