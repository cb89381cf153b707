// The wall and mesh contacts: candidates, contact detection by the face > edge > vertex rules,
// forces with history, geometry loads (wall_contacts.h).
#include "wall_contacts.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace soilbin::dem::internal {
namespace {

inline std::uint64_t WallKey(int geometry, MeshFeature f, int index) {
  return (static_cast<std::uint64_t>(geometry) << 40) |
         (static_cast<std::uint64_t>(static_cast<int>(f)) << 32) |
         static_cast<std::uint64_t>(index);
}

}  // namespace

void WallContacts::Setup(std::size_t n, const std::vector<Geometry>& geometries, int eff_stride,
                         bool track_energy) {
  eff_stride_ = eff_stride;
  plane_ids_.clear();
  mesh_ids_.clear();
  for (std::size_t g = 0; g < geometries.size(); ++g) {
    (geometries[g].kind == Geometry::Kind::kPlane ? plane_ids_ : mesh_ids_)
        .push_back(static_cast<int>(g));
  }
  wall.assign(n * kMaxWallContacts, WallSlot{});
  wall_eff.assign(n * kMaxWallContacts * eff_stride, 0.0);
  wall_count.assign(n, 0);
  wall_energy.assign(track_energy ? n * kMaxWallContacts : 0, ContactEnergyState{});
  mesh_disp_build.assign(geometries.size(), Eigen::Vector3d::Zero());
}

void WallContacts::Permute(const std::vector<std::uint32_t>& order) {
  ApplyOrder(wall, order, kMaxWallContacts);
  if (eff_stride_ > 0) ApplyOrder(wall_eff, order, kMaxWallContacts * eff_stride_);
  ApplyOrder(wall_count, order, 1);
  if (!wall_energy.empty()) ApplyOrder(wall_energy, order, kMaxWallContacts);
}

void WallContacts::BuildCandidates(const ParticleArrays& p, const std::vector<Geometry>& geometries,
                                   double time, const ContactReach& reach, int threads) {
  const std::size_t n = p.size();
  const double skin = reach.skin, range_pad = reach.range_pad;
  // Mesh triangle candidates within r + skin of each particle.
  tri_offset.assign(n + 1, 0);
  tri_entry.clear();
  for (std::size_t g = 0; g < geometries.size(); ++g) {
    mesh_disp_build[g] = geometries[g].motion.Displacement(time);
  }
  if (!mesh_ids_.empty()) {
    std::vector<std::vector<std::uint64_t>> per(n);
#pragma omp parallel for schedule(static) num_threads(threads)
    for (std::size_t i = 0; i < n; ++i) {
      for (int g : mesh_ids_) {
        const TriangleMesh& mesh = *geometries[g].mesh;
        const Eigen::Vector3d x = Eigen::Vector3d(p.x[i], p.y[i], p.z[i]) - mesh_disp_build[g];
        const double reach_i = p.radius[i] + skin + range_pad;
        if ((x.array() < mesh.min_corner().array() - reach_i).any() ||
            (x.array() > mesh.max_corner().array() + reach_i).any()) {
          continue;
        }
        for (int t = 0; t < mesh.num_triangles(); ++t) {
          const auto& v = mesh.triangle_vertices(t);
          MeshFeature f;
          int idx;
          const Eigen::Vector3d c = ClosestPointOnTriangle(x, mesh.vertex(v[0]), mesh.vertex(v[1]),
                                                           mesh.vertex(v[2]), &f, &idx);
          if ((x - c).squaredNorm() < reach_i * reach_i) {
            per[i].push_back((static_cast<std::uint64_t>(g) << 32) | static_cast<std::uint32_t>(t));
          }
        }
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      tri_offset[i + 1] = tri_offset[i] + static_cast<std::uint32_t>(per[i].size());
      tri_entry.insert(tri_entry.end(), per[i].begin(), per[i].end());
    }
  }
  // Particles that may touch geometry before the next build: a mesh candidate, or a plane
  // within r + skin (until the next build no particle moves more than skin / 2, and particle plus
  // geometry displacement stays below skin). The others skip the geometry contacts.
  near_geom.assign(n, 0);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t i = 0; i < n; ++i) {
    bool near = tri_offset[i + 1] > tri_offset[i];
    const Eigen::Vector3d x(p.x[i], p.y[i], p.z[i]);
    for (int g : plane_ids_) {
      const Geometry& geo = geometries[g];
      near |= (x - geo.point - mesh_disp_build[g]).dot(geo.normal) < p.radius[i] + skin;
    }
    near_geom[i] = near ? 1 : 0;
  }
}

