// The mirror plane on the shank's centreline (BinSettings::mirror_plane, docs/resolution.md): its
// settings and walls, and the boundary condition against the physics it stands for: a sphere
// hitting the rigid, frictionless plane moves exactly as a sphere hitting its own mirror image.
#include <gtest/gtest.h>

#include <cmath>

#include "soilbin/dem/scenario.h"
#include "soilbin/dem/simulation.h"
#include "soilbin/soil_bin/soil_bin.h"
#include "test_util.h"

namespace soilbin::soil_bin {
namespace {

BinSettings TinyMirror() {
  auto s = LoadBinFile(testing::TestDataPath("soil_bin/bin_tiny.yaml"));
  EXPECT_TRUE(s.ok()) << s.status().ToString();
  BinSettings m = s.ok() ? *s : BinSettings{};
  m.mirror_plane = true;
  return m;
}

TEST(MirrorPlaneTest, SettingsKeysWallsAndFingerprint) {
  const BinSettings mirror = TinyMirror();
  BinSettings full = mirror;
  full.mirror_plane = false;
  std::string error;
  EXPECT_TRUE(mirror.IsValid(&error)) << error;
  EXPECT_EQ(mirror.YMin(), 0.5 * mirror.width);
  EXPECT_EQ(mirror.LoadFactor(), 2.0);
  EXPECT_EQ(full.LoadFactor(), 1.0);
  // Only set, the key changes the fingerprint and the bed.
  EXPECT_NE(mirror.CanonicalText(), full.CanonicalText());
  EXPECT_EQ(full.CanonicalText().find("mirror"), std::string::npos);
  EXPECT_NE(BedHash(mirror), BedHash(full));
  // The bed fills the half y >= W/2 against the plane, and the model has the plane's material.
  const dem::Scenario bed = BedScenario(mirror);
  ASSERT_EQ(bed.particles.size(), 1u);
  EXPECT_GT(bed.particles[0].min.y(), 0.5 * mirror.width);
  int planes = 0;
  bool has_mirror = false, has_left_side = false;
  for (const auto& g : bed.geometry) {
    planes += g.kind == dem::GeometrySpec::Kind::kPlane;
    if (g.name == "mirror") {
      has_mirror = true;
      EXPECT_EQ(g.material, kMirrorMaterial);
      EXPECT_EQ(g.point.y(), 0.5 * mirror.width);
      EXPECT_EQ(g.normal, Eigen::Vector3d::UnitY());
    }
    has_left_side |= g.name == "bin.3";
  }
  EXPECT_EQ(planes, 5);
  EXPECT_TRUE(has_mirror);
  EXPECT_FALSE(has_left_side);
  const dem::Scenario full_bed = BedScenario(full);
  ASSERT_EQ(full_bed.geometry.size(), 1u);
  EXPECT_EQ(full_bed.geometry[0].kind, dem::GeometrySpec::Kind::kBox);
  // The half holds half the particles of the full bed's fill.
  EXPECT_NEAR(static_cast<double>(bed.particles[0].count) / full_bed.particles[0].count, 0.5, 0.01);
  // From the file, and refused when the model already has a material of the plane's name.
  auto parsed = ParseBinYaml(
      "physics: " + testing::TestDataPath("../../sample_data/dem/soil_bin_physics.yaml").string() +
          "\nbin: {length: 0.3, width: 0.2, height: 0.12, mirror_plane: true}\n"
          "particles: {diameter: 0.012}\nbed: {height: 0.08}\ntool: {start_x: 0.08, travel: 0.1}\n",
      "inline.yaml");
  ASSERT_TRUE(parsed.ok()) << parsed.status().ToString();
  EXPECT_TRUE(parsed->mirror_plane);
  BinSettings clash = mirror;
  clash.physics.materials.push_back({kMirrorMaterial, 2000, 1e7, 0.3});
  EXPECT_FALSE(clash.IsValid(&error));
  EXPECT_NE(error.find("mirror_plane"), std::string::npos) << error;
  BinSettings narrow = mirror;
  narrow.width = 0.05;
  EXPECT_FALSE(narrow.IsValid(&error));
}

// One soil sphere thrown obliquely at y = 0: against the plane, or against its mirror image
// (velocity and position mirrored). Returns the sphere's velocity after the bounce.
Eigen::Vector3d Bounce(const dem::Scenario& model, const std::string& wall_material, bool image) {
  dem::MaterialTable table;
  for (const auto& m : model.materials) EXPECT_TRUE(table.AddMaterial(m).ok());
  for (const auto& p : model.pairs) {
    EXPECT_TRUE(table.SetPair(*table.IndexOf(p.a), *table.IndexOf(p.b), p.properties).ok());
  }
  EXPECT_TRUE(table.Finalize(model.options.damping).ok());
  dem::SimulationOptions o = model.options;
  o.gravity = Eigen::Vector3d::Zero();
  o.domain_min = Eigen::Vector3d::Constant(-0.1);
  o.domain_max = Eigen::Vector3d::Constant(0.1);
  o.num_threads = 1;
  o.time_step = 0;
  dem::Simulation sim(table, o);
  const double r = 0.006;
  const int soil = *table.IndexOf("soil");
  dem::ParticleSpec p;
  p.radius = r;
  p.material = soil;
  p.position = Eigen::Vector3d(0, 1.2 * r, 0);
  p.velocity = Eigen::Vector3d(0.3, -0.5, 0.1);
  EXPECT_TRUE(sim.AddParticle(p).ok());
  if (image) {
    p.position.y() *= -1;
    p.velocity.y() *= -1;
    EXPECT_TRUE(sim.AddParticle(p).ok());
  } else {
    dem::Geometry g;
    g.name = "wall";
    g.kind = dem::Geometry::Kind::kPlane;
    g.material = *table.IndexOf(wall_material);
    g.normal = Eigen::Vector3d::UnitY();
    EXPECT_TRUE(sim.AddGeometry(g).ok());
  }
  EXPECT_TRUE(sim.Initialize().ok());
  const auto steps = static_cast<std::int64_t>(std::ceil(0.01 / sim.time_step()));
  EXPECT_TRUE(sim.Step(steps).ok());
  const auto& q = sim.particles();
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (q.y[i] > 0) return {q.vx[i], q.vy[i], q.vz[i]};
  }
  return Eigen::Vector3d::Constant(std::nan(""));
}

TEST(MirrorPlaneTest, ThePlaneActsAsTheMirrorImage) {
  const dem::Scenario model = BedScenario(TinyMirror());
  const Eigen::Vector3d image = Bounce(model, "soil", true);
  const Eigen::Vector3d plane = Bounce(model, kMirrorMaterial, false);
  // The image contact: Hertz + dashpot with R* = r/2, m* = m/2, twice the overlap and the
  // approach speed; no slip at the contact (the image moves with the sphere), so the soil-soil
  // friction does nothing. The rigid frictionless plane gives the same bounce.
  ASSERT_TRUE(image.allFinite());
  EXPECT_GT(image.y(), 0.0);  // It bounced.
  EXPECT_NEAR(image.x(), 0.3, 1e-9);
  EXPECT_NEAR(image.z(), 0.1, 1e-9);
  EXPECT_NEAR((plane - image).norm() / image.norm(), 0.0, 1e-4)
      << "plane " << plane.transpose() << ", image " << image.transpose();
  // The bin's own wall (the tool material: softer, with friction) would not: the test can fail.
  const Eigen::Vector3d steel = Bounce(model, "steel", false);
  EXPECT_GT((steel - image).norm() / image.norm(), 0.01)
      << "steel " << steel.transpose() << ", image " << image.transpose();
}

}  // namespace
}  // namespace soilbin::soil_bin
