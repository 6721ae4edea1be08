// Uniform refinement by edge splits: the density control used while the
// continuous remesher is not in front of pairing, and a local operation it reuses.
#pragma once

#include "core/model.hpp"

namespace lq {

struct RefineOptions {
  double max_edge_length = 0;  // split every edge longer than this (0: nothing to do)
  int max_passes = 64;         // each pass at least halves the longest edge: a bound, not a tuning knob
};

// Splits edges longer than max_edge_length at their midpoints, longest first,
// on every sheet of a non-manifold curve, until none is left. Returns the
// number of vertices added.
int refine_uniformly(Model& model, const RefineOptions& options);

// Needles: a vertex of index first_vertex or above (those a refinement
// added) with an edge shorter than min_edge_length is removed by a collapse
// (collapse_vertex and its checks, the removed vertex within max_distance of
// what replaces it), one pass over the vertices. Splits of nearly parallel
// long edges of T0 crowd their midpoints. Returns the vertices removed.
int collapse_short_edges(Model& model, double min_edge_length, double max_distance, int first_vertex);

// A triangle (a, m, b) whose two edges at m are curve edges, with a wide angle
// at m, would pair into a quad that is flat at m: splits its third edge, so
// that m gets an interior edge. Returns the number of splits.
int split_curve_ears(Model& model, double min_angle_degrees = 120.0);

}  // namespace lq
