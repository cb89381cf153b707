// One condition of the virtual soil bin: shank run, forces, steady draft, rupture, domain check.
#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

#include "figures.h"
#include "internal.h"
#include "soilbin/core/file_util.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/numbers.h"
#include "soilbin/core/progress.h"
#include "soilbin/core/strings.h"
#include "soilbin/profile/envelope.h"
#include "soilbin/profile/rupture.h"
#include "soilbin/soil_bin/bin_analysis.h"
#include "soilbin/soil_bin/soil_bin.h"

namespace soilbin::soil_bin {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// What a bin run has recorded when it takes a mid-run checkpoint (RunBinOptions::
// checkpoint_every_s), next to the simulation's own checkpoint: with it the shank pass continues
// as if it had never stopped.
constexpr char kRunStateFormat[] = "soilbin-bin-run-state/1";
constexpr char kRunStateFile[] = "run_state.json";

struct RunState {
  std::int64_t step = 0;  // The last step taken; the sampler's box filter is empty after it.
  std::string forces, energy;
  ForceTrace trace;
  std::vector<std::vector<Eigen::Vector3d>> wall_trace;
  std::vector<Eigen::Vector3d> wall_start;
  std::int64_t frozen_particle_steps = 0;  // Not in the engine's checkpoint (its stats).
};

// What identifies the run a state belongs to: the DEM scenario (shank, model, walls, zone; its
// particles are read from a file whose name, not content, the hash covers), the bed, and the
// sampling of its record.
struct RunIdentity {
  std::uint64_t scenario_hash = 0, bed_hash = 0;
  std::int64_t steps = 0, force_every = 0, energy_every = 0;
  std::size_t walls = 0;
};

json Vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

// nlohmann writes a double with 17 significant digits, so the record reads back to the bit.
Status SaveRunState(const fs::path& dir, const RunIdentity& id, const RunState& st,
                    const dem::Simulation& sim, std::string* checkpoint_name) {
  const std::string name = fmt::format("run_{}.ckpt", st.step);
  const fs::path tmp = dir / (name + ".partial");
  SOILBIN_RETURN_IF_ERROR(sim.SaveCheckpoint(tmp, id.scenario_hash));
  std::error_code ec;
  fs::rename(tmp, dir / name, ec);
  if (ec) return IoError(fmt::format("{}: cannot rename: {}", tmp.string(), ec.message()));
  json walls = json::array(), start = json::array();
  for (const auto& w : st.wall_trace) {
    json a = json::array();
    for (const auto& v : w) a.push_back(Vec(v));
    walls.push_back(std::move(a));
  }
  for (const auto& v : st.wall_start) start.push_back(Vec(v));
  const json j = {{"format", kRunStateFormat},
                  {"scenario_hash", fmt::format("{:016x}", id.scenario_hash)},
                  {"bed_hash", fmt::format("{:016x}", id.bed_hash)},
                  {"steps", id.steps},
                  {"force_every", id.force_every},
                  {"energy_every", id.energy_every},
                  {"step", st.step},
                  {"checkpoint", name},
                  {"frozen_particle_steps", st.frozen_particle_steps},
                  {"forces", st.forces},
                  {"energy", st.energy},
                  {"time_s", st.trace.time_s},
                  {"draft_N", st.trace.draft_N},
                  {"vertical_N", st.trace.vertical_N},
                  {"lateral_N", st.trace.lateral_N},
                  {"wall_trace", walls},
                  {"wall_start", start}};
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(dir / kRunStateFile, j.dump() + "\n"));
  // The older checkpoint only now: a kill before this line leaves a state naming a whole file.
  if (!checkpoint_name->empty() && *checkpoint_name != name) fs::remove(dir / *checkpoint_name, ec);
  *checkpoint_name = name;
  return Status::Ok();
}

// Removes the mid-run state and every checkpoint of it (at the end of the run).
void RemoveRunState(const fs::path& dir) {
  std::error_code ec;
  fs::remove(dir / kRunStateFile, ec);
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("run_", 0) == 0 && (n.ends_with(".ckpt") || n.ends_with(".ckpt.partial"))) {
      fs::remove(e.path(), ec);
    }
  }
}

Eigen::Vector3d ReadVec(const json& a) {
  return Eigen::Vector3d(a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>());
}

