// Bipartite labeling and triangle pairing (paper, section 5 and Algorithm 3).
//
// Every vertex gets a label 0/1 such that no triangle is monochromatic; then
// every triangle has exactly one same-label edge, and removing all same-label
// edges pairs the triangles into quads: a perfect matching found in linear
// time, without any global matching. Curves alternate labels, so no curve edge
// is ever removed and every quad lies inside one surface.
#pragma once

#include "core/model.hpp"

namespace lq {

struct PairOptions {
  // Seed of the random labels given to interior vertices that have none.
  unsigned seed = 1;
  // Bound on the label-smoothing sweeps (section 5.1); each sweep is linear and
  // every flip lowers the number of monochromatic triangles, so few are needed.
  int max_smoothing_sweeps = 100;
  // Smoothing flips only the random labels by default: given labels (from the
  // cross-field guided point generation, section 5.2) are kept as they are.
  bool smooth_given_labels = false;
};

struct PairReport {
  bool curve_labels_kept = false;     // the given curve labels already alternated
  int curve_steiner_points = 0;       // splits that made odd curves even
  int fan_labels_adjusted = 0;        // random labels changed so no flat quad forms at a curve
  int fan_splits = 0;                 // fixed-label fan edges split for the same reason
  int random_labels = 0;              // interior vertices labeled at random
  int monochromatic_before = 0;       // triangles after the initial labeling
  int monochromatic_after_smoothing = 0;
  int smoothing_sweeps = 0;           // sweeps run, the last one without a flip
  int label_flips = 0;
  int steiner_points = 0;             // splits that removed monochromatic triangles, and fan splits
  int pair_splits = 0;                //   of them: shared edge of two adjacent ones
  int isolated_splits = 0;            //   of them: longest edge of an isolated one
  int triangles = 0;                  // triangles paired (after the splits)
  int quads = 0;
};

// Labels and splits `model` (a classified triangle model: every open boundary
// edge and every edge between two surfaces on a curve) so that no triangle is
// monochromatic, and returns the all-quad model of its same-label pairs, with
// its curves updated. Given labels (v:label 0/1) are kept on interior vertices;
// curve labels are kept when they alternate along every curve edge, otherwise
// every curve is made even and labeled by alternation from its corners.
// Throws InputError for an unclassified model or labels other than 0, 1, kNone.
QuadModel pair_triangles(Model& model, const PairOptions& options = {}, PairReport* report = nullptr);

}  // namespace lq
