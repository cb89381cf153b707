#include "soilbin/soil_bin/liggghts_deck.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "internal.h"
#include "soilbin/core/file_util.h"
#include "soilbin/core/logging.h"
#include "soilbin/core/process.h"
#include "soilbin/core/strings.h"
#include "soilbin/dem/material.h"

namespace soilbin::soil_bin {
namespace fs = std::filesystem;

namespace {

// LIGGGHTS 3.8's Hertz model refuses a restitution at or below this ("0.05 < e <= 1 required").
constexpr double kMinLiggghtsRestitution = 0.05;
// rolling_epsd's default stiffness factor f_k (k_r = f_k mu_r^2 R*^2 k_n, k_n the secant Hertz
// stiffness): LIGGGHTS' epsd3 takes f_k as the global `rollingStiffness` (>= 1 in SI units).
// (epsd2 is another spring: k_r = k_t R*^2, 3.2x stiffer on the benchmark material.)
constexpr double kDefaultStiffnessFactor = 2.25;

const dem::Material* FindMaterial(const dem::Scenario& sc, const std::string& name) {
  for (const auto& m : sc.materials) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

const dem::PairProperties* FindPairProperties(const dem::Scenario& sc, const std::string& a,
                                              const std::string& b) {
  for (const auto& p : sc.pairs) {
    if ((p.a == a && p.b == b) || (p.a == b && p.b == a)) return &p.properties;
  }
  return nullptr;
}

double Given(const dem::EffectSetting& e, const std::string& name, double fallback) {
  for (const auto& [k, v] : e.given) {
    if (k == name) return v;
  }
  return fallback;
}

// The LIGGGHTS view of one pair: restitution, friction, rolling coefficient (0: no rolling).
struct PairMap {
  double restitution = 0, friction = 0, rolling = 0;
  bool has_rolling = false;
  double stiffness_factor = kDefaultStiffnessFactor;
};

Result<PairMap> MapPair(const dem::Scenario& sc, const std::string& a, const std::string& b) {
  const dem::PairProperties* p = FindPairProperties(sc, a, b);
  if (!p) return InvalidArgumentError(fmt::format("the model has no pair {}-{}", a, b));
  PairMap m;
  m.restitution = p->restitution;
  m.friction = p->friction;
  if (!(m.restitution > kMinLiggghtsRestitution)) {
    return InvalidArgumentError(
        fmt::format("pair {}-{}: restitution {} is at or below LIGGGHTS' limit of {} (its Hertz "
                    "model refuses it)",
                    a, b, m.restitution, kMinLiggghtsRestitution));
  }
  for (const auto& e : p->effects) {
    if (e.name == "rolling_epsd") {
      m.stiffness_factor = Given(e, "stiffness_factor", kDefaultStiffnessFactor);
      if (!(m.stiffness_factor >= 1)) {
        return InvalidArgumentError(fmt::format(
            "pair {}-{}: rolling_epsd's stiffness_factor {} is below the 1 that LIGGGHTS' epsd3 "
            "accepts (rollingStiffness >= 1 in SI units)",
            a, b, m.stiffness_factor));
      }
      m.rolling = Given(e, "coefficient", p->rolling_friction);
      m.has_rolling = true;
      continue;
    }
    return InvalidArgumentError(fmt::format(
        "pair {}-{}: the effect '{}' has no LIGGGHTS equivalent that this export has checked "
        "against the bundled engine (exported: Hertz-Mindlin, rolling_epsd as epsd3)",
        a, b, e.name));
  }
  return m;
}

}  // namespace

Result<LiggghtsDeck> WriteLiggghtsDeck(const BinSettings& s, const BedSummary& bed,
                                       const Condition& c, const Variant& variant,
                                       const fs::path& directory) {
  // The deck is the full box: a half bin against the mirror plane, or frozen soil, has no
  // counterpart in it (the bed would be half a bed in a whole box).
  if (s.mirror_plane) {
    return InvalidArgumentError(
        "the bin file sets bin.mirror_plane: the LIGGGHTS deck has no symmetry plane; run the "
        "full bin (mirror_plane: false) on LIGGGHTS");
  }
  if (s.active_zone) {
    return InvalidArgumentError(
        "the bin file sets active_zone: LIGGGHTS integrates every particle; switch it off for the "
        "LIGGGHTS deck");
  }
  dem::Scenario sc = s.physics;
  // The walls' own type with the physics file's soil-tool contact, as RunBin does
  // (AddWallMaterial): the variant changes the tool, not the bin.
  AddWallMaterial(s, &sc);
  SOILBIN_RETURN_IF_ERROR(ApplyVariant(variant, &sc));
  // The model at the run's particle size, as RunBin uses it (coarse-graining rules).
  SOILBIN_RETURN_IF_ERROR(ToRunSize(s, &sc));
  if (sc.options.damping != dem::DampingCalibration::kEdem) {
    return InvalidArgumentError(
        "the model's damping calibration is 'exact'; LIGGGHTS' Hertz damping is the EDEM one "
        "(damping: edem)");
  }
  const dem::Material* soil = FindMaterial(sc, s.soil_material);
  const dem::Material* tool = FindMaterial(sc, s.tool_material);
  if (!soil || !tool) return InvalidArgumentError("the model lacks the soil or tool material");
  SOILBIN_ASSIGN_OR_RETURN(const PairMap ss, MapPair(sc, s.soil_material, s.soil_material));
  SOILBIN_ASSIGN_OR_RETURN(const PairMap st, MapPair(sc, s.soil_material, s.tool_material));
  SOILBIN_ASSIGN_OR_RETURN(const PairMap sw, MapPair(sc, s.soil_material, kWallMaterial));
  // Tool-tool contacts never happen (one rigid shank, fixed walls) but LIGGGHTS wants every
  // type pair: the model's, else the soil-tool one (also for tool-walls and walls-walls).
  PairMap tt = st;
  if (FindPairProperties(sc, s.tool_material, s.tool_material)) {
    SOILBIN_ASSIGN_OR_RETURN(tt, MapPair(sc, s.tool_material, s.tool_material));
  }
  const double speed = 1e-3 * c.speed_mm_s;
  if (!(speed > 0) || !(c.depth_mm > 0)) {
    return InvalidArgumentError(fmt::format("condition {} mm/s, {} mm: expected positive values",
                                            c.speed_mm_s, c.depth_mm));
  }

  // The bed less the particles in the shank (RunBin's rule), and the engine's time step.
  SOILBIN_ASSIGN_OR_RETURN(const auto ps, dem::ReadCheckpointParticles(bed.checkpoint));
  const auto tris = dem::GenerateShank(ShankAt(s, bed, c));
  const double dmax = s.particle_diameter * (1 + s.diameter_spread);
  // The bundled engine's domain, grown to hold the shank over its whole stroke: LIGGGHTS stops
  // when a mesh element leaves the box (the raked shank reaches far behind the back wall).
  Eigen::Vector3d lo(-2 * dmax, -2 * dmax, -2 * dmax);
  Eigen::Vector3d hi(s.length + 2 * dmax, s.width + 2 * dmax, s.height + 1.0);
  for (const auto& t : tris) {
    for (const auto& v : t.v) {
      lo = lo.cwiseMin(v - Eigen::Vector3d::Constant(dmax));
      hi = hi.cwiseMax(v + Eigen::Vector3d(s.travel + dmax, dmax, dmax));
    }
  }
  std::string atoms;
  std::size_t kept = 0;
  double rmin = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (InsideOrTouching(tris, ps[i].position, ps[i].radius)) continue;
    ++kept;
    rmin = std::min(rmin, ps[i].radius);
    atoms += fmt::format(
        "{} 1 {} {} {} {} {}\n", kept, FormatDoubleRoundTrip(2 * ps[i].radius),
        FormatDoubleRoundTrip(soil->density), FormatDoubleRoundTrip(ps[i].position.x()),
        FormatDoubleRoundTrip(ps[i].position.y()), FormatDoubleRoundTrip(ps[i].position.z()));
  }
  if (kept == 0) return FailedPreconditionError(bed.checkpoint.string() + ": no particles left");
  const double dt = sc.options.time_step > 0
                        ? sc.options.time_step
                        : sc.options.rayleigh_fraction * dem::RayleighTimeStep(rmin, *soil);
  const double duration = s.travel / speed + 0.5 * s.ramp_time;
  LiggghtsDeck deck;
  deck.directory = directory;
  deck.input = directory / "in.soil_bin";
  deck.forces = directory / "forces.txt";
  deck.bed = directory / "bed.data";
  deck.particles_end = directory / "particles_end.txt";
  deck.particles = kept;
  deck.time_step = dt;
  deck.steps = static_cast<std::int64_t>(std::llround(duration / dt));
  deck.force_every = std::max<std::int64_t>(1, std::llround(s.force_interval_s / dt));
  deck.rolling = ss.has_rolling;

