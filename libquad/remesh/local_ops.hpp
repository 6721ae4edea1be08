// Local operations of the continuous remesher (paper, section 4.1): each one
// keeps the model a valid classified mesh. New faces take all face properties
// (f:surface and any other) of the face they were cut from; new edges get
// e:curve of the edge they were cut from, or none inside a face; new vertices
// are fresh model vertices (with one copy per sheet on a non-manifold curve).
// Deleted elements stay until lq::compact.
#pragma once

#include <array>
#include <functional>
#include <vector>

#include "core/model.hpp"

namespace lq {

// An open boundary edge or a curve edge: never swapped, split only by curve points.
inline bool is_feature_edge(const Model& model, EdgeHandle e) {
  return model.is_curve(e) || model.mesh.is_boundary(e);
}

// Whether a new edge a-b would join two model vertices that some other mesh
// edge already joins (a copy of a next to a copy of b, the edge a-b itself
// aside): across sheets OpenMesh cannot see it, and the surface written out
// would get a non-manifold edge (or a doubled triangle) that T0 did not have.
bool joined_elsewhere(const Model& model, VertexHandle a, VertexHandle b);

// Splits triangle f at the point with barycentric coordinates `bary` of its
// vertices in circulator order (1 -> 3 triangles). Returns the new vertex.
VertexHandle split_face_at(Model& model, FaceHandle f, const Vec3& bary);

// Splits the edge of h at from(h) + t (to(h) - from(h)), t in (0, 1), on every
// sheet when it is a curve edge shared by several sheets. Returns the new vertex
// on h's sheet.
VertexHandle split_edge_at(Model& model, HalfedgeHandle h, double t);

// How a vertex is allowed to move when it is removed.
enum class VertexRole {
  fixed,    // a corner, or a vertex where feature edges meet other than as one curve: never removed
  curve,    // on exactly one curve (or one open boundary): removed only along it
  surface,  // no feature edge around it (one copy): removed onto any neighbour
};
VertexRole vertex_role(const Model& model, VertexHandle v);

struct CollapseOptions {
  // Every triangle that changes keeps its normal within this many degrees of
  // its normal before: no flip, no sudden turn.
  double max_normal_change = 40.0;
  // ... and within this many degrees of its reference normal (the T0 normal
  // under it), so that turns cannot add up over many collapses. Only with a
  // reference (see collapse_vertex).
  double max_reference_angle = 50.0;
  // Two neighbouring triangles across a non-feature edge must keep their
  // normals within this many degrees, unless they were already further apart
  // (then they must not get worse): no fold.
  double max_fold_angle = 90.0;
  // A changed triangle has shape quality 4 sqrt(3) area / sum of squared edge
  // lengths (1 equilateral, 0 degenerate) at least this, or at least what it
  // had before.
  double min_quality = 0.01;
  // The removed vertex lies within this distance of the triangles that replace
  // it (0: no limit). An absolute length.
  double max_distance = 0;
};

// The reference normal (unit) of a face, or a zero vector for none.
using ReferenceNormal = std::function<Vec3(FaceHandle)>;

// Whether a triangle with these corner positions and vertices (after the
// operation) fits the reference surface (T0): close to it, not folded against it.
using ReferenceFit = std::function<bool(const std::array<Vec3, 3>& corner, const std::array<VertexHandle, 3>& vertex)>;

// A triangle as an operation would leave it.
struct NewTriangle {
  std::array<Vec3, 3> corner;
  std::array<VertexHandle, 3> vertex;
};

// One sheet's part of an operation, before it is made: the faces it replaces
// and the triangles it leaves in their place (a collapse keeps the handles of
// the faces that stay, a swap both).
struct LocalChange {
  std::vector<FaceHandle> before;  // a collapse: the whole fan of the removed vertex; a swap: its two faces
  std::vector<NewTriangle> after;
  VertexHandle removed;            // the vertex a collapse removes; invalid for a swap
};

// Whether a change fits the reference surface (T0) as a whole: its new
// triangles close to T0 and not folded against it, and what the replaced
// faces covered of T0 still close to the new ones.
using ChangeFit = std::function<bool(const LocalChange&)>;

// Removes v (with every copy on other sheets) by collapsing one of its edges
// onto a neighbour: any neighbour for a surface vertex, one of its two curve
// neighbours for a curve vertex (the same one on every sheet), never a fixed
// vertex. Each candidate must pass OpenMesh's topological test and the checks
// of `options` on every sheet; the one whose worst changed triangle has the
// best shape wins. With `fit`, every sheet's change must fit too: the
// removed vertex alone does not bound how far a coarse fan leaves a curved T0,
// and the T0 face a triangle was cut from need not be the one under it.
// Returns false (and changes nothing) when none passes.
bool collapse_vertex(Model& model, VertexHandle v, const CollapseOptions& options = {},
                     const ReferenceNormal& reference = {}, const ChangeFit& fit = {});

struct SwapCheck {
  // The two triangles after the swap keep their normals within this many
  // degrees of the mean normal before (the surface keeps its shape) ...
  double max_normal_change = 20.0;
  // ... and of their reference normals (only with a reference).
  double max_reference_angle = 50.0;
  double min_quality = 0.01;  // shape quality of both new triangles, as in CollapseOptions
};

// Whether the non-feature edge e can be swapped: topologically (OpenMesh's
// test, both triangles on one surface) and geometrically by `check`, and with
// `fit` the change fits the reference surface.
bool swap_ok(const Model& model, EdgeHandle e, const SwapCheck& check = {}, const ReferenceNormal& reference = {},
             const ChangeFit& fit = {});

}  // namespace lq
