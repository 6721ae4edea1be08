// TriangleTree: closest point on a triangulated surface, for distances
// (Hausdorff) and for projecting points back onto the input T0.
//
// The triangles sit in a Boost.Geometry R-tree of their bounding boxes. A query
// tests the triangles of the 8 nearest boxes exactly; when the farthest of
// those boxes is nearer than the best triangle, it then tests every triangle
// whose box meets the cube of the best distance around the point (a nearer
// triangle must be among them). A hint face near the point gives that bound
// directly. Queries near the surface touch a handful of triangles; a point
// deep inside a closed surface (about as far from much of it) touches many.
#pragma once

#include <memory>
#include <vector>

#include "core/mesh.hpp"

namespace lq {

class TriangleTree {
 public:
  struct Triangle {
    Vec3 a, b, c;
    int face;  // id of the face the triangle belongs to (>= 0)
  };
  struct Result {
    Vec3 point{0, 0, 0};  // closest point on the surface
    FaceHandle face = FaceHandle();  // face holding it; invalid when the tree is empty
    double distance = 0;  // |point - query|
  };

  // Triangles of a mesh's faces; polygons are fan-split from their first vertex
  // (a quad into two triangles). Face ids are the mesh's face indices.
  template <class Mesh>
  explicit TriangleTree(const Mesh& mesh);
  // Triangles given directly; their face ids must be >= 0 (they need not be dense).
  explicit TriangleTree(std::vector<Triangle> triangles);
  ~TriangleTree();
  TriangleTree(TriangleTree&&) noexcept;
  TriangleTree& operator=(TriangleTree&&) noexcept;

  // The closest point of all triangles to p.
  Result closest(const Vec3& p) const;
  // The same answer, with the triangles of the face `hint` (e.g. the face that
  // held the previous position of a moving point) as the first bound: fewer
  // exact triangle tests when p is near it. Unknown or invalid hints are ignored.
  Result closest(const Vec3& p, FaceHandle hint) const;

  const std::vector<Triangle>& triangles() const { return triangles_; }
  bool empty() const { return triangles_.empty(); }
  // Length of the diagonal of the bounding box of all triangles.
  double bbox_diagonal() const { return diagonal_; }

 private:
  void build();
  // Lowers best (at squared distance best2) to triangle's closest point when nearer.
  void improve(const Vec3& p, int triangle, Result& best, double& best2) const;
  // The closest point, given a bound best2 that some triangle already meets.
  Result closest_in_cube(const Vec3& p, Result best, double best2) const;
  Result closest_from(const Vec3& p, Result best, double best2) const;

  struct Index;  // the R-tree, kept out of this header
  std::vector<Triangle> triangles_;  // sorted by face id
  std::vector<int> face_begin_;      // face id -> first triangle; size max id + 2
  std::unique_ptr<Index> index_;
  double diagonal_ = 0;
};

// The point of triangle (a, b, c) closest to p (handles degenerate triangles).
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace lq
