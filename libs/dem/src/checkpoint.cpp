// Binary checkpoints: the full dynamic state, so a run continues bit-identically.
//
// Layout (little-endian, as written by this machine): magic "SOILBIN-DEM-CKPT" (16 bytes),
// uint32 version, uint64 scenario hash, then named blocks: uint32 name length, name, uint64 byte
// count, bytes. Unknown blocks are an error (the version says what a file holds).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>

#include "simulation_impl.h"
#include "soilbin/core/file_util.h"
#include "soilbin/dem/scenario.h"

namespace soilbin::dem {
namespace {

using internal::kMaxActiveEffects;
using internal::kMaxWallContacts;

constexpr char kMagic[17] = "SOILBIN-DEM-CKPT";
constexpr std::uint32_t kVersion = 4;  // 4: reverse lists of cross-chunk pairs only.
// The oldest version whose particles ReadCheckpointParticles reads (the particle blocks are
// unchanged since).
constexpr std::uint32_t kOldestParticleVersion = 3;

class Writer {
 public:
  template <typename T>
  void Pod(const T& v) {
    out_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <typename T>
  void Block(const std::string& name, const std::vector<T>& v) {
    Pod(static_cast<std::uint32_t>(name.size()));
    out_ += name;
    Pod(static_cast<std::uint64_t>(v.size() * sizeof(T)));
    if (!v.empty()) out_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  std::string& str() { return out_; }

 private:
  std::string out_;
};

struct Reader {
  std::string_view s;
  std::size_t pos = 0;
  template <typename T>
  bool Pod(T* v) {
    if (pos + sizeof(T) > s.size()) return false;
    std::memcpy(v, s.data() + pos, sizeof(T));
    pos += sizeof(T);
    return true;
  }
};

// The state's per-particle and per-contact arrays, in file order: one list that both
// SaveCheckpoint and LoadCheckpoint visit (P and M are const for saving). The scalars, the
// meshes' build displacements and the counters are written around it. A new field of the
// dynamic state goes here, and kVersion goes up.
template <typename P, typename M, typename Visit>
void ForEachStateBlock(P& p, M& m, Visit&& visit) {
  visit("id", p.id);
  visit("material", p.material);
  visit("radius", p.radius);
  visit("inv_mass", p.inv_mass);
  visit("inv_inertia", p.inv_inertia);
  visit("x", p.x);
  visit("y", p.y);
  visit("z", p.z);
  visit("vx", p.vx);
  visit("vy", p.vy);
  visit("vz", p.vz);
  visit("wx", p.wx);
  visit("wy", p.wy);
  visit("wz", p.wz);
  visit("fx", p.fx);
  visit("fy", p.fy);
  visit("fz", p.fz);
  visit("tx", p.tx);
  visit("ty", p.ty);
  visit("tz", p.tz);
  visit("x0", p.x0);
  visit("y0", p.y0);
  visit("z0", p.z0);
  visit("xr", m.neighbors.xr);
  visit("yr", m.neighbors.yr);
  visit("zr", m.neighbors.zr);
  visit("acc_damp", m.ledger.acc_damp);
  visit("acc_fric", m.ledger.acc_fric);
  visit("acc_wgeom", m.ledger.acc_wgeom);
  visit("acc_eff", m.ledger.acc_eff);
  visit("st_norm", m.ledger.st_norm);
  visit("st_tang", m.ledger.st_tang);
  visit("st_eff", m.ledger.st_eff);
  visit("contacts", p.contacts);
  visit("nl_offset", m.neighbors.nl_offset);
  visit("nl_j", m.neighbors.nl_j);
  visit("nl_jid", m.neighbors.nl_jid);
  visit("nl_state", m.neighbors.nl_state);
  visit("nl_effect", m.neighbors.nl_eff);
  visit("nl_touch", m.neighbors.nl_touch);
  visit("rev_offset", m.neighbors.rev_offset);
  visit("rev_pos", m.neighbors.rev_pos);
  visit("nl_energy", m.neighbors.nl_energy);
  visit("tri_offset", m.walls.tri_offset);
  visit("tri_entry", m.walls.tri_entry);
  visit("wall", m.walls.wall);
  visit("wall_effect", m.walls.wall_eff);
  visit("wall_count", m.walls.wall_count);
  visit("wall_energy", m.walls.wall_energy);
}

// The checks of LoadCheckpoint on what it read, before the engine uses it: every block has the
// size the particle count and the scenario give it, and every number that indexes an array
// (neighbour lists, reverse lists, mesh candidates, geometry contacts, materials) points inside
// it and agrees with the lists it is derived from. The first violation is named by its block and
// entry ("corrupt checkpoint: block 'nl_j' entry 17: ...").
Status ValidateLoadedState(const std::string& where, const ParticleArrays& p,
                           const Simulation::Impl& m, const std::vector<Geometry>& geometries,
                           int num_materials, const std::vector<double>& scalars,
                           const std::vector<double>& mesh_disp,
                           const std::vector<std::int64_t>& stats) {
  auto bad = [&](std::string_view block, std::string_view what) {
    return ParseError(fmt::format("{}: corrupt checkpoint: block '{}': {}", where, block, what));
  };
  auto bad_entry = [&](std::string_view block, std::size_t k, std::string_view what) {
    return ParseError(
        fmt::format("{}: corrupt checkpoint: block '{}' entry {}: {}", where, block, k, what));
  };
  const std::size_t n = p.id.size();
  const std::size_t ng = geometries.size();
  const std::size_t es = static_cast<std::size_t>(std::max(0, m.reach.eff_stride));
  // Sizes: per particle, per particle slot, per list entry.
  auto size_is = [&](std::string_view block, std::size_t have, std::size_t want) -> Status {
    if (have == want) return Status::Ok();
    return bad(block, fmt::format("{} entries, expected {}", have, want));
  };
  const std::pair<const char*, const std::vector<double>*> per_particle[] = {
      {"radius", &p.radius},
      {"inv_mass", &p.inv_mass},
      {"inv_inertia", &p.inv_inertia},
      {"x", &p.x},
      {"y", &p.y},
      {"z", &p.z},
      {"vx", &p.vx},
      {"vy", &p.vy},
      {"vz", &p.vz},
      {"wx", &p.wx},
      {"wy", &p.wy},
      {"wz", &p.wz},
      {"fx", &p.fx},
      {"fy", &p.fy},
      {"fz", &p.fz},
      {"tx", &p.tx},
      {"ty", &p.ty},
      {"tz", &p.tz},
      {"x0", &p.x0},
      {"y0", &p.y0},
      {"z0", &p.z0},
      {"xr", &m.neighbors.xr},
      {"yr", &m.neighbors.yr},
      {"zr", &m.neighbors.zr},
      {"acc_damp", &m.ledger.acc_damp},
      {"acc_fric", &m.ledger.acc_fric},
      {"acc_wgeom", &m.ledger.acc_wgeom},
      {"st_norm", &m.ledger.st_norm},
      {"st_tang", &m.ledger.st_tang}};
  for (const auto& [name, v] : per_particle) SOILBIN_RETURN_IF_ERROR(size_is(name, v->size(), n));
  SOILBIN_RETURN_IF_ERROR(size_is("material", p.material.size(), n));
  SOILBIN_RETURN_IF_ERROR(size_is("contacts", p.contacts.size(), n));
  SOILBIN_RETURN_IF_ERROR(size_is("acc_eff", m.ledger.acc_eff.size(), n * kMaxActiveEffects));
  SOILBIN_RETURN_IF_ERROR(size_is("st_eff", m.ledger.st_eff.size(), n * kMaxActiveEffects));
  SOILBIN_RETURN_IF_ERROR(size_is("nl_offset", m.neighbors.nl_offset.size(), n + 1));
  SOILBIN_RETURN_IF_ERROR(size_is("rev_offset", m.neighbors.rev_offset.size(), n + 1));
  SOILBIN_RETURN_IF_ERROR(size_is("tri_offset", m.walls.tri_offset.size(), n + 1));
  SOILBIN_RETURN_IF_ERROR(size_is("wall", m.walls.wall.size(), n * kMaxWallContacts));
  SOILBIN_RETURN_IF_ERROR(size_is("wall_count", m.walls.wall_count.size(), n));
  SOILBIN_RETURN_IF_ERROR(
      size_is("wall_effect", m.walls.wall_eff.size(), m.walls.wall.size() * es));
  if (!m.walls.wall_energy.empty()) {
    SOILBIN_RETURN_IF_ERROR(
        size_is("wall_energy", m.walls.wall_energy.size(), m.walls.wall.size()));
  }
  SOILBIN_RETURN_IF_ERROR(size_is("mesh_disp_build", mesh_disp.size(), 3 * ng));
  SOILBIN_RETURN_IF_ERROR(size_is("stats", stats.size(), 4));
  // The scatter chunk the file's reverse lists were built with (SimulationOptions).
  if (!(stats[3] >= 1 && stats[3] <= std::numeric_limits<std::int32_t>::max())) {
    return bad("stats", fmt::format("scatter chunk {}, expected 1 .. 2^31 - 1", stats[3]));
  }
  const auto scatter_chunk = static_cast<std::uint32_t>(stats[3]);
  // Scalars: time step, time, step count, initial energy, last sort step (the geometry count
  // was checked by the caller). The step counts become integers, so they must fit one exactly.
  constexpr double kMaxStep = 9007199254740992.0;  // 2^53.
  if (!(std::isfinite(scalars[0]) && scalars[0] > 0)) {
    return bad("scalars", fmt::format("time step {} s, expected a finite step > 0", scalars[0]));
  }
  if (!std::isfinite(scalars[1]) || !std::isfinite(scalars[3])) {
    return bad("scalars", "non-finite time or initial energy");
  }
  if (!(scalars[2] >= 0 && scalars[2] <= kMaxStep && scalars[2] == std::floor(scalars[2])) ||
      !(scalars[4] >= -1 && scalars[4] <= scalars[2] && scalars[4] == std::floor(scalars[4]))) {
    return bad("scalars", fmt::format("step {} and last sort step {}, expected whole numbers "
                                      "0 <= step < 2^53 and -1 <= last sort <= step",
                                      scalars[2], scalars[4]));
  }
  for (std::size_t k = 0; k < mesh_disp.size(); ++k) {
    if (!std::isfinite(mesh_disp[k])) return bad_entry("mesh_disp_build", k, "not finite");
  }
  // Particles: a material of this scenario, a finite state, radius and inverse mass > 0, and a
  // unique id (the neighbour list is a half list ordered by id).
  for (std::size_t i = 0; i < n; ++i) {
    if (p.material[i] < 0 || p.material[i] >= num_materials) {
      return bad_entry(
          "material", i,
          fmt::format("material {}, this scenario's table has {}", p.material[i], num_materials));
    }
    if (!(std::isfinite(p.radius[i]) && p.radius[i] > 0)) {
      return bad_entry("radius", i, fmt::format("radius {} m, expected finite > 0", p.radius[i]));
    }
    if (!(std::isfinite(p.inv_mass[i]) && p.inv_mass[i] > 0) ||
        !(std::isfinite(p.inv_inertia[i]) && p.inv_inertia[i] > 0)) {
      return bad_entry("inv_mass", i, "inverse mass and inertia must be finite and > 0");
    }
    if (p.contacts[i] < 0) return bad_entry("contacts", i, "a negative contact count");
    for (const auto& [name, v] : per_particle) {
      if (!std::isfinite((*v)[i])) return bad_entry(name, i, "not finite");
    }
  }
  {
    std::vector<std::int64_t> ids = p.id;
    std::sort(ids.begin(), ids.end());
    if (const auto it = std::adjacent_find(ids.begin(), ids.end()); it != ids.end()) {
      return bad("id", fmt::format("particle id {} appears more than once", *it));
    }
  }
  // Neighbour half list: offsets from 0, non-decreasing, ending at the list's size; each pair
  // (i, j) has j a particle with a larger id than i, and its stored id is j's.
  if (m.neighbors.nl_offset[0] != 0)
    return bad_entry("nl_offset", 0, "the list does not start at 0");
  for (std::size_t i = 0; i < n; ++i) {
    if (m.neighbors.nl_offset[i + 1] < m.neighbors.nl_offset[i])
      return bad_entry("nl_offset", i + 1, "decreasing");
  }
  const std::size_t pairs = m.neighbors.nl_offset[n];
  SOILBIN_RETURN_IF_ERROR(size_is("nl_j", m.neighbors.nl_j.size(), pairs));
  SOILBIN_RETURN_IF_ERROR(size_is("nl_jid", m.neighbors.nl_jid.size(), pairs));
  SOILBIN_RETURN_IF_ERROR(size_is("nl_state", m.neighbors.nl_state.size(), pairs));
  SOILBIN_RETURN_IF_ERROR(size_is("nl_touch", m.neighbors.nl_touch.size(), pairs));
  SOILBIN_RETURN_IF_ERROR(size_is("rev_pos", m.neighbors.rev_pos.size(), pairs));
  SOILBIN_RETURN_IF_ERROR(size_is("nl_effect", m.neighbors.nl_eff.size(), pairs * es));
  if (!m.neighbors.nl_energy.empty()) {
    SOILBIN_RETURN_IF_ERROR(size_is("nl_energy", m.neighbors.nl_energy.size(), pairs));
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::uint32_t k = m.neighbors.nl_offset[i]; k < m.neighbors.nl_offset[i + 1]; ++k) {
      const std::uint32_t j = m.neighbors.nl_j[k];
      if (j >= n) {
        return bad_entry("nl_j", k, fmt::format("particle index {}, there are {}", j, n));
      }
      if (p.id[j] <= p.id[i] || m.neighbors.nl_jid[k] != p.id[j]) {
        return bad_entry("nl_j", k,
                         fmt::format("pair ({}, {}) with ids {} and {} (stored {}): not a pair of "
                                     "the half list ordered by id",
                                     i, j, p.id[i], p.id[j], m.neighbors.nl_jid[k]));
      }
      if (m.neighbors.nl_touch[k] > 2) return bad_entry("nl_touch", k, "expected 0, 1 or 2");
    }
  }
  // Reverse lists: derived from the half list (NeighborList::BuildReverse), so they must be exactly
  // what it gives with the file's scatter chunks: cross-chunk slots counted per j, filled in
  // list order.
  std::vector<std::uint32_t> rev_offset, rev_pos;
  internal::NeighborList::ReverseLists(n, scatter_chunk, m.neighbors.nl_offset, m.neighbors.nl_j,
                                       &rev_offset, &rev_pos);
  for (std::size_t i = 0; i <= n; ++i) {
    if (m.neighbors.rev_offset[i] != rev_offset[i]) {
      return bad_entry(
          "rev_offset", i,
          fmt::format("{}, the neighbour list gives {}", m.neighbors.rev_offset[i], rev_offset[i]));
    }
  }
  for (std::size_t k = 0; k < pairs; ++k) {
    if (m.neighbors.rev_pos[k] != rev_pos[k]) {
      return bad_entry(
          "rev_pos", k,
          fmt::format("{}, the neighbour list gives {}", m.neighbors.rev_pos[k], rev_pos[k]));
    }
  }
  // Mesh candidates: offsets as the neighbour list's; each entry a triangle of a mesh geometry.
  if (m.walls.tri_offset[0] != 0) return bad_entry("tri_offset", 0, "the list does not start at 0");
  for (std::size_t i = 0; i < n; ++i) {
    if (m.walls.tri_offset[i + 1] < m.walls.tri_offset[i])
      return bad_entry("tri_offset", i + 1, "decreasing");
  }
  SOILBIN_RETURN_IF_ERROR(size_is("tri_entry", m.walls.tri_entry.size(), m.walls.tri_offset[n]));
  for (std::size_t k = 0; k < m.walls.tri_entry.size(); ++k) {
    const std::uint64_t g = m.walls.tri_entry[k] >> 32;
    const std::uint64_t tri = m.walls.tri_entry[k] & 0xffffffffu;
    if (g >= ng || geometries[g].kind != Geometry::Kind::kMesh || !geometries[g].mesh ||
        tri >= static_cast<std::uint64_t>(geometries[g].mesh->num_triangles())) {
      return bad_entry("tri_entry", k,
                       fmt::format("geometry {} triangle {}: not a triangle of a mesh of this "
                                   "scenario",
                                   g, tri));
    }
  }
  // Geometry contacts: at most kMaxWallContacts per particle, each on a geometry of this
  // scenario (the key's top bits).
  for (std::size_t i = 0; i < n; ++i) {
    if (m.walls.wall_count[i] > kMaxWallContacts) {
      return bad_entry(
          "wall_count", i,
          fmt::format("{} contacts, at most {}", m.walls.wall_count[i], kMaxWallContacts));
    }
    for (int q = 0; q < m.walls.wall_count[i]; ++q) {
      const std::size_t slot = i * kMaxWallContacts + static_cast<std::size_t>(q);
      if ((m.walls.wall[slot].key >> 40) >= ng) {
        return bad_entry("wall", slot,
                         fmt::format("a contact with geometry {}, the scenario has {}",
                                     m.walls.wall[slot].key >> 40, ng));
      }
    }
  }
  return Status::Ok();
}
}  // namespace

Status Simulation::SaveCheckpoint(const std::filesystem::path& path,
                                  std::uint64_t scenario_hash) const {
  if (!initialized_) return FailedPreconditionError("checkpoint before Initialize()");
  const Impl& m = *impl_;
  Writer w;
  w.str().append(kMagic, 16);
  w.Pod(kVersion);
  w.Pod(scenario_hash);
  const std::vector<double> scalars = {dt_,
                                       time_,
                                       static_cast<double>(step_),
                                       initial_energy_,
                                       static_cast<double>(m.neighbors.last_sort_step),
                                       static_cast<double>(geometries_.size())};
  w.Block("scalars", scalars);
  ForEachStateBlock(p_, m, [&w](const char* name, const auto& v) { w.Block(name, v); });
  std::vector<double> mesh_disp;
  for (const auto& d : m.walls.mesh_disp_build)
    mesh_disp.insert(mesh_disp.end(), {d.x(), d.y(), d.z()});
  w.Block("mesh_disp_build", mesh_disp);
  std::vector<std::int64_t> st = {stats_.steps, stats_.neighbor_rebuilds, stats_.resorts,
                                  static_cast<std::int64_t>(m.neighbors.scatter_chunk())};
  w.Block("stats", st);
  // The active zone's frozen flags (all zero without it; the wake marks are clear between steps).
  w.Block("frozen", m.zone.frozen);
  return WriteFileAtomically(path, w.str());
}

Status Simulation::LoadCheckpoint(const std::filesystem::path& path, std::uint64_t expected_hash,
                                  std::uint64_t* stored_hash) {
  if (!initialized_) return FailedPreconditionError("LoadCheckpoint() before Initialize()");
  SOILBIN_ASSIGN_OR_RETURN(const std::string data, ReadFileToString(path));
  const std::string where = path.string();
  Reader r{data};
  if (data.size() < 16 || std::memcmp(data.data(), kMagic, 16) != 0) {
    return ParseError(where + ": not a soilbin DEM checkpoint");
  }
  if (data.size() < 28) {
    return ParseError(fmt::format("{}: truncated checkpoint: {} bytes, its header alone needs 28",
                                  where, data.size()));
  }
  r.pos = 16;
  std::uint32_t version = 0;
  std::uint64_t hash = 0;
  r.Pod(&version);
  r.Pod(&hash);
  if (version != kVersion) {
    return ParseError(
        fmt::format("{}: checkpoint version {}, this build reads {}", where, version, kVersion));
  }
  if (stored_hash) *stored_hash = hash;
  if (expected_hash != 0 && hash != expected_hash) {
    return FailedPreconditionError(fmt::format(
        "{}: checkpoint was written for scenario hash {:016x}, this scenario is {:016x}", where,
        hash, expected_hash));
  }
  std::map<std::string, std::string_view> blocks;
  while (r.pos < data.size()) {
    std::uint32_t len = 0;
    std::uint64_t bytes = 0;
    // Sizes compared against what is left, so a corrupt 64-bit count cannot wrap the sum.
    if (!r.Pod(&len) || len > data.size() - r.pos) return ParseError(where + ": truncated block");
    std::string name(data.data() + r.pos, len);
    r.pos += len;
    if (!r.Pod(&bytes) || bytes > data.size() - r.pos) {
      return ParseError(where + ": truncated block '" + name + "'");
    }
    blocks[name] = std::string_view(data.data() + r.pos, bytes);
    r.pos += bytes;
  }
  Status status;
  auto get = [&](const std::string& name, auto* v) {
    using T = typename std::remove_reference_t<decltype(*v)>::value_type;
    const auto it = blocks.find(name);
    if (it == blocks.end() || it->second.size() % sizeof(T) != 0) {
      if (status.ok()) status = ParseError(where + ": missing or malformed block '" + name + "'");
      return;
    }
    v->resize(it->second.size() / sizeof(T));
    if (!v->empty()) std::memcpy(v->data(), it->second.data(), it->second.size());
  };
  std::vector<double> scalars;
  get("scalars", &scalars);
  if (!status.ok()) return status;
  if (scalars.size() != 6 || scalars[5] != static_cast<double>(geometries_.size())) {
    return FailedPreconditionError(where + ": checkpoint has a different number of geometries");
  }
  Impl& m = *impl_;
  ForEachStateBlock(p_, m, [&get](const char* name, auto& v) { get(name, &v); });
  std::vector<double> mesh_disp;
  get("mesh_disp_build", &mesh_disp);
  std::vector<std::int64_t> st;
  get("stats", &st);
  if (!status.ok()) return status;
  // Everything read is checked before any of it is used: the scenario hash says which scenario
  // wrote the file, not that its bytes are intact (a bit flip on disk, a copy cut short and
  // padded), and the engine indexes its arrays by these numbers without checking them again.
  SOILBIN_RETURN_IF_ERROR(ValidateLoadedState(where, p_, m, geometries_, materials_.num_materials(),
                                              scalars, mesh_disp, st));
  const std::size_t n = p_.id.size();
  dt_ = scalars[0];
  time_ = scalars[1];
  step_ = static_cast<std::int64_t>(scalars[2]);
  initial_energy_ = scalars[3];
  m.neighbors.last_sort_step = static_cast<std::int64_t>(scalars[4]);
  for (std::size_t g = 0; g < geometries_.size(); ++g) {
    m.walls.mesh_disp_build[g] =
        Eigen::Vector3d(mesh_disp[3 * g], mesh_disp[3 * g + 1], mesh_disp[3 * g + 2]);
  }
  // A checkpoint written without energy tracking restarts the contacts' energy histories.
  if (!options_.track_energy) {
    m.neighbors.nl_energy.clear();
    m.walls.wall_energy.clear();
  } else {
    if (m.neighbors.nl_energy.size() != m.neighbors.nl_j.size()) {
      m.neighbors.nl_energy.assign(m.neighbors.nl_j.size(), internal::ContactEnergyState{});
    }
    if (m.walls.wall_energy.size() != m.walls.wall.size()) {
      m.walls.wall_energy.assign(m.walls.wall.size(), internal::ContactEnergyState{});
    }
  }
  m.walls.near_geom.assign(n, 1);  // Until the next build every particle checks its geometry.
  m.pairs.PackAll(p_, m.neighbors, options_.precision, 1);
  // The reverse lists for this run's scatter chunks (the ones read, if the file's chunks are the
  // same), the reverse buffers and local sums cleared. A run with other chunks continues the
  // same state with its sums in another order (the last bits differ).
  m.neighbors.BuildReverse(n, static_cast<std::uint32_t>(options_.scatter_chunk));
  m.reach.r_max = 0;
  for (double rr : p_.radius) m.reach.r_max = std::max(m.reach.r_max, rr);
  stats_.steps = st[0];
  stats_.neighbor_rebuilds = st[1];
  stats_.resorts = st[2];
  stats_.neighbor_pairs = m.neighbors.nl_j.size();
  // The active zone's frozen flags: optional (a file without the block has none frozen).
  m.zone.frozen.assign(n, 0);
  m.zone.wake.assign(n, 0);
  if (const auto it = blocks.find("frozen"); it != blocks.end()) {
    if (it->second.size() != n) return ParseError(where + ": inconsistent block sizes (frozen)");
    for (std::size_t i = 0; i < n; ++i) m.zone.frozen[i] = it->second[i] != 0 ? 1 : 0;
  }
  m.zone.num_frozen =
      static_cast<std::size_t>(std::count(m.zone.frozen.begin(), m.zone.frozen.end(), 1));
  stats_.frozen_particles = m.zone.num_frozen;
  // Cells are rebuilt at the next neighbour build; the cell assignment is needed only there.
  return Status::Ok();
}

Result<std::vector<ParticleSpec>> ReadCheckpointParticles(const std::filesystem::path& path) {
  SOILBIN_ASSIGN_OR_RETURN(const std::string data, ReadFileToString(path));
  const std::string where = path.string();
  if (data.size() < 16 || std::memcmp(data.data(), kMagic, 16) != 0) {
    return ParseError(where + ": not a soilbin DEM checkpoint");
  }
  if (data.size() < 28) {
    return ParseError(fmt::format("{}: truncated checkpoint: {} bytes, its header alone needs 28",
                                  where, data.size()));
  }
  std::map<std::string, std::string_view> blocks;
  Reader r{data};
  r.pos = 16;
  std::uint32_t version = 0;
  r.Pod(&version);
  // Only the particles are read, and their blocks are the same in version 3 (before the reverse
  // lists held the cross-chunk pairs only), so a bed prepared by the build before still seeds a
  // run; a restart (LoadCheckpoint) needs this build's version.
  if (version < kOldestParticleVersion || version > kVersion) {
    return ParseError(
        fmt::format("{}: checkpoint version {}, this build reads {} (particles also {})", where,
                    version, kVersion, kOldestParticleVersion));
  }
  r.pos = 28;
  while (r.pos < data.size()) {
    std::uint32_t len = 0;
    std::uint64_t bytes = 0;
    if (!r.Pod(&len) || len > data.size() - r.pos) return ParseError(where + ": truncated block");
    std::string name(data.data() + r.pos, len);
    r.pos += len;
    if (!r.Pod(&bytes) || bytes > data.size() - r.pos)
      return ParseError(where + ": truncated block '" + name + "'");
    blocks[name] = std::string_view(data.data() + r.pos, bytes);
    r.pos += bytes;
  }
  auto doubles = [&](const char* name) -> std::vector<double> {
    std::vector<double> v;
    const auto it = blocks.find(name);
    if (it == blocks.end()) return v;
    v.resize(it->second.size() / sizeof(double));
    if (!v.empty()) std::memcpy(v.data(), it->second.data(), v.size() * sizeof(double));
    return v;
  };
  const auto radius = doubles("radius"), x = doubles("x"), y = doubles("y"), z = doubles("z"),
             vx = doubles("vx"), vy = doubles("vy"), vz = doubles("vz"), wx = doubles("wx"),
             wy = doubles("wy"), wz = doubles("wz");
  std::vector<int> material;
  std::vector<std::int64_t> id;
  if (const auto it = blocks.find("material"); it != blocks.end()) {
    material.resize(it->second.size() / sizeof(int));
    // A block shorter than one value leaves the vector empty, whose data() may be null.
    if (!material.empty())
      std::memcpy(material.data(), it->second.data(), material.size() * sizeof(int));
  }
  if (const auto it = blocks.find("id"); it != blocks.end()) {
    id.resize(it->second.size() / sizeof(std::int64_t));
    if (!id.empty()) std::memcpy(id.data(), it->second.data(), id.size() * sizeof(std::int64_t));
  }
  const std::size_t n = radius.size();
  for (const auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz}) {
    if (v->size() != n) return ParseError(where + ": inconsistent particle blocks");
  }
  if (material.size() != n || id.size() != n) return ParseError(where + ": missing particle ids");
  for (std::size_t i = 0; i < n; ++i) {
    const double values[] = {x[i], y[i], z[i], vx[i], vy[i], vz[i], wx[i], wy[i], wz[i]};
    if (!(std::isfinite(radius[i]) && radius[i] > 0) || material[i] < 0 ||
        !std::all_of(std::begin(values), std::end(values),
                     [](double v) { return std::isfinite(v); }))
      return ParseError(fmt::format(
          "{}: particle {} (id {}): expected a finite radius > 0, finite state and a material "
          "index >= 0, found radius {}, material {}",
          where, i, id[i], radius[i], material[i]));
  }
  // In id order, so the imported bed does not depend on the memory order it was saved in.
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return id[a] < id[b]; });
  std::vector<ParticleSpec> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = order[k];
    out[k].radius = radius[i];
    out[k].material = material[i];
    out[k].position = Eigen::Vector3d(x[i], y[i], z[i]);
    out[k].velocity = Eigen::Vector3d(vx[i], vy[i], vz[i]);
    out[k].angular_velocity = Eigen::Vector3d(wx[i], wy[i], wz[i]);
  }
  return out;
}

}  // namespace soilbin::dem
