#include "penetration.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>

#include "soilbin/core/progress.h"

namespace soilbin::calibration_tests::internal {

Result<PenetrationRecord> RunPenetration(const dem::Scenario& soil_model,
                                         const MaterialRoles& roles, const PreparedBed& bed,
                                         const NumericsOptions& numerics,
                                         const PenetrationSetup& setup) {
  const auto wall_start = std::chrono::steady_clock::now();
  SOILBIN_ASSIGN_OR_RETURN(dem::MaterialTable table, MaterialsOf(soil_model));
  SOILBIN_ASSIGN_OR_RETURN(const int soil, table.IndexOf(roles.soil));
  SOILBIN_ASSIGN_OR_RETURN(const int wall, table.IndexOf(roles.ContainerMaterial()));
  SOILBIN_ASSIGN_OR_RETURN(const int tool_material, table.IndexOf(roles.tool));
  if (bed.particles.empty()) return InvalidArgumentError("the prepared bed has no particles");
  const double radius = 0.5 * bed.container_diameter;
  double d_max = 0;
  for (const auto& p : bed.particles) d_max = std::max(d_max, 2 * p.radius);
  // The tool starts `start_gap` above the highest particle top within its footprint (+ one d).
  double local_top = bed.surface_height;
  const double reach = setup.tool_radius + d_max;
  for (const auto& p : bed.particles) {
    if (p.position.head<2>().norm() <= reach)
      local_top = std::max(local_top, p.position.z() + p.radius);
  }
  const double start_z = local_top + setup.start_gap;
  double tool_height = 0;
  for (const auto& t : setup.tool)
    for (const auto& v : t.v) tool_height = std::max(tool_height, v.z());
  const double top = start_z + tool_height + 2 * d_max;
  const double wall_top = bed.surface_height + std::max(0.5 * radius, 6 * d_max);
  const double margin = std::max(10 * d_max, 0.5 * radius);
  auto sim = std::make_unique<dem::Simulation>(
      table,
      TestSimulationOptions(
          soil_model, numerics, Eigen::Vector3d(-radius - margin, -radius - margin, -margin),
          Eigen::Vector3d(radius + margin, radius + margin, std::max(top, wall_top) + margin)));
  dem::Geometry floor;
  floor.name = "floor";
  floor.material = wall;
  SOILBIN_RETURN_IF_ERROR(sim->AddGeometry(floor));
  SOILBIN_ASSIGN_OR_RETURN(dem::TriangleMesh tube, dem::TriangleMesh::FromTriangles(CylinderTube(
                                                       radius, 0, wall_top, numerics.segments)));
  dem::Geometry container;
  container.name = "container";
  container.kind = dem::Geometry::Kind::kMesh;
  container.material = wall;
  container.mesh = std::make_shared<const dem::TriangleMesh>(std::move(tube));
  SOILBIN_RETURN_IF_ERROR(sim->AddGeometry(container));
  std::vector<dem::Triangle> placed = setup.tool;
  for (auto& t : placed)
    for (auto& v : t.v) v.z() += start_z;
  SOILBIN_ASSIGN_OR_RETURN(dem::TriangleMesh tool_mesh, dem::TriangleMesh::FromTriangles(placed));
  dem::Geometry tool;
  tool.name = "tool";
  tool.kind = dem::Geometry::Kind::kMesh;
  tool.material = tool_material;
  tool.mesh = std::make_shared<const dem::TriangleMesh>(std::move(tool_mesh));
  tool.motion = dem::MotionProfile::Constant(Eigen::Vector3d(0, 0, -setup.speed));
  tool.reference_point = Eigen::Vector3d(0, 0, start_z);
  SOILBIN_RETURN_IF_ERROR(sim->AddGeometry(tool));
  const int tool_index = 2;
  for (dem::ParticleSpec p : bed.particles) {
    p.material = soil;
    SOILBIN_RETURN_IF_ERROR(sim->AddParticle(p));
  }
  SOILBIN_RETURN_IF_ERROR(sim->Initialize());

  const double dt = sim->time_step();
  const double total_travel = start_z - (bed.surface_height - setup.travel);
  const auto total_steps = static_cast<std::int64_t>(std::ceil(total_travel / setup.speed / dt));
  const std::int64_t window = std::max<std::int64_t>(
      1, static_cast<std::int64_t>(std::llround(setup.sample_spacing / (setup.speed * dt))));
  PenetrationRecord rec;
  rec.particles = bed.particles.size();
  rec.time_step = dt;
  rec.surface_height = bed.surface_height;
  std::optional<ProgressBar> bar;
  if (numerics.progress) bar.emplace(total_steps, "steps");
  double sum = 0;
  std::int64_t in_window = 0;
  while (sim->step_count() < total_steps) {
    Status st = sim->Step(1);
    if (!st.ok()) return st.WithContext("penetration");
    sum += sim->geometry_loads()[tool_index].force.z();
    ++in_window;
    if (in_window == window || sim->step_count() == total_steps) {
      const double t_mid = sim->time() - 0.5 * (in_window - 1) * dt;
      rec.time.push_back(sim->time());
      rec.depth.push_back(bed.surface_height - (start_z - setup.speed * t_mid));
      rec.force.push_back(sum / static_cast<double>(in_window));
      if (bar) bar->Advance(in_window);
      sum = 0;
      in_window = 0;
    }
  }
  rec.steps = sim->step_count();
  rec.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return rec;
}

}  // namespace soilbin::calibration_tests::internal
