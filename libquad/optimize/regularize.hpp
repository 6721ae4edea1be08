// quad-regularize: topological optimisation of an all-quad mesh, fewer
// irregular vertices by local operations (docs/algorithms/regularize.md).
#pragma once

#include "core/model.hpp"

namespace lq {

class T0Projector;

struct RegularizeOptions {
  int sweeps = 6;             // passes over the irregular vertices; a pass that
                              // accepts no operation ends the loop early
  double sj_floor = 0.3;      // an operation may leave a quad of its region below
                              // this only when the region's minimum sj does not drop
  bool keep_min = true;       // the floor rises to the mesh's minimum sj at the start when that
                              // is higher: the global minimum never drops
  double offset_rel = 1.5e-3;  // a region's quads may end this far from T0 (their samples,
                               // T0Projector::quad_offset; times T0's bounding-box diagonal:
                               // 3/4 of the 0.2% distance bar, as the smoothing's fit), or no
                               // farther than before: no quad cuts across a fillet
  int relax_iterations = 2;   // centre-of-neighbours moves of the region's free surface
                              // vertices (projected onto T0) after each operation
  int max_candidates = 8;     // tries (single operations, then lookahead pairs) per irregular
                              // vertex and sweep, best first
  int interior_weight = 2;    // an interior vertex's deviation counts this many times a curve or
                              // boundary fan's in the ranking: singularities may leave for a curve
  double feature_angle = 40;  // degrees: an edge whose quads' normals differ by more cuts fans like a
                              // curve (quality's rule): never rotated, its vertices never move;
                              // 180 or more: off
  bool lookahead = true;      // where no single operation helps, pairs: a deviation-neutral
                              // operation, then the best one it enables at the vertices it touched
};

struct RegularizeReport {
  int edges_rotated = 0;        // quad pairs re-split along another hexagon diagonal
  int diagonals_collapsed = 0;  // quads removed by merging two opposite corners
  int doublets_removed = 0;     // valence-2 interior vertices merged away
  int vertices_split = 0;       // vertices of valence 5+ split in two by a new quad
  int pairs = 0;                // lookahead pairs kept (their operations are counted above too)
  int undone = 0;               // operations that lowered the valence deviation but failed the sj check
  // Interior vertices (no curve, boundary or surface change at them) whose valence is not 4.
  int irregular_before = 0, irregular_after = 0;
  // Sum over the fans of every vertex of |faces - ideal faces| (4 for an
  // interior vertex, the fan angle over 90 degrees at curves and boundaries).
  int deviation_before = 0, deviation_after = 0;
};

// Lowers the valence deviation of `quads` by edge rotations, diagonal
// collapses, doublet removals and vertex splits. Each operation is kept only
// when it lowers the deviation of the vertices it touches and, after its
// region's free vertices moved to the centres of their neighbours (projected
// onto T0), the region is unfolded and its minimum sj is at least
// min(its old minimum, floor), floor = sj_floor (with keep_min: at least the
// mesh's minimum sj at the start); otherwise it is undone. Curve edges are never
// touched, curve vertices never merged away, corners and curve vertices never
// moved. Quads and T0 share surface and curve ids. Throws InputError when a
// face is not a quad. `projector` as in smooth_quads.
RegularizeReport regularize_quads(QuadModel& quads, const Model& t0, const RegularizeOptions& options = {},
                                  const T0Projector* projector = nullptr);

}  // namespace lq
