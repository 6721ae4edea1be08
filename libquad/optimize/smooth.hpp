// quad-smooth: repositioning of the all-quad mesh on the reference surface T0
// and local cleanup (paper, sections 5.2 and 6).
#pragma once

#include "core/model.hpp"

namespace lq {

class T0Projector;

struct SmoothOptions {
  int iterations = 1;         // Laplacian passes; every pass after the first is
                              // reverted if it lowers the global minimum sj
  bool cleanup = true;        // merge doublets, fix flat boundary quads, untangle sj <= 0
  double sj_floor = 0.2;      // a move may lower its local minimum sj, but not below this
  double flat_angle = 150.0;  // degrees: a lone quad at a curve vertex this open is flat
  double fix_offset_rel = 1e-3;  // the last flat boundary fix (lone quads below sj_floor) may
                                 // leave its quads' centroids this far from T0 (times T0's
                                 // bounding-box diagonal) even when the old ones were closer:
                                 // half of the 0.2% distance bar, as max_offset_rel
  double max_offset_rel = 1e-3;  // a move may leave a quad's centroid this far from T0 (times
                                 // T0's bounding-box diagonal), or as far as it was: half of
                                 // the 0.2% distance bar
  double fit_offset_rel = 1.5e-3;  // last, quads farther from T0 than this, both ways (samples of
                                   // their triangles from T0, T0 vertices from them; times T0's
                                   // bounding-box diagonal), are fitted: 3/4 of the 0.2% bar
  double fit_sj_floor = 0.5;  // the fit may lower a local minimum sj down to this (or to the
                              // mesh's minimum, if higher): with 0.2, the regularization
                              // could no longer raise the minimum it raised before (teapot)
  int untangle_rounds = 10;   // optimisation rounds over the vertices of quads below sj_floor
  double collapse_below = 0.05;  // a quad tangled or below this sj may go by a diagonal
                                 // collapse, kept when it raises the local minimum
  int work_per_quad = 1000;  // quad evaluations per quad of the input mesh after which only
                             // tangles (quads inverted or folded over T0) are still worked on:
                             // the dev models spend at most 470, a needle far thinner than
                             // the size, nearly all low, 24000
};

struct SmoothReport {
  int doublets_removed = 0;     // valence-2 interior vertices merged away
  int flat_boundary_fixed = 0;  // lone flat quads at curve vertices split (hexagon pattern)
  int moves_undone = 0;         // Laplacian moves rejected by the sj check
  int passes_reverted = 0;      // further passes that lowered the minimum sj
  int vertices_untangled = 0;   // optimisation moves accepted by the untangling step
  int edges_rotated = 0;        // quad pairs re-split along another hexagon diagonal
  int diagonals_collapsed = 0;  // tangled quads removed by merging two opposite corners
  int inner_splits = 0;         // quads still below sj_floor at the end split into five (an inner quad)
  int inverted_after = 0;       // quads still with sj <= 0 at the end
  long evaluations = 0;         // quads measured by the moves' searches (the unit of work_per_quad)
  double sj_min_before = 0, sj_min_after = 0;
};

// Smooths `quads` in place. With options.cleanup, doublets are merged and flat
// boundary quads split first; then each free vertex moves to the centre of its
// quad-edge neighbours and is projected back onto T0 (curve vertices onto
// their curve, corners fixed), a move being undone when it breaks the sj rule;
// last, with cleanup, the vertices of quads below sj_floor are optimised
// (fewer inverted quads around them, then a higher minimum sj), inverted quads
// that no move fixes have an edge rotated (their pair with a neighbour re-split
// along another hexagon diagonal), and the optimisation runs again; quads
// still tangled go by the collapse of a diagonal (a free corner merged into
// the opposite one) when that leaves their region less tangled; last, quads
// farther from T0 than fit_offset_rel (samples of their triangles, and T0
// vertices they cut off) have their vertices fitted closer, the minimum sj
// kept. sj is measured against T0's
// orientation, so a quad folded over the surface counts as inverted.
// Quads and T0 must share surface and curve ids. Throws InputError when a quad
// surface or curve has no counterpart in t0, or a face is not a quad. The
// result is compacted (lq::compact). `projector`, when given, is one built on
// this t0 (optimize/projection.hpp): a caller that also regularizes builds it
// once for both.
void smooth_quads(QuadModel& quads, const Model& t0, const SmoothOptions& options = {},
                  SmoothReport* report = nullptr, const T0Projector* projector = nullptr);

}  // namespace lq
