// Rigid geometry the particles touch: planes (bin walls, floors) and triangle meshes (tools), with
// a prescribed translational motion, and the STL files and shank generator that produce meshes.
//
// Planes are half-spaces: a particle touches the plane {x : (x - point).normal = 0} from the side
// the unit normal points to. Meshes are two-sided: the contact normal points from the closest
// point on the surface to the sphere's centre.
//
// Mesh contacts (sphere with centre p, radius R): for every triangle near p the closest point is
// classified as lying in the face, on an edge or at a vertex (Ericson, Real-Time Collision
// Detection, 2005, 5.1.5). To count each physical contact once, a particle's candidate contacts
// with one mesh are accepted in the order faces, edges, vertices:
//   - a face contact is always accepted;
//   - an edge contact only if the edge is bent or on the boundary ("active"), no face of a
//     triangle that shares the edge was accepted, and the edge was not accepted already (it is
//     reported by both triangles of a seam);
//   - a vertex contact only if the vertex is active (some active edge meets it), no accepted face
//     contains it, no accepted edge ends in it, and it was not accepted already.
// An edge between coplanar triangles (flat) or a vertex with only flat edges is contacted only when
// the sphere's centre projects exactly onto it (a sphere sitting on a seam); otherwise the faces
// carry the contact. Bent edges are active from both sides (meshes are two-sided); on the concave
// side the adjacent faces' contacts exclude them.
#ifndef SOILBIN_DEM_GEOMETRY_H_
#define SOILBIN_DEM_GEOMETRY_H_

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "soilbin/core/status.h"

namespace soilbin::dem {

// Piecewise-linear velocity profile v(t) through (time, velocity) knots, constant outside; the
// displacement is its exact integral from t = 0. An empty profile is at rest.
class MotionProfile {
 public:
  MotionProfile() = default;
  static MotionProfile Constant(const Eigen::Vector3d& velocity);
  // Knot times must be strictly increasing.
  static Result<MotionProfile> FromKnots(std::vector<double> times,
                                         std::vector<Eigen::Vector3d> velocities);
  Eigen::Vector3d Velocity(double t) const;
  Eigen::Vector3d Displacement(double t) const;
  bool is_static() const { return times_.empty(); }
  const std::vector<double>& times() const { return times_; }
  const std::vector<Eigen::Vector3d>& velocities() const { return velocities_; }

 private:
  std::vector<double> times_;
  std::vector<Eigen::Vector3d> velocities_;
};

struct Triangle {
  std::array<Eigen::Vector3d, 3> v;
};

// A triangle mesh with welded vertices and edge topology for contact de-duplication.
class TriangleMesh {
 public:
  // Welds vertices closer than `weld_tolerance` (m) and builds edges and their active flags.
  // Degenerate (zero-area) triangles are an error naming the facet (1-based).
  static Result<TriangleMesh> FromTriangles(const std::vector<Triangle>& triangles,
                                            double weld_tolerance = 1e-9);

  int num_triangles() const { return static_cast<int>(tri_vertices_.size()); }
  int num_vertices() const { return static_cast<int>(vertices_.size()); }
  int num_edges() const { return static_cast<int>(edge_vertices_.size()); }
  const Eigen::Vector3d& vertex(int i) const { return vertices_[i]; }
  const std::array<int, 3>& triangle_vertices(int t) const { return tri_vertices_[t]; }
  // Edge k of triangle t joins its vertices k and (k + 1) % 3.
  const std::array<int, 3>& triangle_edges(int t) const { return tri_edges_[t]; }
  const std::array<int, 2>& edge_vertices(int e) const { return edge_vertices_[e]; }
  bool edge_active(int e) const { return edge_active_[e]; }
  bool vertex_active(int v) const { return vertex_active_[v]; }
  const Eigen::Vector3d& normal(int t) const { return normals_[t]; }
  Eigen::Vector3d min_corner() const { return min_; }
  Eigen::Vector3d max_corner() const { return max_; }
  std::vector<Triangle> Triangles() const;

 private:
  std::vector<Eigen::Vector3d> vertices_;
  std::vector<std::array<int, 3>> tri_vertices_;
  std::vector<std::array<int, 3>> tri_edges_;
  std::vector<std::array<int, 2>> edge_vertices_;
  std::vector<bool> edge_active_;
  std::vector<bool> vertex_active_;
  std::vector<Eigen::Vector3d> normals_;
  Eigen::Vector3d min_, max_;
};

enum class MeshFeature { kFace = 0, kEdge = 1, kVertex = 2 };

// Closest point on triangle (a, b, c) to p; `feature` is the region it lies in and `index` is
// 0..2 for the edge (a-b, b-c, c-a) or vertex (a, b, c), 0 for the face.
Eigen::Vector3d ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                       MeshFeature* feature, int* index);

// STL input: ASCII ("solid ... facet normal ... vertex ...") or binary (80-byte header, count,
// 50-byte facets), detected from the content. Errors name the file and the line (ASCII) or the
// facet (binary). Facet normals in the file are ignored (recomputed from the vertex order).
Result<std::vector<Triangle>> ReadStl(const std::filesystem::path& path);
Result<std::vector<Triangle>> ParseStl(std::string_view contents, std::string_view name);
// Writes ASCII STL atomically (units: as given, normally metres).
Status WriteStlAscii(const std::filesystem::path& path, const std::vector<Triangle>& triangles,
                     std::string_view solid_name);

// The article's injector shank: a straight bar of rectangular cross-section whose axis is raked
// `rake_angle_deg` from the horizontal, the tip (lowest, most forward point) at `tip`, leaning
// back against the travel direction +x. Cross-section: `fore_aft_width` in the x-z plane
// (perpendicular to the axis) by `thickness` in y (the soil-facing width), centred on y = tip.y.
struct ShankParameters {
  double rake_angle_deg = 45.0;
  double thickness = 0.025;       // m (soil-facing width).
  double fore_aft_width = 0.110;  // m.
  double length = 0.533;          // m along the axis.
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();
  bool IsValid(std::string* error) const;
};
// 12 triangles of the closed bar, outward normals.
std::vector<Triangle> GenerateShank(const ShankParameters& p);

}  // namespace soilbin::dem

#endif  // SOILBIN_DEM_GEOMETRY_H_