  const std::string data = fmt::format(
      "LIGGGHTS data file of soil bin {} (soilbin-dem export liggghts): the bed {:016x} less the "
      "shank's start position\n\n{} atoms\n3 atom types\n\n{} {} xlo xhi\n{} {} ylo yhi\n{} {} "
      "zlo zhi\n\nAtoms\n\n{}",
      s.name, bed.bed_hash, kept, FormatDoubleRoundTrip(lo.x()), FormatDoubleRoundTrip(hi.x()),
      FormatDoubleRoundTrip(lo.y()), FormatDoubleRoundTrip(hi.y()), FormatDoubleRoundTrip(lo.z()),
      FormatDoubleRoundTrip(hi.z()), atoms);

  // Types 1 soil, 2 tool (the shank), 3 the bin walls: a symmetric 3 x 3 matrix, row by row.
  auto pair3 = [](double ss_v, double st_v, double sw_v, double tt_v) {
    return fmt::format("{0} {1} {2} {1} {3} {3} {2} {3} {3}", FormatDoubleRoundTrip(ss_v),
                       FormatDoubleRoundTrip(st_v), FormatDoubleRoundTrip(sw_v),
                       FormatDoubleRoundTrip(tt_v));
  };
  // epsd3's stiffness factor is one global value: the pairs with rolling must agree on it.
  for (const auto& [name, p] : {std::pair{"soil-tool", &st}, std::pair{"soil-walls", &sw}}) {
    if (ss.has_rolling && p->has_rolling && ss.stiffness_factor != p->stiffness_factor) {
      return InvalidArgumentError(fmt::format(
          "rolling_epsd's stiffness_factor differs between the soil-soil ({}) and {} ({}) "
          "pairs; LIGGGHTS' epsd3 has one rollingStiffness",
          ss.stiffness_factor, name, p->stiffness_factor));
    }
  }
  if (!ss.has_rolling && st.has_rolling && sw.has_rolling &&
      st.stiffness_factor != sw.stiffness_factor) {
    return InvalidArgumentError(fmt::format(
        "rolling_epsd's stiffness_factor differs between the soil-tool ({}) and soil-walls ({}) "
        "pairs; LIGGGHTS' epsd3 has one rollingStiffness",
        st.stiffness_factor, sw.stiffness_factor));
  }
  const bool any_rolling = ss.has_rolling || st.has_rolling || sw.has_rolling;
  const double stiffness_factor = ss.has_rolling   ? ss.stiffness_factor
                                  : st.has_rolling ? st.stiffness_factor
                                                   : sw.stiffness_factor;
  auto model = [](bool rolling) {
    return std::string("hertz tangential history") + (rolling ? " rolling_friction epsd3" : "");
  };
  const std::string particle_model = model(ss.has_rolling);
  const std::string tool_model = model(st.has_rolling);
  const std::string wall_model = model(sw.has_rolling);
  const double skin = std::max(0.25 * dmax, 10 * speed * dt);
  std::string in = fmt::format(
      "# LIGGGHTS 3.8 deck of the virtual soil bin {bin}, written by soilbin-dem export liggghts\n"
      "# condition: {v} mm/s, {d} mm; variant {var}; bed {hash:016x} ({n} particles)\n"
      "# Run: mpirun -np N liggghts -in in.soil_bin   (the tool force goes to forces.txt)\n"
      "atom_style granular\n"
      "atom_modify map array\n"
      "boundary f f f\n"
      "newton off\n"
      "communicate single vel yes\n"
      "units si\n"
      "processors * * 1\n"
      "read_data bed.data\n"
      "neighbor {skin} bin\n"
      "neigh_modify delay 0\n"
      "fix m1 all property/global youngsModulus peratomtype {e1} {e2} {e2}\n"
      "fix m2 all property/global poissonsRatio peratomtype {nu1} {nu2} {nu2}\n"
      "fix m3 all property/global coefficientRestitution peratomtypepair 3 {rest}\n"
      "fix m4 all property/global coefficientFriction peratomtypepair 3 {fric}\n"
      "{rollfix}"
      "pair_style gran model {pmodel}\n"
      "pair_coeff * *\n"
      "timestep {dt}\n"
      "fix g all gravity {g} vector {gx} {gy} {gz}\n"
      "fix wz0 all wall/gran model {wmodel} primitive type 3 zplane 0.0\n"
      "fix wx0 all wall/gran model {wmodel} primitive type 3 xplane 0.0\n"
      "fix wx1 all wall/gran model {wmodel} primitive type 3 xplane {L}\n"
      "fix wy0 all wall/gran model {wmodel} primitive type 3 yplane 0.0\n"
      "fix wy1 all wall/gran model {wmodel} primitive type 3 yplane {W}\n"
      "fix shank all mesh/surface/stress file shank.stl type 2\n"
      "fix wshank all wall/gran model {tmodel} mesh n_meshes 1 meshes shank\n"
      "fix integ all nve/sphere\n"
      "# The tool's speed: 0 to {speed} m/s over the ramp of {ramp} s, then constant (as the\n"
      "# bundled engine's velocity knots).\n"
      "variable vx equal {speed}*(step*{dt}/{ramp}<1)*step*{dt}/{ramp}+{speed}*(step*{dt}/{ramp}"
      ">=1)\n"
      "variable vy equal 0\n"
      "variable vz equal 0\n"
      "fix mv all move/mesh mesh shank linear/variable v_vx v_vy v_vz\n"
      "# The tool force averaged over each force interval (the bundled engine's box filter).\n"
      "fix ftool all ave/time 1 {every} {every} f_shank[1] f_shank[2] f_shank[3] file "
      "forces.txt\n"
      "thermo_style custom step atoms ke f_shank[1] f_shank[3] cpu\n"
      "thermo {thermo}\n"
      "thermo_modify lost ignore norm no\n"
      "run {steps}\n"
      "# Every particle at the end, for the rupture analysis (start: bed.data).\n"
      "write_dump all custom particles_end.txt id radius x y z modify sort id\n",
      fmt::arg("bin", s.name), fmt::arg("v", FormatDoubleRoundTrip(c.speed_mm_s)),
      fmt::arg("d", FormatDoubleRoundTrip(c.depth_mm)), fmt::arg("var", variant.name),
      fmt::arg("hash", bed.bed_hash), fmt::arg("n", kept),
      fmt::arg("skin", FormatDoubleRoundTrip(skin)),
      fmt::arg("e1", FormatDoubleRoundTrip(soil->YoungsModulus())),
      fmt::arg("e2", FormatDoubleRoundTrip(tool->YoungsModulus())),
      fmt::arg("nu1", FormatDoubleRoundTrip(soil->poisson_ratio)),
      fmt::arg("nu2", FormatDoubleRoundTrip(tool->poisson_ratio)),
      fmt::arg("rest", pair3(ss.restitution, st.restitution, sw.restitution, tt.restitution)),
      fmt::arg("fric", pair3(ss.friction, st.friction, sw.friction, tt.friction)),
      fmt::arg("rollfix",
               any_rolling ? fmt::format("fix m5 all property/global coefficientRollingFriction "
                                         "peratomtypepair 3 {}\n"
                                         "fix m6 all property/global rollingStiffness scalar {}\n"
                                         "# no rolling dashpot, as the bundled rolling_epsd\n"
                                         "fix m7 all property/global "
                                         "coefficientRollingViscousDamping peratomtypepair 3 "
                                         "0 0 0 0 0 0 0 0 0\n",
                                         pair3(ss.rolling, st.has_rolling ? st.rolling : 0.0,
                                               sw.has_rolling ? sw.rolling : 0.0,
                                               tt.has_rolling ? tt.rolling : 0.0),
                                         FormatDoubleRoundTrip(stiffness_factor))
                           : std::string()),
      fmt::arg("pmodel", particle_model), fmt::arg("wmodel", wall_model),
      fmt::arg("tmodel", tool_model), fmt::arg("dt", FormatDoubleRoundTrip(dt)),
      fmt::arg("g", FormatDoubleRoundTrip(sc.options.gravity.norm())),
      fmt::arg("gx", FormatDoubleRoundTrip(sc.options.gravity.x() / sc.options.gravity.norm())),
      fmt::arg("gy", FormatDoubleRoundTrip(sc.options.gravity.y() / sc.options.gravity.norm())),
      fmt::arg("gz", FormatDoubleRoundTrip(sc.options.gravity.z() / sc.options.gravity.norm())),
      fmt::arg("L", FormatDoubleRoundTrip(s.length)), fmt::arg("W", FormatDoubleRoundTrip(s.width)),
      fmt::arg("speed", FormatDoubleRoundTrip(speed)),
      fmt::arg("ramp", FormatDoubleRoundTrip(s.ramp_time)), fmt::arg("every", deck.force_every),
      fmt::arg("thermo", std::max<std::int64_t>(1, deck.steps / 10)),
      fmt::arg("steps", deck.steps));

  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(deck.bed, data));
  SOILBIN_RETURN_IF_ERROR(dem::WriteStlAscii(directory / "shank.stl", tris, "shank"));
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(deck.input, in));
  const nlohmann::json j = {{"bin", s.name},
                            {"speed_mm_s", c.speed_mm_s},
                            {"depth_mm", c.depth_mm},
                            {"variant", variant.name},
                            {"bed_hash", fmt::format("{:016x}", bed.bed_hash)},
                            {"particles", kept},
                            {"time_step_s", dt},
                            {"steps", deck.steps},
                            {"force_every", deck.force_every},
                            {"rolling_epsd3", deck.rolling}};
  SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(directory / "deck.json", j.dump(2) + "\n"));
  return deck;
}