void WallContacts::BeginStep(const std::vector<Geometry>& geometries, double t, double dt,
                             std::size_t n) {
  // Geometry state: the position at this time, and the velocity at the half step before it, the
  // time of the particles' velocities here (velocity Verlet), so that the relative velocity at a
  // contact, and the trapezoidal work of a force over the step, use one time for both sides.
  const std::size_t ng = geometries.size();
  disp_.resize(ng);
  vel_.resize(ng);
  const double t_half = std::max(0.0, t - 0.5 * dt);
  for (std::size_t g = 0; g < ng; ++g) {
    disp_[g] = geometries[g].motion.Displacement(t);
    vel_[g] = geometries[g].motion.Velocity(t_half);
  }
  const std::size_t nchunks = (n + kChunk - 1) / kChunk;
  chunk_loads_.assign(nchunks * ng * 8, 0.0);
}

void WallContacts::ReduceLoads(std::size_t nchunks, std::vector<GeometryLoad>* loads) const {
  const std::size_t ng = loads->size();
  for (std::size_t ch = 0; ch < nchunks; ++ch) {
    for (std::size_t g = 0; g < ng; ++g) {
      const double* l = &chunk_loads_[(ch * ng + g) * 8];
      GeometryLoad& L = (*loads)[g];
      L.force += Eigen::Vector3d(l[0], l[1], l[2]);
      L.torque += Eigen::Vector3d(l[3], l[4], l[5]);
      L.contacts += static_cast<int>(l[6]);
    }
  }
}

std::size_t WallContacts::Bytes() const {
  return wall.capacity() * sizeof(WallSlot) + wall_eff.capacity() * 8 + wall_count.capacity() +
         wall_energy.capacity() * sizeof(ContactEnergyState) + near_geom.capacity() +
         tri_offset.capacity() * 4 + tri_entry.capacity() * 8;
}

