// The wall and mesh contacts (docs/dem-engine.md "Geometry contacts"): per particle, up to
// kMaxWallContacts contacts with planes and mesh features, each with its history, found among
// the mesh triangles listed near the particle at the last neighbour build; and the loads they put
// on each geometry.
//
// Contract:
// - BuildCandidates (at each neighbour build, after the particle order is final) lists per
//   particle the mesh triangles within r + skin + range_pad, and marks the particles that may
//   touch any geometry before the next build (a candidate, or a plane within r + skin); the
//   others are skipped by the force loop unless they still hold a contact.
// - BeginStep fixes each geometry's displacement at t and velocity at t - dt/2 (the time of the
//   particles' velocities) for this step's contacts.
// - Contacts(i) evaluates particle i's geometry contacts: the planes, then the mesh candidates by
//   the face > edge > vertex rules (geometry.h), the history looked up by key among last step's;
//   adds the force, torque and count to particle i and the loads to `loads` (this chunk's row:
//   per geometry force, torque, touching count, 8 doubles). Only particle i's slots are written.
// - ReduceLoads sums the chunks' rows in chunk order into the geometry loads, so they do not
//   depend on the thread count.
#ifndef SOILBIN_DEM_SRC_WALL_CONTACTS_H_
#define SOILBIN_DEM_SRC_WALL_CONTACTS_H_

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "contact_law.h"
#include "energy_ledger.h"
#include "engine_common.h"
#include "soilbin/dem/geometry.h"
#include "soilbin/dem/material.h"
#include "soilbin/dem/simulation.h"

namespace soilbin::dem::internal {

struct WallSlot {
  std::uint64_t key = 0;  // geometry << 40 | feature << 32 | feature index.
  ContactState state;
};

class WallContacts {
 public:
  // Empty contacts for n particles; sorts the geometries into planes and meshes.
  void Setup(std::size_t n, const std::vector<Geometry>& geometries, int eff_stride,
             bool track_energy);
  void BuildCandidates(const ParticleArrays& p, const std::vector<Geometry>& geometries,
                       double time, const ContactReach& reach, int threads);
  // Moves every particle's slots into the new order (new i is old order[i]).
  void Permute(const std::vector<std::uint32_t>& order);
  // This step's geometry displacement (at t) and velocity (at t - dt/2); sizes the chunk loads
  // for n particles in chunks of kChunk.
  void BeginStep(const std::vector<Geometry>& geometries, double t, double dt, std::size_t n);
  // Whether particle i needs its geometry contacts evaluated this step.
  bool Needed(std::size_t i) const { return near_geom[i] || wall_count[i]; }
  // The loads row of chunk ch (8 doubles per geometry).
  double* ChunkLoads(std::size_t ch, std::size_t num_geometries) {
    return chunk_loads_.data() + ch * num_geometries * 8;
  }
  template <bool kEnergy>
  void Contacts(ParticleArrays& p, std::size_t i, const std::vector<Geometry>& geometries,
                const MaterialTable& mt, double dt, double range_pad, EnergyLedger* ledger,
                double* loads);
  // Sums the chunk rows, in chunk order, into loads (one per geometry, already zeroed).
  void ReduceLoads(std::size_t nchunks, std::vector<GeometryLoad>* loads) const;
  std::size_t Bytes() const;
  const std::vector<int>& mesh_ids() const { return mesh_ids_; }

  // Per particle (checkpointed): kMaxWallContacts slots, their effect state (eff_stride doubles
  // per slot) and energy history (track_energy only), the number in use; the mesh candidates
  // (geometry << 32 | triangle) at tri_offset[i] .. tri_offset[i + 1]; the geometries'
  // displacement at the last build.
  std::vector<WallSlot> wall;
  std::vector<double> wall_eff;
  std::vector<std::uint8_t> wall_count;
  std::vector<ContactEnergyState> wall_energy;
  std::vector<std::uint32_t> tri_offset;
  std::vector<std::uint64_t> tri_entry;
  std::vector<Eigen::Vector3d> mesh_disp_build;
  // 1 where a particle may touch geometry before the next build (rebuilt, not checkpointed).
  std::vector<std::uint8_t> near_geom;

 private:
  int eff_stride_ = 0;
  std::vector<int> plane_ids_, mesh_ids_;
  std::vector<Eigen::Vector3d> disp_, vel_;  // This step's, per geometry.
  std::vector<double> chunk_loads_;          // chunks x geometries x 8.
};

}  // namespace soilbin::dem::internal

#endif  // SOILBIN_DEM_SRC_WALL_CONTACTS_H_