// The state of this run in dir, with the simulation loaded from its checkpoint; nullopt when
// there is none. A state of another run, or one that cannot be read, is reported as a warning
// and not used (the simulation is then untouched, or must be rebuilt: *sim_dirty).
std::optional<RunState> LoadRunState(const fs::path& dir, const std::string& run_name,
                                     const RunIdentity& id, dem::Simulation* sim, bool* sim_dirty) {
  *sim_dirty = false;
  const fs::path file = dir / kRunStateFile;
  std::error_code ec;
  if (!fs::exists(file, ec)) return std::nullopt;
  auto fail = [&](const std::string& why) -> std::optional<RunState> {
    LogWarning("{}: {}: {}; the run starts again from the bed", run_name, file.string(), why);
    return std::nullopt;
  };
  auto text = ReadFileToString(file);
  if (!text.ok()) return fail(text.status().ToString());
  const json j = json::parse(*text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return fail("not a JSON object");
  RunState st;
  std::string checkpoint;
  try {
    if (j.at("format").get<std::string>() != kRunStateFormat) return fail("another format");
    if (j.at("scenario_hash").get<std::string>() != fmt::format("{:016x}", id.scenario_hash) ||
        j.at("bed_hash").get<std::string>() != fmt::format("{:016x}", id.bed_hash) ||
        j.at("steps").get<std::int64_t>() != id.steps ||
        j.at("force_every").get<std::int64_t>() != id.force_every ||
        j.at("energy_every").get<std::int64_t>() != id.energy_every) {
      return fail("the state of another run (scenario, bed, steps or sampling differ)");
    }
    st.step = j.at("step").get<std::int64_t>();
    checkpoint = j.at("checkpoint").get<std::string>();
    st.frozen_particle_steps = j.at("frozen_particle_steps").get<std::int64_t>();
    st.forces = j.at("forces").get<std::string>();
    st.energy = j.at("energy").get<std::string>();
    st.trace.time_s = j.at("time_s").get<std::vector<double>>();
    st.trace.draft_N = j.at("draft_N").get<std::vector<double>>();
    st.trace.vertical_N = j.at("vertical_N").get<std::vector<double>>();
    st.trace.lateral_N = j.at("lateral_N").get<std::vector<double>>();
    for (const auto& w : j.at("wall_trace")) {
      std::vector<Eigen::Vector3d> v;
      for (const auto& a : w) v.push_back(ReadVec(a));
      st.wall_trace.push_back(std::move(v));
    }
    for (const auto& a : j.at("wall_start")) st.wall_start.push_back(ReadVec(a));
  } catch (const json::exception& e) {
    return fail(std::string("unexpected content: ") + e.what());
  }
  const std::size_t rows = st.trace.time_s.size();
  if (st.step <= 0 || st.step >= id.steps || st.step % id.force_every != 0 ||
      st.trace.draft_N.size() != rows || st.trace.vertical_N.size() != rows ||
      st.trace.lateral_N.size() != rows ||
      rows != static_cast<std::size_t>(st.step / id.force_every) ||
      st.wall_trace.size() != id.walls || st.wall_start.size() != id.walls) {
    return fail("inconsistent record (step, rows or walls)");
  }
  for (const auto& w : st.wall_trace)
    if (w.size() != rows) return fail("inconsistent record (wall rows)");
  if (checkpoint.find('/') != std::string::npos) return fail("checkpoint outside the folder");
  *sim_dirty = true;
  const Status s = sim->LoadCheckpoint(dir / checkpoint, id.scenario_hash);
  if (!s.ok()) return fail(s.ToString());
  if (sim->step_count() != st.step) {
    return fail(
        fmt::format("its checkpoint is at step {}, the record at {}", sim->step_count(), st.step));
  }
  *sim_dirty = false;
  return st;
}

}  // namespace

std::vector<std::pair<std::string, double>> BinRunSummary::Outputs() const {
  return {{"draft_N", steady_found ? draft_N : kNaN},
          {"vertical_N", steady_found ? vertical_N : kNaN},
          {"lateral_N", steady_found ? lateral_N : kNaN},
          {"rupture_mm2", rupture_found ? rupture_mm2 : kNaN},
          {"width_mm", rupture_found ? width_mm : kNaN},
          {"height_mm", rupture_found ? height_mm : kNaN},
          {"draft_window_sd_N", steady_found ? draft_sd_N : kNaN},
          {"steady_found", steady_found ? 1.0 : 0.0},
          {"rupture_found", rupture_found ? 1.0 : 0.0},
          {"domain_warnings", static_cast<double>(warnings.size())},
          {"particles", static_cast<double>(particles)}};
}

