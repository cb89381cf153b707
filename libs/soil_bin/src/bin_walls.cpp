// The bin's walls and the mirror plane on the shank's centreline (internal.h, docs/resolution.md).
#include <algorithm>

#include "internal.h"

namespace soilbin::soil_bin {

std::vector<dem::GeometrySpec> BinWalls(const BinSettings& s, double top,
                                        const std::string& material) {
  dem::GeometrySpec box;
  box.name = "bin";
  box.kind = dem::GeometrySpec::Kind::kBox;
  box.material = material;
  box.box_min = Eigen::Vector3d::Zero();
  box.box_max = Eigen::Vector3d(s.length, s.width, top);
  if (!s.mirror_plane) return {box};
  // The box's planes one by one, with the same names, and the mirror instead of the y = 0 side.
  auto plane = [&](const std::string& name, const Eigen::Vector3d& point,
                   const Eigen::Vector3d& normal, const std::string& material) {
    dem::GeometrySpec g;
    g.name = name;
    g.kind = dem::GeometrySpec::Kind::kPlane;
    g.material = material;
    g.point = point;
    g.normal = normal;
    return g;
  };
  const Eigen::Vector3d lo(0, s.YMin(), 0), hi(s.length, s.width, top);
  return {plane("bin.0", lo, Eigen::Vector3d::UnitZ(), material),
          plane("bin.1", lo, Eigen::Vector3d::UnitX(), material),
          plane("bin.2", hi, -Eigen::Vector3d::UnitX(), material),
          plane("bin.4", hi, -Eigen::Vector3d::UnitY(), material),
          plane("mirror", lo, Eigen::Vector3d::UnitY(), kMirrorMaterial)};
}

void AddWallMaterial(const BinSettings& s, dem::Scenario* model) {
  const auto tool = std::find_if(model->materials.begin(), model->materials.end(),
                                 [&](const dem::Material& m) { return m.name == s.tool_material; });
  SOILBIN_CHECK(tool != model->materials.end()) << "no tool material " << s.tool_material;
  dem::Material wall = *tool;
  wall.name = kWallMaterial;
  std::vector<dem::Scenario::Pair> copies;
  for (const auto& p : model->pairs) {
    if (p.a != s.tool_material && p.b != s.tool_material) continue;
    dem::Scenario::Pair q = p;
    if (q.a == s.tool_material) q.a = kWallMaterial;
    if (q.b == s.tool_material) q.b = kWallMaterial;
    copies.push_back(q);
    if (p.a == s.tool_material && p.b == s.tool_material) {  // Tool against the walls.
      dem::Scenario::Pair r = p;
      r.b = kWallMaterial;
      copies.push_back(r);
    }
  }
  model->materials.push_back(wall);
  model->pairs.insert(model->pairs.end(), copies.begin(), copies.end());
}

void AddMirrorMaterial(const BinSettings& s, dem::Scenario* model) {
  if (!s.mirror_plane) return;
  dem::Material soil;
  double g_max = 0;
  for (const auto& m : model->materials) {
    if (m.name == s.soil_material) soil = m;
    g_max = std::max(g_max, m.shear_modulus);
  }
  // Rigid: a sphere against a rigid wall has R* = r and 1/E* = (1 - nu^2)/E, twice the E* and
  // twice the R* of two equal spheres at half the overlap each, which is the same Hertz force
  // F = 4/3 E* sqrt(R*) delta^3/2 (and, with m* = m against m / 2 and twice the approach speed,
  // the same dashpot) as the particle against its mirror image. 1e6 x keeps that to 1e-6.
  dem::Material mirror;
  mirror.name = kMirrorMaterial;
  mirror.density = soil.density;
  mirror.shear_modulus = 1e6 * g_max;
  mirror.poisson_ratio = soil.poisson_ratio;
  double restitution = 0.5;
  for (const auto& p : model->pairs) {
    if (p.a == s.soil_material && p.b == s.soil_material) restitution = p.properties.restitution;
  }
  std::vector<std::string> others;
  for (const auto& m : model->materials) others.push_back(m.name);
  model->materials.push_back(mirror);
  // Soil against the plane: its image slides with it (no tangential slip at that contact in a
  // symmetric field), so no friction; no rolling resistance and no effects (docs/resolution.md
  // says what that leaves out). The other pairs never meet (geometry against geometry).
  for (const auto& name : others) {
    dem::Scenario::Pair p;
    p.a = name;
    p.b = kMirrorMaterial;
    p.properties.restitution = name == s.soil_material ? restitution : 0.5;
    p.properties.friction = 0.0;
    p.properties.rolling_friction = 0.0;
    model->pairs.push_back(p);
  }
  dem::Scenario::Pair self;
  self.a = self.b = kMirrorMaterial;
  self.properties.friction = 0.0;
  model->pairs.push_back(self);
}

}  // namespace soilbin::soil_bin
