// Edge swaps that make a triangulation closer to Delaunay inside each surface:
// better-shaped triangles pair into better quads.
#pragma once

#include "core/model.hpp"
#include "remesh/local_ops.hpp"

namespace lq {

struct FlipOptions {
  // Only swap where the two triangles are nearly coplanar (normals within this
  // many degrees), so that the surface keeps its shape.
  double max_normal_angle = 10.0;
  // Each edge is swapped at most this many times: a bound, not a tuning knob.
  int max_flips_per_edge = 4;
};

// Swaps non-curve edges whose opposite angles sum to more than 180 degrees,
// with `fit` only where both new triangles fit the reference surface.
// Never swaps a curve edge; returns the number of swaps.
int delaunay_flips(Model& model, const FlipOptions& options = {}, const ReferenceFit& fit = {});

}  // namespace lq
