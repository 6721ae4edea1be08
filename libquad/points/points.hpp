// Frontal point generation with bipartite labels (paper, section 3 and
// Algorithm 1): the vertices of the final quad mesh, generated on T0 itself.
//
// Curves are sampled first (an even number of segments per curve, labels
// alternating from the corners); then a first-in-first-out front spawns up to
// four candidates per point along the cross directions at distance h, found by
// walking T0, and keeps those outside every existing point's L-infinity
// exclusion square in the cross frame. A new point takes the label opposite to
// its parent's.
#pragma once

#include <vector>

#include "core/model.hpp"
#include "field/cross_field.hpp"
#include "field/size_field.hpp"

namespace lq {

enum class PointKind {
  corner,   // a corner of T0: always a point
  curve,    // on a curve edge of T0
  surface,  // inside (or on an interior edge of) a triangle of T0
};

// One generated point and where it lies on T0: the parent element the remesher
// inserts it into.
struct GeneratedPoint {
  PointKind kind = PointKind::surface;
  Vec3 position{0, 0, 0};
  VertexHandle vertex;  // corner: its T0 vertex (one copy)
  EdgeHandle edge;      // curve: the T0 curve edge (on one sheet) ...
  double t = 0;         // ... at from + t (to - from) of halfedge(edge, 0), t in (0, 1)
  FaceHandle face;      // surface: the T0 triangle ...
  Vec3 bary{0, 0, 0};   // ... and the barycentric coordinates (sum 1) of its 3 vertices in circulator order
  int surface = -1;     // surface id; -1 for corner and curve points
  int curve = -1;       // curve id of a curve point; -1 otherwise
  int label = 0;        // bipartite label 0/1
  int parent = -1;      // index of the point that spawned it; -1 for corner and curve points
};

// Curve points (corners first, then each curve in order, model-vertex chain
// order) come before surface points (in acceptance order).
struct PointSet {
  std::vector<GeneratedPoint> points;
  int num_curve_points = 0;  // corners + curve points: points[0, num_curve_points)
};

}  // namespace lq