Result<ForceTrace> ReadLiggghtsForces(const LiggghtsDeck& deck) {
  SOILBIN_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(deck.forces));
  ForceTrace f;
  int line_no = 0;
  for (const auto& line : Split(text, '\n')) {
    ++line_no;
    const std::string t(Trim(line));
    if (t.empty() || t[0] == '#') continue;
    std::vector<double> v;
    for (const auto& w : Split(t, ' ')) {
      if (w.empty()) continue;
      const auto x = ParseDouble(w);
      if (!x) {
        return ParseError(fmt::format("{}:{}: expected numbers (step fx fy fz), found '{}'",
                                      deck.forces.string(), line_no, w));
      }
      v.push_back(*x);
    }
    if (v.size() != 4) {
      return ParseError(fmt::format("{}:{}: expected 4 columns (step fx fy fz), found {}",
                                    deck.forces.string(), line_no, v.size()));
    }
    // Row at step k averages steps k - N + 1 .. k: stamped at the interval's centre.
    f.time_s.push_back((v[0] - 0.5 * (deck.force_every - 1)) * deck.time_step);
    f.draft_N.push_back(-v[1]);
    f.lateral_N.push_back(v[2]);
    f.vertical_N.push_back(-v[3]);
  }
  if (f.time_s.empty()) {
    return DataError(deck.forces.string() + ": no force samples (did LIGGGHTS run?)");
  }
  return f;
}

