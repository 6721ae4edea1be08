// Classification: surfaces, feature curves and corners of a model.
#pragma once

#include "core/model.hpp"

namespace lq {

struct ClassifyOptions {
  double angle = 40.0;  // feature dihedral threshold, degrees (between face normals)
  double corner_angle = 60.0;  // a curve vertex where the curve turns by more than this is a corner
  bool use_input_surfaces = true;  // keep input surface ids (tags, groups, colors) when present
  // With input surfaces and input curves, also mark dihedral features inside a
  // tagged surface. Off by default: CAD tags come with their curves (MSH
  // lines), and a fillet or a coarsely meshed cylinder would otherwise get
  // spurious curves. Tags without any input curve (OBJ groups, materials) say
  // where surfaces are, not where creases are: they always get dihedral features.
  // Creases found inside a tag split it into regions, as in an untagged mesh.
  bool detect_angle_features_in_tagged_surfaces = false;
  // A chain of angle creases inside one surface (separating no two surfaces)
  // stays a curve only when its length-weighted mean dihedral angle reaches
  // this (degrees): softer ones are the facets of a coarsely sampled curved
  // region. At most `angle` (the default): every crease stays. 60 frees the
  // organic models (spot: 38 curves -> 3, sj_min 0.070 -> 0.269) but lets the
  // quads cut the facets of coarse CAD cylinders (docs/algorithms/classify.md).
  double inner_crease_angle = 0.0;
  // A vertex off every curve is a corner when it is the tip of a cone: its
  // angle defect (360 degrees minus the angles of its faces) exceeds
  // cone_defect and it lies farther than cone_height_rel times the bounding-box
  // diagonal from the plane of its link (the default point spacing).
  double cone_defect = 8.0;
  double cone_height_rel = 0.01;
};

struct ClassifyReport {
  int surfaces = 0, curves = 0, corners = 0;
  int nonmanifold_edges = 0;  // model edges with 3+ faces (counted once)
  int boundary_loops = 0;     // open boundary cycles
  int feature_edges = 0;      // model edges on curves (counted once)
  int loops = 0;              // closed curves without any corner
  int cone_corners = 0;       // corners at cone tips off every curve
  bool input_surfaces = false;  // surface ids came from the input tags
};

// Sets f:surface (0..n-1), e:curve (curve id or kNone), v:corner, num_surfaces,
// and model.curves. Feature edges: surface boundaries, dihedral angle above
// options.angle (see detect_angle_features_in_tagged_surfaces), open boundary
// edges, non-manifold edges, and edges already marked with e:curve != kNone
// (user curves, MSH lines). Edges where sheets meet (several mesh edges for
// one model edge) are always feature edges, so that every sheet boundary is a
// curve. Cone tips off every curve are corners of no curve. Input curves and
// corners are kept: a curve also ends where the input curve id changes, so
// classifying a classified model again changes nothing. Sets model.classified.
// See docs/algorithms/classify.md.
ClassifyReport classify(Model& model, const ClassifyOptions& options = {});

}  // namespace lq
