// Continuous remeshing of T0 into the triangulation T1 of the generated points
// (paper, section 4 and Algorithm 2), by local operations only: the mesh is a
// valid classified model after every single operation.
//
// Curve points split curve edges (on every sheet of a non-manifold curve),
// surface points split triangles, or edges when they lie on one; edges are
// swapped; then passes of {collapse original curve vertices, collapse original
// surface vertices, swap} remove T0's own vertices until none is left or a pass
// removes none. Original vertices that cannot go stay, with the label that
// makes the fewest monochromatic triangles. A last round of swaps favours
// right-angled triangles whose hypotenuse joins same-label vertices.
#pragma once

#include <vector>

#include "points/points.hpp"
#include "remesh/local_ops.hpp"

namespace lq {

struct RemeshOptions {
  // A point closer than this fraction of the longest edge of the triangle (or
  // of the edge) it falls in to a vertex takes that vertex's place; closer to
  // an edge, it splits the edge (a curve edge only for curve points).
  double snap = 1e-3;
  CollapseOptions collapse;  // max_distance is overridden by max_distance_rel
  // Every operation keeps its new triangles (centroid, edge midpoints) and the
  // removed T0 vertices and samples of T0's edges they cover within this
  // fraction of T0's bounding-box diagonal of each other: a margin below the
  // Hausdorff bar of T1 (2e-3) for what falls between the samples.
  double max_distance_rel = 1.8e-3;
  SwapCheck swap;        // swaps that help collapses and the final quality swaps
  int max_passes = 8;    // collapse-swap passes; the paper needs two at most on most models
  // Swaps of one edge in a round of Delaunay or quality swaps: a bound for
  // termination. Lawson's swaps may pass over one edge many times where a
  // fan of slivers unzips (thingi10k_138207's insertions into two long
  // triangles: 4 left 427 Delaunay violations there, and sliver quads).
  int max_swaps_per_edge = 32;
};

struct RemeshReport {
  int points = 0;            // generated points given
  int points_inserted = 0;   // by a split
  int points_snapped = 0;    // took the place of an original vertex closer than `snap`
  int points_merged = 0;     // fell on a corner or another point closer than `snap`: not a vertex of their own
  int originals = 0;         // model vertices of T0 to remove (all but the corners and snapped ones)
  int originals_removed = 0;
  int originals_kept_curve = 0;    // left on a curve, an open boundary or where features meet
  int originals_kept_surface = 0;
  int collapses = 0;         // collapses on model vertices (one per removed original)
  int swaps = 0;             // all swaps, the final quality ones included
  int quality_swaps = 0;
  int passes = 0;
  double removed_fraction() const { return originals ? double(originals_removed) / originals : 1.0; }
};

struct RemeshResult {
  RemeshReport report;
  // Per vertex of the compacted T1 (index = vertex idx): the face of T0 (its
  // index in the model as passed in) the vertex lies on. Used to project onto T0.
  std::vector<int> t0_face;
};

// Turns model (T0, as given to the generator of `points`; no deleted elements)
// into T1 in place, compacted, with the points' labels on v:label and
// model.curves rebuilt. The stage records of T0 no longer fit and are cleared.
// Throws InputError when a point does not fit the model.
RemeshResult remesh_to_points(Model& model, const PointSet& points, const RemeshOptions& options = {});

}  // namespace lq