namespace {

// The numbers of one whitespace-separated row.
bool ParseRow(std::string_view line, std::vector<double>* v) {
  v->clear();
  for (const auto& w : Split(Trim(line), ' ')) {
    if (w.empty()) continue;
    const auto x = ParseDouble(w);
    if (!x) return false;
    v->push_back(*x);
  }
  return true;
}

}  // namespace

Result<ParticleMotion> ReadLiggghtsMotion(const LiggghtsDeck& deck) {
  ParticleMotion m;
  {
    // bed.data's Atoms section: "id type diameter density x y z", ids 1..N in order.
    SOILBIN_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(deck.bed));
    const auto lines = Split(text, '\n');
    std::size_t k = 0;
    while (k < lines.size() && Trim(lines[k]) != "Atoms") ++k;
    if (k == lines.size()) return ParseError(deck.bed.string() + ": no Atoms section");
    std::vector<double> v;
    for (++k; k < lines.size(); ++k) {
      if (Trim(lines[k]).empty()) {
        if (m.size() > 0) break;
        continue;
      }
      if (!ParseRow(lines[k], &v) || v.size() != 7 || v[0] != static_cast<double>(m.size() + 1)) {
        return ParseError(fmt::format("{}:{}: expected atom {} as 'id type diameter density x y z'",
                                      deck.bed.string(), k + 1, m.size() + 1));
      }
      m.radius.push_back(0.5 * v[2]);
      m.x0.push_back(v[4]);
      m.y0.push_back(v[5]);
      m.z0.push_back(v[6]);
    }
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  m.x.assign(m.size(), nan);
  m.y.assign(m.size(), nan);
  m.z.assign(m.size(), nan);
  // write_dump custom: "ITEM: ATOMS id radius x y z" rows after the header items.
  SOILBIN_ASSIGN_OR_RETURN(const std::string text, ReadFileToString(deck.particles_end));
  const auto lines = Split(text, '\n');
  bool atoms = false;
  std::vector<double> v;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const std::string_view t = Trim(lines[k]);
    if (t.starts_with("ITEM:")) {
      if (t.starts_with("ITEM: ATOMS") && t != "ITEM: ATOMS id radius x y z") {
        return ParseError(fmt::format("{}:{}: expected 'ITEM: ATOMS id radius x y z'",
                                      deck.particles_end.string(), k + 1));
      }
      atoms = t.starts_with("ITEM: ATOMS");
      continue;
    }
    if (!atoms || t.empty()) continue;
    if (!ParseRow(t, &v) || v.size() != 5 || !(v[0] >= 1) || v[0] > static_cast<double>(m.size())) {
      return ParseError(
          fmt::format("{}:{}: expected 'id radius x y z' with an id of bed.data's "
                      "1..{}",
                      deck.particles_end.string(), k + 1, m.size()));
    }
    const auto i = static_cast<std::size_t>(v[0]) - 1;
    m.x[i] = v[2];
    m.y[i] = v[3];
    m.z[i] = v[4];
  }
  if (!atoms) return ParseError(deck.particles_end.string() + ": no ITEM: ATOMS section");
  return m;
}

