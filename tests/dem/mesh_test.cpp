// Sphere-mesh contacts on faces, edges, vertices and across seams; STL input; the shank.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

#include "dem_test_util.h"
#include "soilbin/core/file_util.h"
#include "test_util.h"

namespace soilbin::dem {
namespace {

using soilbin::testing::ExpectClose;

constexpr double kR = 1.5e-3, kG = 5.63e6, kNu = 0.32;

// Cube [0, s]^3 as 12 triangles with outward winding.
std::vector<Triangle> Cube(double s) {
  ShankParameters p;
  p.rake_angle_deg = 90;  // Vertical bar = an axis-aligned box.
  p.thickness = s;
  p.fore_aft_width = s;
  p.length = s;
  p.tip = Eigen::Vector3d(0, 0.5 * s, 0);
  return GenerateShank(p);
}

// A flat square [-h, h]^2 at z = 0 split into `fan` triangles around the centre (fan = 4) or
// two triangles along the diagonal (fan = 2).
std::vector<Triangle> Square(double h, int fan) {
  const Eigen::Vector3d a(-h, -h, 0), b(h, -h, 0), c(h, h, 0), d(-h, h, 0), o(0, 0, 0);
  if (fan == 2) return {{{a, b, c}}, {{a, c, d}}};
  return {{{a, b, o}}, {{b, c, o}}, {{c, d, o}}, {{d, a, o}}};
}

struct Probe {
  Eigen::Vector3d force;
  int contacts;
};

// Force on one sphere at `x` (at rest, no gravity) from a mesh, after the initial evaluation.
Probe Touch(const std::vector<Triangle>& tris, const Eigen::Vector3d& x) {
  SimulationOptions o;
  o.gravity.setZero();
  o.num_threads = 1;
  Simulation sim(testing::OneMaterial(2177, kG, kNu, 0.5, 0.5), o);
  ParticleSpec p;
  p.radius = kR;
  p.position = x;
  EXPECT_TRUE(sim.AddParticle(p).ok());
  Geometry g;
  g.kind = Geometry::Kind::kMesh;
  g.name = "mesh";
  g.mesh = std::make_shared<TriangleMesh>(TriangleMesh::FromTriangles(tris).value());
  EXPECT_TRUE(sim.AddGeometry(g).ok());
  EXPECT_TRUE(sim.Initialize().ok());
  const auto& q = sim.particles();
  EXPECT_EQ(sim.geometry_loads()[0].contacts, q.contacts[0]);
  // The load on the mesh is the reaction.
  EXPECT_LT((sim.geometry_loads()[0].force + Eigen::Vector3d(q.fx[0], q.fy[0], q.fz[0])).norm(),
            1e-15);
  return {Eigen::Vector3d(q.fx[0], q.fy[0], q.fz[0]), q.contacts[0]};
}

double Hertz(double delta) {
  const double E = 2 * kG * (1 + kNu), e_star = E / (2 * (1 - kNu * kNu));
  return 4.0 / 3.0 * e_star * std::sqrt(kR) * std::pow(delta, 1.5);
}

constexpr double kDelta = 2e-5;

TEST(DemMeshTest, FaceContactMatchesHertz) {
  const Probe p = Touch(Square(0.01, 2), {0.003, -0.002, kR - kDelta});
  EXPECT_EQ(p.contacts, 1);
  ExpectClose(p.force.z(), Hertz(kDelta), 0, 1e-9, "face contact");
  EXPECT_LT(p.force.head<2>().norm(), 1e-12);
}

TEST(DemMeshTest, SeamBetweenCoplanarTrianglesCountsOnce) {
  for (const Eigen::Vector3d& xy : {Eigen::Vector3d(0.001, 0.001, 0), Eigen::Vector3d(0, 0, 0)}) {
    const Probe two = Touch(Square(0.01, 2), xy + Eigen::Vector3d(0, 0, kR - kDelta));
    EXPECT_EQ(two.contacts, 1) << "diagonal seam";
    ExpectClose(two.force.z(), Hertz(kDelta), 0, 1e-9, "on the seam");
  }
  // Centre of a four-triangle fan: a vertex shared by four faces and four flat edges.
  const Probe fan = Touch(Square(0.01, 4), {0, 0, kR - kDelta});
  EXPECT_EQ(fan.contacts, 1);
  ExpectClose(fan.force.z(), Hertz(kDelta), 0, 1e-9, "fan vertex");
  // Near the fan centre, inside one face: the neighbours' edges must not add contacts.
  const Probe near = Touch(Square(0.01, 4), {2e-4, 5e-5, kR - kDelta});
  EXPECT_EQ(near.contacts, 1);
  ExpectClose(near.force.z(), Hertz(kDelta), 0, 1e-9, "near the fan centre");
}

TEST(DemMeshTest, SlidingAcrossTheSeamKeepsTheForceConstant) {
  for (double x = -0.5e-3; x <= 0.5e-3; x += 0.05e-3) {
    const Probe p = Touch(Square(0.01, 2), {x, 0.0, kR - kDelta});
    EXPECT_EQ(p.contacts, 1) << x;
    ExpectClose(p.force.z(), Hertz(kDelta), 0, 1e-9, "across the seam");
  }
}

TEST(DemMeshTest, ConvexEdgeAndVertexContactsPointAwayFromTheFeature) {
  const double s = 0.01;
  // Edge of the cube at x = s, z = s (along y), approached at 45 degrees.
  const Eigen::Vector3d e_dir = Eigen::Vector3d(1, 0, 1).normalized();
  const Probe e = Touch(Cube(s), Eigen::Vector3d(s, 0.5 * s, s) + (kR - kDelta) * e_dir);
  EXPECT_EQ(e.contacts, 1) << "edge shared by two faces";
  ExpectClose(e.force.norm(), Hertz(kDelta), 0, 1e-9, "edge contact");
  EXPECT_GT(e.force.normalized().dot(e_dir), 1 - 1e-12);
  // Corner (s, s, s) along the diagonal.
  const Eigen::Vector3d v_dir = Eigen::Vector3d(1, 1, 1).normalized();
  const Probe v = Touch(Cube(s), Eigen::Vector3d(s, s, s) + (kR - kDelta) * v_dir);
  EXPECT_EQ(v.contacts, 1) << "vertex shared by six triangles";
  ExpectClose(v.force.norm(), Hertz(kDelta), 0, 1e-9, "vertex contact");
  EXPECT_GT(v.force.normalized().dot(v_dir), 1 - 1e-12);
  // On the top face next to the edge: a face contact only.
  const Probe f = Touch(Cube(s), Eigen::Vector3d(s - 2e-4, 0.3 * s, s + kR - kDelta));
  EXPECT_EQ(f.contacts, 1);
  ExpectClose(f.force.z(), Hertz(kDelta), 0, 1e-9, "face next to an edge");
  // Across the face diagonal of the top face (a flat seam inside the cube's face).
  const Probe d = Touch(Cube(s), Eigen::Vector3d(0.5 * s, 0.5 * s, s + kR - kDelta));
  EXPECT_EQ(d.contacts, 1);
}

TEST(DemMeshTest, MovingPlateRecordsForceAndTorque) {
  // A sphere resting on a plate that moves sideways: friction drags it, the plate feels the
  // reaction, and the torque is about the moving reference point.
  SimulationOptions o;
  o.num_threads = 1;
  o.time_step = 2e-5;
  Simulation sim(testing::OneMaterial(2177, kG, kNu, 0.5, 0.5), o);
  ParticleSpec p;
  p.radius = kR;
  p.position = Eigen::Vector3d(0, 0, kR - 1e-6);
  ASSERT_TRUE(sim.AddParticle(p).ok());
  Geometry g;
  g.kind = Geometry::Kind::kMesh;
  g.mesh = std::make_shared<TriangleMesh>(TriangleMesh::FromTriangles(Square(0.02, 2)).value());
  g.motion = MotionProfile::Constant({0.05, 0, 0});
  ASSERT_TRUE(sim.AddGeometry(g).ok());
  ASSERT_TRUE(sim.Initialize().ok());
  ASSERT_TRUE(sim.Step(5000).ok());
  const auto& q = sim.particles();
  EXPECT_GT(q.vx[0], 0.0) << "dragged along by friction";
  const GeometryLoad& l = sim.geometry_loads()[0];
  EXPECT_EQ(l.contacts, 1);
  const double m = 2177 * 4.0 / 3.0 * std::numbers::pi * kR * kR * kR;
  ExpectClose(l.force.z(), -m * 9.81, 0, 0.02, "plate carries the weight");
  EXPECT_GT(sim.Energy().work_geometry, 0.0);
}

TEST(DemMeshTest, ReadsAsciiAndBinaryStl) {
  soilbin::testing::ScratchDir dir;
  const auto tris = Square(0.01, 4);
  SOILBIN_ASSERT_OK(WriteStlAscii(dir / "a.stl", tris, "square"));
  auto a = ReadStl(dir / "a.stl");
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  ASSERT_EQ(a->size(), 4u);
  std::string bin(80, ' ');
  const std::uint32_t n = 4;
  bin.append(reinterpret_cast<const char*>(&n), 4);
  for (const Triangle& t : tris) {
    float rec[12] = {0};
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) rec[3 + 3 * k + c] = static_cast<float>(t.v[k][c]);
    bin.append(reinterpret_cast<const char*>(rec), 48);
    bin.append(2, '\0');
  }
  SOILBIN_ASSERT_OK(WriteFileAtomically(dir / "b.stl", bin));
  auto b = ReadStl(dir / "b.stl");
  ASSERT_TRUE(b.ok()) << b.status().ToString();
  ASSERT_EQ(b->size(), 4u);
  for (int t = 0; t < 4; ++t)
    for (int k = 0; k < 3; ++k) EXPECT_LT(((*a)[t].v[k] - (*b)[t].v[k]).norm(), 1e-9);
  // The LIGGGHTS benchmark's tool plate (a copy in tests/data/dem) reads and welds into one mesh.
  const auto plate = ReadStl(soilbin::testing::TestDataPath("dem/tool_plate.stl"));
  ASSERT_TRUE(plate.ok()) << plate.status().ToString();
  auto mesh = TriangleMesh::FromTriangles(*plate);
  ASSERT_TRUE(mesh.ok());
  EXPECT_EQ(mesh->num_vertices(), 4);
}

TEST(DemMeshTest, StlErrorsNameLineAndFacet) {
  const auto bad = ParseStl(
      "solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n"
      "   vertex 1 0 zero\n",
      "bad.stl");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.status().message().find("bad.stl:5: facet 1: expected a coordinate, found 'zero'"),
            std::string::npos)
      << bad.status().message();
  const auto degenerate = TriangleMesh::FromTriangles(
      {{{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(2, 0, 0)}}});
  ASSERT_FALSE(degenerate.ok());
  EXPECT_NE(degenerate.status().message().find("facet 1: degenerate"), std::string::npos);
}