std::string BinRunSummary::ToString() const {
  std::string d =
      steady_found ? fmt::format(
                         "draft {:.2f} N (SD {:.2f}, {:.3f}-{:.3f} s), "
                         "vertical {:.2f} N, lateral {:.2f} N",
                         draft_N, draft_sd_N, steady_start_s, steady_end_s, vertical_N, lateral_N)
                   : "no steady draft (" + steady_reason + ")";
  std::string r = rupture_found ? fmt::format(
                                      "rupture {:.0f} mm2, width {:.1f} mm, height "
                                      "{:.1f} mm",
                                      rupture_mm2, width_mm, height_mm)
                                : "no rupture (" + rupture_reason + ")";
  return fmt::format("{} v={:g} mm/s d={:g} mm: {}; {}; {} particles, {} steps, {:.1f} s{}",
                     variant, condition.speed_mm_s, condition.depth_mm, d, r, particles, steps,
                     wall_seconds,
                     warnings.empty() ? "" : fmt::format(", {} warning(s)", warnings.size()));
}

Result<ForceTrace> ReadForceTrace(const fs::path& csv) {
  SOILBIN_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(csv));
  ForceTrace t;
  int line = 0;
  for (std::string_view row : Split(text, '\n')) {
    ++line;
    if (line == 1 || Trim(row).empty()) continue;
    const auto f = Split(row, ',');
    if (f.size() < 4)
      return ParseError(fmt::format("{}:{}: expected 4+ columns", csv.string(), line));
    double v[4];
    for (int k = 0; k < 4; ++k) {
      const auto x = ParseDouble(f[k]);
      if (!x)
        return ParseError(
            fmt::format("{}:{}: column {} is not a number", csv.string(), line, k + 1));
      v[k] = *x;
    }
    t.time_s.push_back(v[0]);
    t.draft_N.push_back(v[1]);
    t.vertical_N.push_back(v[2]);
    t.lateral_N.push_back(v[3]);
  }
  return t;
}