std::string LiggghtsRun::ToString() const {
  if (!steady_found) {
    return fmt::format("LIGGGHTS ({} rank(s), {:.1f} s): no steady draft ({})", ranks, wall_seconds,
                       steady_reason);
  }
  return fmt::format(
      "LIGGGHTS ({} rank(s), {:.1f} s): steady draft {:.2f} N (sd {:.2f}), vertical {:.2f} N, "
      "window {:.3f}-{:.3f} s; {}",
      ranks, wall_seconds, draft_N, draft_sd_N, vertical_N, steady_start_s, steady_end_s,
      rupture.found ? fmt::format("rupture {:.0f} mm2, width {:.1f} mm, height {:.1f} mm",
                                  rupture.rupture_mm2, rupture.width_mm, rupture.height_mm)
                    : "no rupture (" + rupture.reason + ")");
}

Result<LiggghtsRun> RunLiggghtsDeck(const LiggghtsDeck& deck, const BinSettings& s,
                                    const LiggghtsRunOptions& o) {
  if (o.ranks < 1) return InvalidArgumentError(fmt::format("ranks must be >= 1 ({})", o.ranks));
  std::error_code ec;
  // Stale files must not pass for this run's.
  fs::remove(deck.forces, ec);
  fs::remove(deck.particles_end, ec);
  const std::string command = fmt::format(
      "cd {} && exec {} --allow-run-as-root -np {} {} -in in.soil_bin -echo none -log "
      "log.liggghts",
      ShellQuote(fs::absolute(deck.directory).string()), ShellQuote(o.mpirun), o.ranks,
      ShellQuote(o.liggghts));
  const auto t0 = std::chrono::steady_clock::now();
  // The screen output goes to a file, not to "-screen none": LIGGGHTS 3.8 writes to the screen
  // while reading an STL mesh without checking that it has one (a segmentation fault).
  ProcessOptions po;
  po.output_file = deck.directory / "screen.liggghts";
  SOILBIN_ASSIGN_OR_RETURN(const ProcessResult r, RunProcess({"sh", "-c", command}, po));
  LiggghtsRun run;
  run.ranks = o.ranks;
  run.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!r.ok()) {
    std::string tail;
    if (auto log = ReadFileToString(deck.directory / "screen.liggghts"); log.ok()) {
      const auto lines = Split(*log, '\n');
      for (std::size_t i = lines.size() > 6 ? lines.size() - 6 : 0; i < lines.size(); ++i) {
        if (!Trim(lines[i]).empty()) tail += "\n  " + std::string(lines[i]);
      }
    }
    return FailedPreconditionError(
        fmt::format("{}: LIGGGHTS failed ({}){}", deck.input.string(), r.Describe(), tail));
  }
  SOILBIN_ASSIGN_OR_RETURN(const ForceTrace f, ReadLiggghtsForces(deck));
  SOILBIN_ASSIGN_OR_RETURN(const SteadyForces st, SummarizeSteadyForces(f, s.steady));
  run.steady_found = st.found;
  run.steady_reason = st.reason;
  if (st.found) {
    run.draft_N = st.draft_N;
    run.draft_sd_N = st.draft_sd_N;
    run.vertical_N = st.vertical_N;
    run.lateral_N = st.lateral_N;
    run.steady_start_s = st.start_s;
    run.steady_end_s = st.end_s;
  }
  SOILBIN_ASSIGN_OR_RETURN(const ParticleMotion motion, ReadLiggghtsMotion(deck));
  run.rupture = AnalyzeBinRupture(s, motion);
  {
    std::string csv = "y_mm,z_mm\n";
    for (const auto& q : run.rupture.profile) {
      csv += fmt::format("{},{}\n", FormatDoubleRoundTrip(q.x_mm), FormatDoubleRoundTrip(q.z_mm));
    }
    SOILBIN_RETURN_IF_ERROR(WriteFileAtomically(deck.directory / "profile.csv", csv));
  }
  const BinRupture& rup = run.rupture;
  auto finite = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  nlohmann::json section_areas = nlohmann::json::array();
  for (double a : rup.section_area_mm2) section_areas.push_back(finite(a));
  const nlohmann::json j = {{"ranks", run.ranks},
                            {"wall_seconds", run.wall_seconds},
                            {"steady_found", run.steady_found},
                            {"steady_reason", run.steady_reason},
                            {"draft_N", run.draft_N},
                            {"draft_sd_N", run.draft_sd_N},
                            {"vertical_N", run.vertical_N},
                            {"lateral_N", run.lateral_N},
                            {"steady_start_s", run.steady_start_s},
                            {"steady_end_s", run.steady_end_s},
                            {"rupture_found", rup.found},
                            {"rupture_reason", rup.reason},
                            {"rupture_mm2", rup.rupture_mm2},
                            {"width_mm", rup.width_mm},
                            {"height_mm", rup.height_mm},
                            {"section_x_m", rup.section_x_m},
                            {"section_rupture_mm2", section_areas},
                            {"rupture_section_sd_mm2", finite(rup.section_sd_mm2)},
                            {"section_particles", rup.section_particles},
                            {"loosened_particles", rup.loosened_particles},
                            {"warnings", rup.warnings}};
  SOILBIN_RETURN_IF_ERROR(
      WriteFileAtomically(deck.directory / "liggghts_summary.json", j.dump(2) + "\n"));
  return run;
}

