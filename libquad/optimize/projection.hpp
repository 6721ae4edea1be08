// Closest-point projection onto the reference triangulation T0, restricted to
// one surface (its triangles) or one curve (the chain of its feature edges),
// so that a projected vertex never jumps across a curve onto another surface.
// Internal to the optimize stage.
#pragma once

#include <array>
#include <map>
#include <memory>

#include "core/model.hpp"

namespace lq {

class T0Projector {
 public:
  // Builds one closest-point tree (quality/triangle_tree.hpp) per surface id
  // and per curve id of t0, once. The queries keep the last tree they looked
  // up: one thread at a time.
  explicit T0Projector(const Model& t0);
  ~T0Projector();
  T0Projector(const T0Projector&) = delete;
  T0Projector& operator=(const T0Projector&) = delete;

  bool has_surface(int surface) const;
  bool has_curve(int curve) const;

  // Closest point of p on the triangles of `surface`. `hint` is a triangle
  // (t0 face index) near p, or -1; it is updated to the triangle found, so the
  // next query of a vertex that moved a little is a small local box search.
  Vec3 onto_surface(const Vec3& p, int surface, int& hint) const;
  // Closest point of p on the feature edges of `curve`; `hint` is a t0 edge index.
  Vec3 onto_curve(const Vec3& p, int curve, int& hint) const;
  // The largest distance to `surface` of samples of a quad: the midpoints of
  // its diagonals and the centroids of the triangles of both its splits (a
  // writer may split it either way). On a curved T0 a chord lies farthest
  // from it there, not at the quad's centroid, most of all on a twisted quad.
  // `hint` as in onto_surface. The result is the larger of that distance and
  // `floor` (the callers tell apart only distances beyond a bound): a sample
  // no farther than the running maximum from the hint triangle
  // (triangle_distance), or from the triangle `found` holds for it, goes
  // without a search. `found` keeps the triangle of each sample's search:
  // for a quad measured again after a small move, a close bound.
  using SampleTriangles = std::array<int, 6>;
  double quad_offset(const std::array<Vec3, 4>& corners, int surface, int& hint, double floor,
                     SampleTriangles& found) const;
  // The distance of p to the t0 triangle `triangle` when that is one of
  // `surface`, else infinity: onto_surface from that hint tests it first, so
  // its point is no farther, to the last bit (an upper bound without search).
  double triangle_distance(const Vec3& p, int surface, int triangle) const;
  // Unit normal of a t0 triangle, in t0's orientation.
  Vec3 triangle_normal(int triangle) const;

 private:
  struct Trees;
  const Model& t0_;
  std::unique_ptr<Trees> trees_;
};

}  // namespace lq