template <bool kEnergy>
void WallContacts::Contacts(ParticleArrays& p, std::size_t i,
                            const std::vector<Geometry>& geometries, const MaterialTable& mt,
                            double dt, double range_pad, EnergyLedger* ledger, double* loads) {
  const std::vector<Eigen::Vector3d>& disp = disp_;
  const std::vector<Eigen::Vector3d>& vel = vel_;
  (void)ledger;
  struct Candidate {
    int g, tri;
    MeshFeature f;
    int id;  // Face: triangle; edge: edge id; vertex: vertex id.
    Eigen::Vector3d c;
    double d2;
  };
  Candidate cand[kMaxMeshCandidates];
  struct Accepted {
    int g;
    std::uint64_t key;
    Eigen::Vector3d c;
  };
  Accepted acc[kMaxWallContacts];
  WallSlot new_slots[kMaxWallContacts];
  double new_eff[kMaxWallContacts * kMaxEffectState];
  const int es = eff_stride_;
  internal::ContactEnergyState new_energy[kMaxWallContacts];
  {
    {
      const Eigen::Vector3d x(p.x[i], p.y[i], p.z[i]);
      const double r = p.radius[i];
      int na = 0;
      for (int g : plane_ids_) {
        const Geometry& geo = geometries[g];
        const double dist = (x - geo.point - disp[g]).dot(geo.normal);
        if (dist < r + range_pad && na < kMaxWallContacts) {
          acc[na++] = {g, WallKey(g, MeshFeature::kFace, 0), x - dist * geo.normal};
        }
      }
      // Mesh candidates, then the face > edge > vertex acceptance rules (geometry.h).
      int nc = 0;
      for (std::uint32_t k = tri_offset[i]; k < tri_offset[i + 1]; ++k) {
        const int g = static_cast<int>(tri_entry[k] >> 32);
        const int tri = static_cast<int>(tri_entry[k] & 0xffffffffu);
        const TriangleMesh& mesh = *geometries[g].mesh;
        const Eigen::Vector3d xl = x - disp[g];
        const auto& v = mesh.triangle_vertices(tri);
        MeshFeature f;
        int idx;
        const Eigen::Vector3d c = ClosestPointOnTriangle(xl, mesh.vertex(v[0]), mesh.vertex(v[1]),
                                                         mesh.vertex(v[2]), &f, &idx);
        const double d2 = (xl - c).squaredNorm();
        if (d2 >= (r + range_pad) * (r + range_pad) || nc >= kMaxMeshCandidates) continue;
        int id = tri;
        if (f == MeshFeature::kEdge) id = mesh.triangle_edges(tri)[idx];
        if (f == MeshFeature::kVertex) id = v[idx];
        cand[nc++] = {g, tri, f, id, c + disp[g], d2};
      }
      for (int pass = 0; pass < 3 && nc > 0; ++pass) {
        const MeshFeature want = static_cast<MeshFeature>(pass);
        for (int a = 0; a < nc; ++a) {
          const Candidate& cd = cand[a];
          if (cd.f != want) continue;
          const TriangleMesh& mesh = *geometries[cd.g].mesh;
          bool ok = true;
          const std::uint64_t key = WallKey(cd.g, cd.f, cd.id);
          for (int q = 0; q < na && ok; ++q) ok = acc[q].key != key;
          // A flat (inactive) edge or vertex is contacted only when the sphere's centre projects
          // onto it exactly (the sphere sits on the seam): then both faces report the same point
          // and the key de-duplicates it; anything else near a flat feature belongs to a face.
          const bool on_normal = [&] {
            const Eigen::Vector3d d = x - cd.c;
            const double dn = std::fabs(d.dot(mesh.normal(cd.tri)));
            return dn * dn >= (1.0 - 1e-12) * d.squaredNorm();
          }();
          if (ok && cd.f == MeshFeature::kEdge) {
            ok = mesh.edge_active(cd.id) || on_normal;
            const auto ev = mesh.edge_vertices(cd.id);
            for (int b = 0; b < nc && ok; ++b) {
              if (cand[b].g != cd.g || cand[b].f != MeshFeature::kFace) continue;
              const auto& tv = mesh.triangle_vertices(cand[b].tri);
              const bool has0 = tv[0] == ev[0] || tv[1] == ev[0] || tv[2] == ev[0];
              const bool has1 = tv[0] == ev[1] || tv[1] == ev[1] || tv[2] == ev[1];
              if (has0 && has1) ok = false;
            }
          }
          if (ok && cd.f == MeshFeature::kVertex) {
            ok = mesh.vertex_active(cd.id) || on_normal;
            for (int b = 0; b < nc && ok; ++b) {
              if (cand[b].g != cd.g) continue;
              if (cand[b].f == MeshFeature::kFace) {
                const auto& tv = mesh.triangle_vertices(cand[b].tri);
                if (tv[0] == cd.id || tv[1] == cd.id || tv[2] == cd.id) ok = false;
              } else if (cand[b].f == MeshFeature::kEdge) {
                const auto ev = mesh.edge_vertices(cand[b].id);
                // Only edges that were accepted exclude the vertex.
                bool accepted = false;
                const std::uint64_t ek = WallKey(cand[b].g, MeshFeature::kEdge, cand[b].id);
                for (int q = 0; q < na; ++q) accepted |= acc[q].key == ek;
                if (accepted && (ev[0] == cd.id || ev[1] == cd.id)) ok = false;
              }
            }
          }
          if (ok && na < kMaxWallContacts) acc[na++] = {cd.g, key, cd.c};
        }
      }
      // Forces, with the history looked up by key among last step's contacts.
      const int old_n = wall_count[i];
      if (na == 0 && old_n == 0) return;  // Most particles touch no geometry.
      WallSlot* old = &wall[i * kMaxWallContacts];
      double* old_eff = es > 0 ? &wall_eff[i * kMaxWallContacts * es] : nullptr;
      internal::ContactEnergyState* old_e = kEnergy ? &wall_energy[i * kMaxWallContacts] : nullptr;
      bool matched[kMaxWallContacts] = {false, false, false, false, false, false, false, false};
      Eigen::Vector3d f_sum = Eigen::Vector3d::Zero(), t_sum = Eigen::Vector3d::Zero();
      int nn = 0, touching = 0;
      EnergyLedger::Tally tally;
      const double m = 1.0 / p.inv_mass[i];
      for (int a = 0; a < na; ++a) {
        const Geometry& geo = geometries[acc[a].g];
        WallSlot& ns = new_slots[nn];
        internal::ContactEnergyState* ne = kEnergy ? &new_energy[nn] : nullptr;
        double* neff = es > 0 ? &new_eff[nn * es] : nullptr;
        ns.key = acc[a].key;
        ns.state.Clear();
        if constexpr (kEnergy) ne->Clear();
        int from = -1;
        for (int q = 0; q < old_n; ++q) {
          if (old[q].key == ns.key) {
            ns.state = old[q].state;
            if constexpr (kEnergy) *ne = old_e[q];
            from = q;
            break;
          }
        }
        // The effect state: last step's for a matched contact, else zeros. An element loop with
        // a select, not fill_n/copy_n: for these 3-6 doubles those were calls to memset and
        // memmove, 3-4 % of a bed's time with EPSD.
        const double* const src = from >= 0 ? old_eff + from * es : nullptr;
        for (int e = 0; e < es; ++e) neff[e] = src != nullptr ? src[e] : 0.0;
        ContactInput in;
        in.d = x - acc[a].c;
        in.dist = std::max(in.d.norm(), 1e-9 * r);
        if (in.d.norm() < 1e-9 * r)
          in.d = (geo.kind == Geometry::Kind::kPlane ? geo.normal : Eigen::Vector3d::UnitZ()) *
                 in.dist;
        in.r_i = r;
        in.r_j = 0.0;
        in.m_eff = m;
        in.r_eff = r;
        in.v_i = Eigen::Vector3d(p.vx[i], p.vy[i], p.vz[i]);
        in.v_j = vel[acc[a].g];
        in.w_i = Eigen::Vector3d(p.wx[i], p.wy[i], p.wz[i]);
        in.w_j = Eigen::Vector3d::Zero();
        in.dt = dt;
        const PairModel& pm = mt.model(p.material[i], geo.material);
        ContactOut o;
        ContactEnergyOut eo;
        if (!internal::ComputeContact<kEnergy>(in, pm, &ns.state, neff, ne, &o, &eo)) continue;
        if (from >= 0) matched[from] = true;
        ++nn;
        if (in.dist < r) ++touching;
        f_sum += o.force_i;
        t_sum += o.torque_i;
        double* l = &loads[acc[a].g * 8];
        const Eigen::Vector3d ref = geo.reference_point + disp[acc[a].g];
        const Eigen::Vector3d tg = (acc[a].c - ref).cross(-o.force_i) + o.torque_j;
        l[0] -= o.force_i.x();
        l[1] -= o.force_i.y();
        l[2] -= o.force_i.z();
        l[3] += tg.x();
        l[4] += tg.y();
        l[5] += tg.z();
        l[6] += in.dist < r ? 1.0 : 0.0;  // Touching only (effects may act before).
        if constexpr (kEnergy) {
          ledger->Add(eo, pm, &tally);
          // Work done by the geometry on the particle: trapezoidal force times its displacement.
          const Eigen::Vector3d f_prev(ne->f[0], ne->f[1], ne->f[2]);
          tally.wgeom += 0.5 * (f_prev + o.force_i).dot(in.v_j) * dt;
          ne->f[0] = o.force_i.x();
          ne->f[1] = o.force_i.y();
          ne->f[2] = o.force_i.z();
        }
      }
      if constexpr (kEnergy) {
        // Contacts that ended: the work of last step's force during this step's geometry motion
        // (trapezoid, second half) and the energy left in the tangential spring.
        for (int q = 0; q < old_n; ++q) {
          if (matched[q]) continue;
          const internal::ContactEnergyState& oe = old_e[q];
          const int g = static_cast<int>(old[q].key >> 40);
          tally.wgeom += 0.5 * Eigen::Vector3d(oe.f[0], oe.f[1], oe.f[2]).dot(vel[g]) * dt;
          tally.fric += oe.e_tang;
        }
        for (int q = 0; q < nn; ++q) old_e[q] = new_energy[q];
      }
      for (int q = 0; q < nn; ++q) old[q] = new_slots[q];
      if (es > 0) std::copy_n(new_eff, nn * es, old_eff);
      wall_count[i] = static_cast<std::uint8_t>(nn);
      p.fx[i] += f_sum.x();
      p.fy[i] += f_sum.y();
      p.fz[i] += f_sum.z();
      p.tx[i] += t_sum.x();
      p.ty[i] += t_sum.y();
      p.tz[i] += t_sum.z();
      p.contacts[i] += touching;
      if constexpr (kEnergy) {
        ledger->BookWalls(i, tally);
      }
    }
  }
}

template void WallContacts::Contacts<false>(ParticleArrays&, std::size_t,
                                            const std::vector<Geometry>&, const MaterialTable&,
                                            double, double, EnergyLedger*, double*);
template void WallContacts::Contacts<true>(ParticleArrays&, std::size_t,
                                           const std::vector<Geometry>&, const MaterialTable&,
                                           double, double, EnergyLedger*, double*);

}  // namespace soilbin::dem::internal
