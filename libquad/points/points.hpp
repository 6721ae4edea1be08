// Frontal point generation with bipartite labels (paper, section 3 and
// Algorithm 1): the vertices of the final quad mesh, generated on T0 itself.
//
// Curves are sampled first (an even number of segments per curve, labels
// alternating from the corners); then a first-in-first-out front spawns up to
// four candidates per point along the cross directions at distance h, found by
// walking T0 (optionally, PointOptions::row_alignment, walked again onto the
// row of the points beside it), and keeps those outside every existing
// point's L-infinity exclusion square in the cross frame. A new point takes
// the label opposite to its parent's. Optionally (PointOptions::tip_height_rel) a T0 vertex off the
// curves that stands out of the surface the points span (a tip) gets a point
// exactly on it, taken by the front when it reaches the tip.
#pragma once

#include <string>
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
  int parent = -1;      // index of the point that spawned it; -1 for corner and curve points and for
                        // the seed of a closed part of a surface that no curve touches (a sphere).
                        // A tip the front never reached: its nearest point
};

// Curve points (corners first, then each curve in order, model-vertex chain
// order) come before surface points (in acceptance order).
struct PointSet {
  std::vector<GeneratedPoint> points;
  int num_curve_points = 0;  // corners + curve points: points[0, num_curve_points)
};

struct PointOptions {
  // A candidate is rejected when an existing point of its surface lies within
  // alpha * h of it in the L-infinity norm of the candidate's cross frame
  // (first, second, normal). Grid neighbours (axis and diagonal) are at
  // L-infinity distance h, so any alpha < 1 keeps a regular grid; where two
  // fronts meet, a small alpha keeps near duplicates (short edges) and a
  // large one leaves holes. 0.75 measured best on the dev models
  // (docs/algorithms/points.md): 0.7% of the points closer than 0.75 h to
  // their nearest neighbour (4% at 0.7), 87% of the ideal density.
  double alpha = 0.75;
  // The front steps h from a point along its cross; where the field turns,
  // a row drifts against the row beside it and T1 gets sheared cells. With
  // row_alignment > 0, a candidate that has points beside it (across its
  // direction at about h) is walked again, to h plus their mean offset along
  // its direction (at most row_alignment h), so that it stands on their row.
  // 0.2 (the best measured) raises T1's right-angled share by 4-9 points on
  // the organic models, but the final quads get a little more irregular
  // vertices, two models fall below 99% removed originals and the stage
  // takes 1.7 times as long (docs/algorithms/points.md): 0, off, by default.
  double row_alignment = 0;
  // Sweeps of a relaxation of the surface points in their cross frame after
  // the front: each point moves towards where its neighbours would sit at
  // lattice offsets of h (axis and diagonal) in its frame, by half the mean
  // residual, at most a quarter of h, on T0 (a walk), within its surface, and
  // only where it stays outside every other point's exclusion cube in both
  // points' frames. 0 (the default): the points as the front placed them.
  // 4 sweeps (docs/algorithms/points.md) raise T1's right-angled share by
  // 2-8 points where fronts meet, but leave the final quads' sj_mean as it
  // is, with more irregular vertices, and make the stage 3-4 times slower:
  // not the default.
  int relax_iterations = 0;
  // A T0 vertex off the curves and boundaries that stands farther than this
  // fraction of T0's bounding-box diagonal above the plane of its link (its
  // neighbours, each brought within h of it along its edge: the points
  // nearest to it lie about h away) is a tip: it gets a surface point exactly
  // on it. Otherwise the points span a surface below the tip and the remesher
  // cannot remove it within its distance bar (RemeshOptions::max_distance_rel,
  // 1.8e-3 of the diagonal). 1.2e-3 (two thirds of the bar; the beetle kept
  // vertices 0.76 of the bar high) removes 99.0% of the beetle's originals
  // instead of 97.8%, but its quad mesh then has one inverted quad and other
  // models lower sj_min (docs/algorithms/points.md): 0, off, by default.
  double tip_height_rel = 0;
  // Triangles one walk may visit before the candidate is given up.
  int max_walk_triangles = 10000;
  // Accepted surface points at most: 0 derives a bound from the area and the
  // size field (four times what the exclusion squares can pack). Exceeding it
  // is a MeshingError.
  int max_points = 0;
};

struct PointReport {
  int corner_points = 0;
  int curve_points = 0;    // on curve edges (corners not counted)
  int surface_points = 0;  // seeds included
  int seed_points = 0;     // surface points no candidate placed: without a parent (closed parts
                           // without curves), or on a tip the front never reached
  int tip_points = 0;      // surface points on a tip vertex (PointOptions::tip_height_rel)
  int candidates = 0;               // spawned directions that were walked
  int skipped_directions = 0;       // not walked: along a curve, out of the surface, back to the parent
  int aligned_candidates = 0;       // walked again onto their neighbours' row (PointOptions::row_alignment)
  int rejected_exclusion = 0;       // too close to an existing point
  int rejected_left_surface = 0;    // the walk reached a curve or a boundary first
  int rejected_walk = 0;            // degenerate geometry or too many triangles
  long long walk_triangles = 0;     // triangles visited by all walks
  int relax_moves = 0;              // moves of the relaxation made
  int relax_refused = 0;            // moves refused: off the surface or into an exclusion cube
  double mean_walk_triangles() const { return candidates > 0 ? double(walk_triangles) / candidates : 0.0; }
};

// The points of the quad mesh on T0 (a classified model: curves, corners).
// Throws InputError for invalid options or a model without faces.
PointSet generate_points(const Model& t0, const CrossField& cross, const SizeField& size,
                         const PointOptions& options = {}, PointReport* report = nullptr);

// The position of barycentric coordinates (circulator order) in face f:
// GeneratedPoint::position of a surface point.
Vec3 point_on_face(const TriMesh& mesh, FaceHandle f, const Vec3& bary);

// Sidecar records of the points, one per point in PointSet order
// (docs/FORMATS.md):
//   point corner V L            corner at model vertex V, label L
//   point curve A B T L         on the curve edge of model vertices A, B at A + T (B - A)
//   point surface F B0 B1 B2 L P  in face F at barycentric B0 B1 B2 (circulator
//                               order), label L, spawned by point number P (-1: a seed)
std::vector<std::string> point_records(const PointSet& points, const Model& t0);
// The points of the "point" records among `records` (others are skipped);
// throws InputError("<name>: line N: <cause>") for a malformed record.
PointSet points_from_records(const std::vector<std::string>& records, const Model& t0, const std::string& name);
// `records` without "point" records, so that running the stage again replaces them.
std::vector<std::string> without_point_records(const std::vector<std::string>& records);

}  // namespace lq
