// The classified model: a mesh plus named properties (DESIGN.md, "The model").
//
// Non-manifold curves: a halfedge mesh cannot hold an edge with three or more
// faces, so every surface sheet is kept manifold by duplicating the vertices
// where sheets meet. Each copy knows its *model vertex* (one id per geometric
// point) and the next copy of the same model vertex (a circular list; a vertex
// with one copy points to itself). Operations on curves act on all copies.
#pragma once

#include <string>
#include <vector>

#include "core/mesh.hpp"

namespace lq {

// A feature curve: an ordered chain of model vertices between two corners.
// A closed curve has front() == back(); a loop without any corner too.
struct Curve {
  std::vector<int> vertices;  // model vertex ids
  bool closed() const { return vertices.size() > 2 && vertices.front() == vertices.back(); }
  std::size_t num_edges() const { return vertices.empty() ? 0 : vertices.size() - 1; }
};

template <class Mesh>
class ModelT {
 public:
  static constexpr int kNone = -1;

  Mesh mesh;
  OpenMesh::FPropHandleT<int> f_surface;     // "f:surface"  surface id >= 0
  OpenMesh::EPropHandleT<int> e_curve;       // "e:curve"    curve id or kNone
  OpenMesh::VPropHandleT<int> v_model;       // "v:model"    model vertex id
  OpenMesh::VPropHandleT<VertexHandle> v_next_copy;  // "v:next_copy"
  OpenMesh::VPropHandleT<int> v_corner;      // "v:corner"   corner id or kNone
  OpenMesh::VPropHandleT<int> v_label;       // "v:label"    bipartite label 0/1 or kNone

  int num_model_vertices = 0;
  int num_surfaces = 0;
  bool classified = false;                 // surfaces, curves and corners are final
  std::vector<std::string> surface_names;  // optional, index = surface id
  std::vector<Curve> curves;               // derived from e:curve by update_curves()
  // Sidecar records of the field and point stages, by file vertex number: they
  // ride along unchanged, and a stage that renumbers vertices clears them.
  std::vector<std::string> stage_records;

  ModelT() {
    mesh.add_property(f_surface, "f:surface");
    mesh.add_property(e_curve, "e:curve");
    mesh.add_property(v_model, "v:model");
    mesh.add_property(v_next_copy, "v:next_copy");
    mesh.add_property(v_corner, "v:corner");
    mesh.add_property(v_label, "v:label");
  }

  int surface(FaceHandle f) const { return mesh.property(f_surface, f); }
  int curve(EdgeHandle e) const { return mesh.property(e_curve, e); }
  int curve(HalfedgeHandle h) const { return curve(mesh.edge_handle(h)); }
  bool is_curve(EdgeHandle e) const { return curve(e) != kNone; }
  int model_vertex(VertexHandle v) const { return mesh.property(v_model, v); }
  VertexHandle next_copy(VertexHandle v) const { return mesh.property(v_next_copy, v); }
  bool has_copies(VertexHandle v) const { return next_copy(v) != v; }
  int corner(VertexHandle v) const { return mesh.property(v_corner, v); }
  bool is_corner(VertexHandle v) const { return corner(v) != kNone; }
  int label(VertexHandle v) const { return mesh.property(v_label, v); }

  // Calls f(copy) for v and every other copy of its model vertex.
  template <class F>
  void for_each_copy(VertexHandle v, F&& f) const {
    VertexHandle c = v;
    do {
      f(c);
      c = next_copy(c);
    } while (c != v);
  }

  // Vertex properties that are per model vertex are set on all copies at once.
  void set_corner(VertexHandle v, int id) {
    for_each_copy(v, [&](VertexHandle c) { mesh.property(v_corner, c) = id; });
  }
  void set_label(VertexHandle v, int l) {
    for_each_copy(v, [&](VertexHandle c) { mesh.property(v_label, c) = l; });
  }
  void set_point(VertexHandle v, const Vec3& p) {
    for_each_copy(v, [&](VertexHandle c) { mesh.set_point(c, p); });
  }

  // A new vertex that is its own model vertex (no copies yet).
  VertexHandle add_vertex(const Vec3& p) {
    VertexHandle v = mesh.add_vertex(p);
    mesh.property(v_model, v) = num_model_vertices++;
    mesh.property(v_next_copy, v) = v;
    mesh.property(v_corner, v) = kNone;
    mesh.property(v_label, v) = kNone;
    return v;
  }
  // A new copy of the model vertex of `of`, linked into its copy list.
  VertexHandle add_copy(VertexHandle of) {
    const Vec3 p = mesh.point(of);  // a copy: add_vertex may reallocate the points
    VertexHandle v = mesh.add_vertex(p);
    mesh.property(v_model, v) = model_vertex(of);
    mesh.property(v_corner, v) = corner(of);
    mesh.property(v_label, v) = label(of);
    mesh.property(v_next_copy, v) = next_copy(of);
    mesh.property(v_next_copy, of) = v;
    return v;
  }
};

using Model = ModelT<TriMesh>;
using QuadModel = ModelT<PolyMesh>;

// Rebuilds model.curves from the e:curve and v:corner properties: one chain of
// model vertices per curve id, started at a corner when the curve has one.
template <class Mesh>
void update_curves(ModelT<Mesh>& model);

// Number of feature edges of a curve counted once (not per sheet).
template <class Mesh>
std::vector<int> curve_edge_counts(const ModelT<Mesh>& model);

// Splits edge e at point p, on every sheet when e lies on a curve shared by
// several sheets, keeping surface and curve properties. Returns the new vertex
// on e's own sheet; the other sheets hold copies of it.
VertexHandle split_edge(Model& model, EdgeHandle e, const Vec3& p);

// The all-quad (or polygonal) model with the same properties as a triangle
// model: faces given as vertex lists of `tri`.
QuadModel make_poly_model(const Model& tri, const std::vector<std::vector<VertexHandle>>& faces);

// Removes deleted elements and renumbers model vertices 0..n-1 in order.
template <class Mesh>
void compact(ModelT<Mesh>& model);

}  // namespace lq