Result<BinRunSummary> RunBin(const BinSettings& s, const BedSummary& bed, const Condition& c,
                             const fs::path& out_dir, const RunBinOptions& o,
                             const Variant& variant) {
  std::string error;
  if (!s.IsValid(&error)) return InvalidArgumentError(s.name + ": " + error);
  if (!(c.speed_mm_s > 0) || !(c.depth_mm > 0)) {
    return InvalidArgumentError(fmt::format(
        "condition: speed {} mm/s and depth {} mm must be positive", c.speed_mm_s, c.depth_mm));
  }
  const double depth = 1e-3 * c.depth_mm, speed = 1e-3 * c.speed_mm_s;
  if (depth >= bed.surface_height - s.particle_diameter) {
    return InvalidArgumentError(
        fmt::format("condition: depth {} mm does not fit the bed ({:.1f} mm deep)", c.depth_mm,
                    1e3 * bed.surface_height));
  }
  if (s.start_x + s.travel > s.length - s.particle_diameter) {
    return InvalidArgumentError(
        fmt::format("{}: start_x + travel = {:.3f} m runs into the end wall at {:.3f} m", s.name,
                    s.start_x + s.travel, s.length));
  }
  const auto t0 = std::chrono::steady_clock::now();
  BinRunSummary sum;
  sum.condition = c;
  sum.variant = variant.name;
  // The envelope the bin was sized for: outside it the travel may hold no steady window (faster)
  // or the failure zone may reach the end wall (deeper).
  std::optional<SizingTerms> sizing;
  if (s.sizing.given) {
    SOILBIN_ASSIGN_OR_RETURN(sizing, ComputeSizing(s));
    if (c.speed_mm_s > s.sizing.max_speed_mm_s || c.depth_mm > s.sizing.max_depth_mm) {
      sum.warnings.push_back(fmt::format(
          "condition {:g} mm/s, {:g} mm lies outside the envelope the bin was sized for (up to "
          "{:g} mm/s and {:g} mm, sizing): the travel or the length may be too short",
          c.speed_mm_s, c.depth_mm, s.sizing.max_speed_mm_s, s.sizing.max_depth_mm));
    }
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) return IoError(out_dir.string() + ": cannot create: " + ec.message());

  // The scenario: the model (with the variant), the bed without the particles in the shank.
  dem::Scenario sc = s.physics;
  sc.name = fmt::format("{}_{}_v{:g}_d{:g}", s.name, variant.name, c.speed_mm_s, c.depth_mm);
  // The walls first, from the physics as written: the variant changes the tool, not the bin.
  AddWallMaterial(s, &sc);
  SOILBIN_RETURN_IF_ERROR(ApplyVariant(variant, &sc));
  SOILBIN_RETURN_IF_ERROR(ToRunSize(s, &sc));
  AddMirrorMaterial(s, &sc);
  if (o.num_threads >= 0)
    sc.options.num_threads = o.num_threads;
  else
    sc.options.num_threads = s.num_threads;
  sc.particles.clear();
  sc.geometry.clear();
  sc.output = {};
  const dem::ShankParameters shank = ShankAt(s, bed, c);
  const auto tris = dem::GenerateShank(shank);
  {
    SOILBIN_ASSIGN_OR_RETURN(const auto ps, dem::ReadCheckpointParticles(bed.checkpoint));
    std::string dump = fmt::format(
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{}\nITEM: ATOMS id type radius x y z\n",
        ps.size());
    std::size_t kept = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (InsideOrTouching(tris, ps[i].position, ps[i].radius)) continue;
      dump += fmt::format("{} 1 {} {} {} {}\n", i + 1, FormatDoubleRoundTrip(ps[i].radius),
                          FormatDoubleRoundTrip(ps[i].position.x()),
                          FormatDoubleRoundTrip(ps[i].position.y()),
                          FormatDoubleRoundTrip(ps[i].position.z()));
      ++kept;
    }
    // The header's count must match the atoms written.
    const std::string head = fmt::format("ITEM: NUMBER OF ATOMS\n{}\n", ps.size());
    dump.replace(dump.find(head), head.size(), fmt::format("ITEM: NUMBER OF ATOMS\n{}\n", kept));
    SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(out_dir / "bed.dump", dump));
  }
  dem::ParticleSourceSpec src;
  src.kind = dem::ParticleSourceSpec::Kind::kLiggghtsDump;
  src.material = s.soil_material;
  src.file = fs::absolute(out_dir / "bed.dump");
  sc.particles.push_back(src);
  sc.geometry = BinWalls(s, s.height, kWallMaterial);
  dem::GeometrySpec tool;
  tool.name = "shank";
  tool.kind = dem::GeometrySpec::Kind::kShank;
  tool.material = s.tool_material;
  tool.shank = shank;
  tool.reference_point = shank.tip;
  tool.motion_times = {0.0, s.ramp_time};
  tool.motion_velocities = {Eigen::Vector3d::Zero(), Eigen::Vector3d(speed, 0, 0)};
  sc.geometry.push_back(tool);
  if (s.active_zone) {
    sc.options.active_zone.enabled = true;
    sc.options.active_zone.rest_speed = s.RestSpeed(speed);
    sc.options.active_zone.wake_distance = s.WakeDistance();
    sc.options.active_zone.interval = s.zone_interval;
  }
  const double dmax = s.particle_diameter * (1 + s.diameter_spread);
  sc.options.domain_min = Eigen::Vector3d(-2 * dmax, s.YMin() - 2 * dmax, -2 * dmax);
  sc.options.domain_max = Eigen::Vector3d(s.length + 2 * dmax, s.width + 2 * dmax, s.height + 1.0);
  SOILBIN_ASSIGN_OR_RETURN(auto sim, dem::BuildSimulation(sc));
  sum.particles = sim->particles().size();
  sum.time_step = sim->time_step();
  const double duration = s.travel / speed + 0.5 * s.ramp_time;
  const auto steps = static_cast<std::int64_t>(std::llround(duration / sim->time_step()));
  const auto force_every =
      std::max<std::int64_t>(1, std::llround(s.force_interval_s / sim->time_step()));
  const auto energy_every =
      std::max<std::int64_t>(1, std::llround(s.energy_interval_s / sim->time_step()));
  // Geometry indices: bin.0 bottom, bin.1 back (x = 0), bin.2 front end (x = L), bin.3/4 sides
  // (no bin.3 with the mirror plane, BinWalls).
  int shank_index = -1;
  std::vector<int> wall_index;
  for (std::size_t g = 0; g < sim->geometries().size(); ++g) {
    const std::string& n = sim->geometries()[g].name;
    if (n == "shank") shank_index = static_cast<int>(g);
    if (n == "bin.0" || n == "bin.2" || n == "bin.3" || n == "bin.4") {
      wall_index.push_back(static_cast<int>(g));
    }
  }
  SOILBIN_CHECK(shank_index >= 0);
  std::string forces = "time_s,draft_N,vertical_N,lateral_N,contacts";
  for (int g : wall_index) {
    forces += fmt::format(",{0}.fx_N,{0}.fy_N,{0}.fz_N", sim->geometries()[g].name);
  }
  forces += "\n";
  std::string energy = dem::EnergyCsvHeader(*sim);
  energy += dem::EnergyCsvRow(sim->Energy());
  ForceTrace trace;
  std::vector<std::vector<Eigen::Vector3d>> wall_trace(wall_index.size());
  std::vector<Eigen::Vector3d> wall_start;
  for (int g : wall_index) wall_start.push_back(sim->geometry_loads()[g].force);
  // A mid-run state of this run in out_dir: continue from it.
  const RunIdentity identity{sc.Hash(),   bed.bed_hash, steps,
                             force_every, energy_every, wall_index.size()};
  std::int64_t first_step = 1, frozen_before = 0;
  std::string checkpoint_name;
  {
    bool dirty = false;
    if (auto st = LoadRunState(out_dir, sc.name, identity, sim.get(), &dirty)) {
      first_step = st->step + 1;
      forces = std::move(st->forces);
      energy = std::move(st->energy);
      trace = std::move(st->trace);
      wall_trace = std::move(st->wall_trace);
      wall_start = std::move(st->wall_start);
      frozen_before = st->frozen_particle_steps;
      LogInfo("{}: resumed at step {} of {} from {}", sc.name, st->step, steps,
              (out_dir / kRunStateFile).string());
    } else if (dirty) {
      // A checkpoint that failed half-way through its load: the bed's simulation again.
      SOILBIN_ASSIGN_OR_RETURN(sim, dem::BuildSimulation(sc));
    }
  }
  fs::remove(out_dir / "bed.dump", ec);
  Eigen::Vector3d acc = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> wall_acc(wall_index.size(), Eigen::Vector3d::Zero());
  double contacts_acc = 0;
  std::int64_t in_acc = 0;
  const double load = s.LoadFactor();
  std::optional<ProgressBar> bar;
  if (o.progress) {
    bar.emplace(steps, "steps");
    bar->Advance(first_step - 1);
  }
  auto last_checkpoint = std::chrono::steady_clock::now();
  for (std::int64_t k = first_step; k <= steps; ++k) {
    SOILBIN_RETURN_IF_ERROR(sim->Step(1));
    const auto& loads = sim->geometry_loads();
    acc += loads[shank_index].force;
    contacts_acc += loads[shank_index].contacts;
    for (std::size_t w = 0; w < wall_index.size(); ++w) wall_acc[w] += loads[wall_index[w]].force;
    ++in_acc;
    if (k % force_every == 0) {
      // Mean over the interval (a box filter, like a load cell's anti-aliasing), stamped at its
      // centre.
      const Eigen::Vector3d f = acc / static_cast<double>(in_acc);
      const double t = sim->time() - 0.5 * (in_acc - 1) * sim->time_step();
      trace.time_s.push_back(t);
      // The full tool's forces: with the mirror plane the simulated half carries half the draft
      // and half the vertical force, and the halves' lateral forces cancel.
      const double draft = load * -f.x(), vertical = load * -f.z();
      const double lateral = s.mirror_plane ? 0.0 : f.y();
      trace.draft_N.push_back(draft);
      trace.vertical_N.push_back(vertical);
      trace.lateral_N.push_back(lateral);
      forces +=
          fmt::format("{},{},{},{},{:.3g}", FormatDoubleRoundTrip(t), FormatDoubleRoundTrip(draft),
                      FormatDoubleRoundTrip(vertical), FormatDoubleRoundTrip(lateral),
                      load * contacts_acc / static_cast<double>(in_acc));
      for (std::size_t w = 0; w < wall_index.size(); ++w) {
        const Eigen::Vector3d fw = wall_acc[w] / static_cast<double>(in_acc);
        wall_trace[w].push_back(fw);
        forces += fmt::format(",{},{},{}", FormatDoubleRoundTrip(fw.x()),
                              FormatDoubleRoundTrip(fw.y()), FormatDoubleRoundTrip(fw.z()));
        wall_acc[w].setZero();
      }
      forces += "\n";
      acc.setZero();
      contacts_acc = 0;
      in_acc = 0;
    }
    if (k % energy_every == 0) energy += dem::EnergyCsvRow(sim->Energy());
    if (bar && k % 100 == 0) bar->Advance(100);
    // A mid-run checkpoint where the box filter has just been emptied.
    if (o.checkpoint_every_s > 0 && k % force_every == 0 && k < steps &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint).count() >=
            o.checkpoint_every_s) {
      RunState st;
      st.step = k;
      st.forces = forces;
      st.energy = energy;
      st.trace = trace;
      st.wall_trace = wall_trace;
      st.wall_start = wall_start;
      st.frozen_particle_steps = frozen_before + sim->stats().frozen_particle_steps;
      SOILBIN_RETURN_IF_ERROR(SaveRunState(out_dir, identity, st, *sim, &checkpoint_name));
      last_checkpoint = std::chrono::steady_clock::now();
    }
  }
  bar.reset();
  sum.steps = sim->step_count();
  if (sum.steps > 0 && sum.particles > 0) {
    sum.frozen_fraction = static_cast<double>(frozen_before + sim->stats().frozen_particle_steps) /
                          (static_cast<double>(sum.steps) * static_cast<double>(sum.particles));
  }
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(out_dir / "forces.csv", forces));
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(out_dir / "energy.csv", energy));
  sum.outputs = {out_dir / "forces.csv", out_dir / "energy.csv"};
  std::vector<profile::ProfilePoint> prof;  // The rupture profile drawn and written.

  // Steady draft: the lab routine, the lab options.
  SOILBIN_ASSIGN_OR_RETURN(const SteadyForces steady, SummarizeSteadyForces(trace, s.steady));
  sum.steady_found = steady.found;
  sum.steady_reason = steady.reason;
  if (steady.found) {
    sum.draft_N = steady.draft_N;
    sum.draft_sd_N = steady.draft_sd_N;
    sum.steady_start_s = steady.start_s;
    sum.steady_end_s = steady.end_s;
    sum.vertical_N = steady.vertical_N;
    sum.lateral_N = steady.lateral_N;
    // Wall forces over the same window, against the start (the bed's own weight and pressure).
    for (std::size_t w = 0; w < wall_index.size(); ++w) {
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      int n = 0;
      for (std::size_t i = 0; i < trace.time_s.size(); ++i) {
        if (trace.time_s[i] >= steady.start_s && trace.time_s[i] <= steady.end_s) {
          mean += wall_trace[w][i];
          ++n;
        }
      }
      if (n == 0) continue;
      mean /= n;
      const Eigen::Vector3d change = mean - wall_start[w];
      // With the mirror plane the full bin's bottom and end wall carry twice the half's change;
      // its side wall bin.4 is the same wall.
      const bool own_wall = sim->geometries()[wall_index[w]].name == "bin.4";
      const double horizontal = (own_wall ? 1.0 : load) * std::hypot(change.x(), change.y());
      const double ratio =
          std::abs(steady.draft_N) > 0 ? horizontal / std::abs(steady.draft_N) : 0.0;
      sum.max_wall_force_ratio = std::max(sum.max_wall_force_ratio, ratio);
      if (ratio > s.wall_force_ratio) {
        sum.warnings.push_back(fmt::format(
            "wall {}: horizontal force changed by {:.2f} N during the steady window, {:.0f} % of "
            "the draft (limit {:.0f} %): the bin is too tight",
            sim->geometries()[wall_index[w]].name, horizontal, 100 * ratio,
            100 * s.wall_force_ratio));
      }
    }
  }

  // Rupture at the measuring cross-section(s), from where every particle started and ended.
  std::vector<char> loosened;
  int loosened_total = 0;
  {
    const auto& p = sim->particles();
    ParticleMotion motion;
    motion.x0.assign(p.x0.begin(), p.x0.end());
    motion.y0.assign(p.y0.begin(), p.y0.end());
    motion.z0.assign(p.z0.begin(), p.z0.end());
    motion.x.assign(p.x.begin(), p.x.end());
    motion.y.assign(p.y.begin(), p.y.end());
    motion.z.assign(p.z.begin(), p.z.end());
    motion.radius.assign(p.radius.begin(), p.radius.end());
    BinRupture rupture = AnalyzeBinRupture(s, motion);
    sum.rupture_found = rupture.found;
    sum.rupture_reason = rupture.reason;
    sum.rupture_mm2 = rupture.rupture_mm2;
    sum.width_mm = rupture.width_mm;
    sum.height_mm = rupture.height_mm;
    sum.section_particles = rupture.section_particles;
    sum.loosened_particles = rupture.loosened_particles;
    sum.section_x_m = rupture.section_x_m;
    sum.section_area_mm2 = rupture.section_area_mm2;
    sum.rupture_sections_found = rupture.sections_found;
    sum.rupture_section_sd_mm2 = rupture.section_sd_mm2;
    sum.warnings.insert(sum.warnings.end(), rupture.warnings.begin(), rupture.warnings.end());
    prof = std::move(rupture.profile);
    loosened = std::move(rupture.loosened);
    loosened_total = rupture.loosened_total;
    // How close the loosened soil came to each boundary, and how far ahead of the tool's bottom
    // front corner (fore_aft_width sin(rake) ahead of the tip) at the end of the travel it reached.
    sum.through_mirror_plane = rupture.through_mirror_plane;
    if (loosened_total > 0) {
      sum.end_wall_clearance_m = s.length - rupture.loosened_max_x0;
      sum.side_wall_clearance_m = s.width - rupture.loosened_max_y0;
      if (!s.mirror_plane) {
        sum.side_wall_clearance_m = std::min(sum.side_wall_clearance_m, rupture.loosened_min_y0);
      }
      sum.bottom_clearance_m = rupture.loosened_min_z0;
      const double front = s.start_x + s.travel + s.ToolFrontOffset();
      sum.reach_ahead_m = rupture.loosened_max_x0 - front;
      sum.reach_ahead_depths = sum.reach_ahead_m / depth;
      if (sizing && sum.reach_ahead_depths > sizing->failure_zone_depths) {
        sum.warnings.push_back(fmt::format(
            "the loosened soil reached {:.0f} mm ({:.2f} depths) ahead of the tool, beyond the "
            "failure zone the sizing assumes ({:.2f} depths): raise sizing.failure_zone_depths "
            "(at the deepest depth the bin's end margin is too short)",
            1e3 * sum.reach_ahead_m, sum.reach_ahead_depths, sizing->failure_zone_depths));
      }
    }
  }
  if (sizing && s.sizing.auto_travel && !sum.steady_found) {
    sum.warnings.push_back(fmt::format(
        "the travel was sized for a {:.2f} s steady window after {:.0f} mm of approach, but the "
        "steady routine found none: raise sizing.steady_window_s or sizing.approach_depths",
        sizing->steady_window_s, 1e3 * sizing->approach_m));
  }
  // The active zone is wide enough when no loosened particle started outside it: farther than
  // wake_distance - wall_margin from the shank at every point of its path (sampled every half
  // margin). Beyond that the soil was frozen until something woke it, so a loosened particle
  // there means the disturbance outran the zone.
  if (s.active_zone && loosened_total > 0) {
    const auto& p = sim->particles();
    const double margin = s.WallMargin();
    const auto& tool_geo = sim->geometries()[shank_index];
    const Eigen::Vector3d d_end = tool_geo.motion.Displacement(sim->time());
    const double reach = std::max(0.0, s.WakeDistance() - margin);
    const int samples = 1 + static_cast<int>(std::ceil(d_end.norm() / (0.5 * margin)));
    int outside = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!loosened[i]) continue;
      const Eigen::Vector3d x0(p.x0[i], p.y0[i], p.z0[i]);
      bool inside = false;
      for (int k = 0; k <= samples && !inside; ++k) {
        const Eigen::Vector3d xl = x0 - d_end * (static_cast<double>(k) / samples);
        for (const auto& t : tris) {
          dem::MeshFeature f;
          int idx;
          const Eigen::Vector3d c =
              dem::ClosestPointOnTriangle(xl, t.v[0], t.v[1], t.v[2], &f, &idx);
          if ((xl - c).norm() < reach) {
            inside = true;
            break;
          }
        }
      }
      outside += inside ? 0 : 1;
    }
    sum.beyond_active_zone = outside;
    if (outside > 0) {
      sum.warnings.push_back(fmt::format(
          "{} loosened particle(s) started beyond the active zone (farther than wake_distance "
          "{:.0f} mm less the margin from the shank's path): raise active_zone.wake_distance",
          outside, 1e3 * s.WakeDistance()));
    }
  }
  {
    std::string csv = "y_mm,z_mm\n";
    for (const auto& q : prof)
      csv += fmt::format("{},{}\n", FormatDoubleRoundTrip(q.x_mm), FormatDoubleRoundTrip(q.z_mm));
    SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(out_dir / "profile.csv", csv));
    sum.outputs.push_back(out_dir / "profile.csv");
  }
  for (const auto& w : sum.warnings) LogWarning("{}: {}", sc.name, w);

  if (s.figures) {
    auto figs = DrawBinFigures(*sim, s, bed, trace, energy, prof, sum, out_dir);
    if (figs.ok()) {
      sum.outputs.insert(sum.outputs.end(), figs->begin(), figs->end());
    } else {
      LogWarning("{}: figures skipped: {}", sc.name, figs.status().message());
    }
  }
  sum.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  json j = {{"bin", s.name},
            {"variant", variant.name},
            {"speed_mm_s", c.speed_mm_s},
            {"depth_mm", c.depth_mm},
            {"bed_hash", fmt::format("{:016x}", bed.bed_hash)},
            {"bed_bulk_density_kg_m3", bed.bulk_density},
            {"particles", sum.particles},
            {"mirror_plane", s.mirror_plane},
            {"steps", sum.steps},
            {"time_step_s", sum.time_step},
            {"steady_found", sum.steady_found},
            {"steady_reason", sum.steady_reason},
            {"steady_start_s", sum.steady_start_s},
            {"steady_end_s", sum.steady_end_s},
            {"rupture_found", sum.rupture_found},
            {"rupture_reason", sum.rupture_reason},
            {"section_x_m", s.SectionX()},
            {"sections_x_m", sum.section_x_m},
            {"section_rupture_mm2",
             [&] {
               json a = json::array();
               for (double v : sum.section_area_mm2)
                 a.push_back(std::isfinite(v) ? json(v) : json(nullptr));
               return a;
             }()},
            {"rupture_sections_found", sum.rupture_sections_found},
            {"rupture_section_sd_mm2", std::isfinite(sum.rupture_section_sd_mm2)
                                           ? json(sum.rupture_section_sd_mm2)
                                           : json(nullptr)},
            {"section_particles", sum.section_particles},
            {"loosened_in_section", sum.loosened_particles},
            {"max_wall_force_ratio", sum.max_wall_force_ratio},
            {"active_zone", s.active_zone},
            {"frozen_fraction", sum.frozen_fraction},
            {"warnings", sum.warnings},
            {"wall_seconds", sum.wall_seconds}};
  auto num = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  for (const auto& [n, v] : sum.Outputs()) j[n] = num(v);
  // The box and the stroke the run used (resolved when the bin file says `auto`).
  j["length_m"] = s.length;
  j["travel_m"] = s.travel;
  j["start_x_m"] = s.start_x;
  if (sizing) {
    j["sizing"] = {{"auto_length", s.sizing.auto_length},
                   {"auto_travel", s.sizing.auto_travel},
                   {"max_speed_mm_s", s.sizing.max_speed_mm_s},
                   {"max_depth_mm", s.sizing.max_depth_mm},
                   {"failure_zone_depths", sizing->failure_zone_depths},
                   {"failure_zone_m", sizing->failure_zone_m},
                   {"approach_depths", sizing->approach_depths},
                   {"approach_m", sizing->approach_m},
                   {"ramp_m", sizing->ramp_m},
                   {"running_half_window_s", sizing->running_half_s},
                   {"steady_window_s", sizing->steady_window_s},
                   {"travel_m", sizing->travel_m},
                   {"tool_front_m", sizing->tool_front_m},
                   {"wall_margin_m", sizing->wall_margin_m},
                   {"length_m", sizing->length_m},
                   {"auto_start_x", s.sizing.auto_start_x},
                   {"start_x_m", sizing->start_x_m},
                   {"auto_section_x", s.sizing.auto_section_x},
                   {"auto_section_span", s.sizing.auto_section_span},
                   {"steady_from_m", sizing->steady_from_m},
                   {"steady_to_m", sizing->steady_to_m}};
    // The approach the run needed: the tool's travel where the steady window's running average
    // starts (t_start - h), against the rule's approach_m.
    if (sum.steady_found) {
      const double t_a = sum.steady_start_s - sizing->running_half_s;
      j["sizing"]["measured_approach_m"] =
          t_a <= s.ramp_time ? 0.5 * speed * t_a * t_a / std::max(s.ramp_time, 1e-12)
                             : speed * (t_a - 0.5 * s.ramp_time);
    }
  }
  j["domain"] = {{"wall_margin_m", s.WallMargin()},
                 {"end_wall_clearance_m", num(sum.end_wall_clearance_m)},
                 {"side_wall_clearance_m", num(sum.side_wall_clearance_m)},
                 {"bottom_clearance_m", num(sum.bottom_clearance_m)},
                 {"reach_ahead_m", num(sum.reach_ahead_m)},
                 {"reach_ahead_depths", num(sum.reach_ahead_depths)},
                 {"beyond_active_zone", sum.beyond_active_zone},
                 {"through_mirror_plane", sum.through_mirror_plane}};
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(out_dir / "summary.json", j.dump(2) + "\n"));
  sum.outputs.push_back(out_dir / "summary.json");
  RemoveRunState(out_dir);
  return sum;
}

}  // namespace soilbin::soil_bin