sweep::UnitFunction MakeLiggghtsUnitFunction(const BinSettings& s, const BedSummary& bed,
                                             const std::vector<Variant>& variants,
                                             const LiggghtsRunOptions& options) {
  return [s, bed, variants, options](const sweep::Unit& u,
                                     const fs::path& dir) -> Result<sweep::UnitResult> {
    const double vi = sweep::Get(u.values, "variant_index");
    const std::size_t k = std::isnan(vi) ? 0 : static_cast<std::size_t>(vi);
    if (k >= variants.size()) {
      return InvalidArgumentError(fmt::format("unit {}: variant index {} out of range", u.id, vi));
    }
    const Condition c{sweep::Get(u.values, "speed_mm_s"), sweep::Get(u.values, "depth_mm")};
    SOILBIN_ASSIGN_OR_RETURN(const LiggghtsDeck deck,
                             WriteLiggghtsDeck(s, bed, c, variants[k], dir));
    SOILBIN_ASSIGN_OR_RETURN(const LiggghtsRun run, RunLiggghtsDeck(deck, s, options));
    for (const auto& w : run.rupture.warnings) LogWarning("unit {}: {}", u.id, w);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const BinRupture& r = run.rupture;
    sweep::UnitResult out;
    out.values = u.values;
    // BinRunSummary::Outputs' columns, in its order.
    out.outputs = {{"draft_N", run.steady_found ? run.draft_N : nan},
                   {"vertical_N", run.steady_found ? run.vertical_N : nan},
                   {"lateral_N", run.steady_found ? run.lateral_N : nan},
                   {"rupture_mm2", r.found ? r.rupture_mm2 : nan},
                   {"width_mm", r.found ? r.width_mm : nan},
                   {"height_mm", r.found ? r.height_mm : nan},
                   {"draft_window_sd_N", run.steady_found ? run.draft_sd_N : nan},
                   {"steady_found", run.steady_found ? 1.0 : 0.0},
                   {"rupture_found", r.found ? 1.0 : 0.0},
                   {"domain_warnings", static_cast<double>(r.warnings.size())},
                   {"particles", static_cast<double>(deck.particles)},
                   {"engine_ranks", static_cast<double>(run.ranks)},
                   {"wall_seconds", run.wall_seconds}};
    out.wall_seconds = run.wall_seconds;
    return out;
  };
}

const char* ToString(Engine e) {
  switch (e) {
    case Engine::kSoilbin:
      return "soilbin";
    case Engine::kLiggghts:
      return "liggghts";
  }
  return "?";
}

Result<Engine> EngineFromString(const std::string& s) {
  for (Engine e : {Engine::kSoilbin, Engine::kLiggghts}) {
    if (s == ToString(e)) return e;
  }
  return InvalidArgumentError("--engine: expected soilbin or liggghts, found '" + s + "'");
}

std::string LiggghtsFingerprint(const std::string& bundled_fingerprint,
                                const LiggghtsRunOptions& options) {
  return bundled_fingerprint + fmt::format(" engine=liggghts ranks={}", options.ranks);
}

}  // namespace soilbin::soil_bin