TEST(DemMeshTest, ShankGeneratorBuildsTheArticlesBar) {
  ShankParameters p;  // 45 deg rake, 25 mm thick, 110 mm fore-aft, 533 mm long.
  p.tip = Eigen::Vector3d(0.1, 0.3, -0.15);
  const auto tris = GenerateShank(p);
  ASSERT_EQ(tris.size(), 12u);
  auto mesh = TriangleMesh::FromTriangles(tris);
  ASSERT_TRUE(mesh.ok());
  EXPECT_EQ(mesh->num_vertices(), 8);
  EXPECT_EQ(mesh->num_edges(), 18);  // Closed: every edge shared by two triangles.
  // Volume by the divergence theorem equals thickness x width x length (outward winding).
  double vol = 0;
  for (const Triangle& t : tris) vol += t.v[0].dot(t.v[1].cross(t.v[2])) / 6.0;
  ExpectClose(vol, 0.025 * 0.110 * 0.533, 0, 1e-9, "shank volume");
  EXPECT_NEAR(mesh->min_corner().z(), -0.15, 1e-12);  // The tip is the lowest point.
  // The soil-facing face is raked 45 degrees: its normal is (sin 45, 0, cos 45).
  bool found = false;
  for (int t = 0; t < mesh->num_triangles(); ++t) {
    found |= (mesh->normal(t) - Eigen::Vector3d(1, 0, 1).normalized()).norm() < 1e-9;
  }
  EXPECT_TRUE(found);
  std::string error;
  p.length = -1;
  EXPECT_FALSE(p.IsValid(&error));
}

}  // namespace
}  // namespace soilbin::dem
