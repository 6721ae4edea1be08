#include "core/model.hpp"

#include <algorithm>
#include <unordered_map>

#include "core/error.hpp"

namespace lq {
namespace {

// One feature edge per model edge (sheets share it), keyed by its two model vertices.
struct ModelEdge {
  int a, b, curve;
};

template <class Mesh>
std::vector<ModelEdge> unique_curve_edges(const ModelT<Mesh>& model) {
  std::vector<ModelEdge> edges;
  for (auto e : model.mesh.edges()) {
    if (e.deleted() || !model.is_curve(e)) continue;
    int a = model.model_vertex(e.v0()), b = model.model_vertex(e.v1());
    if (a > b) std::swap(a, b);
    edges.push_back({a, b, model.curve(e)});
  }
  std::sort(edges.begin(), edges.end(), [](const ModelEdge& x, const ModelEdge& y) {
    return std::tie(x.curve, x.a, x.b) < std::tie(y.curve, y.a, y.b);
  });
  edges.erase(std::unique(edges.begin(), edges.end(),
                          [](const ModelEdge& x, const ModelEdge& y) {
                            return x.curve == y.curve && x.a == y.a && x.b == y.b;
                          }),
              edges.end());
  return edges;
}

}  // namespace

template <class Mesh>
void update_curves(ModelT<Mesh>& model) {
  std::vector<ModelEdge> edges = unique_curve_edges(model);
  std::vector<char> is_corner(model.num_model_vertices, 0);
  for (auto v : model.mesh.vertices())
    if (!v.deleted() && model.is_corner(v)) is_corner[model.model_vertex(v)] = 1;

  int num_curves = 0;
  for (const ModelEdge& e : edges) num_curves = std::max(num_curves, e.curve + 1);
  model.curves.assign(num_curves, Curve{});

  for (std::size_t begin = 0; begin < edges.size();) {
    std::size_t end = begin;
    while (end < edges.size() && edges[end].curve == edges[begin].curve) ++end;
    // Adjacency of this curve's model vertices (a chain: at most 2 neighbours).
    std::unordered_map<int, std::vector<int>> adjacent;
    for (std::size_t i = begin; i < end; ++i) {
      adjacent[edges[i].a].push_back(edges[i].b);
      adjacent[edges[i].b].push_back(edges[i].a);
    }
    // Start at an open end, else at a corner, else (a loop) at the smallest id.
    int start = -1;
    for (const auto& [v, nbrs] : adjacent)
      if (nbrs.size() != 2 && (start < 0 || v < start)) start = v;
    if (start < 0)
      for (const auto& [v, nbrs] : adjacent)
        if (is_corner[v] && (start < 0 || v < start)) start = v;
    if (start < 0)
      for (const auto& [v, nbrs] : adjacent) start = start < 0 ? v : std::min(start, v);

    Curve& curve = model.curves[edges[begin].curve];
    curve.vertices.push_back(start);
    int prev = -1, current = start;
    const std::size_t num_edges = end - begin;
    for (std::size_t step = 0; step < num_edges; ++step) {
      const std::vector<int>& nbrs = adjacent[current];
      int next = -1;
      for (int n : nbrs)
        if (n != prev) { next = n; break; }
      // A two-edge loop has both neighbours equal: take it once more to close it.
      if (next < 0 && nbrs.size() == 2) next = nbrs[0];
      if (next < 0) break;
      curve.vertices.push_back(next);
      prev = current;
      current = next;
      if (current == start) break;
    }
    if (curve.num_edges() != num_edges)
      throw MeshingError("curve " + std::to_string(edges[begin].curve) +
                         " is not a simple chain of feature edges");
    begin = end;
  }
}

template <class Mesh>
std::vector<int> curve_edge_counts(const ModelT<Mesh>& model) {
  std::vector<int> counts;
  for (const ModelEdge& e : unique_curve_edges(model)) {
    if (e.curve >= static_cast<int>(counts.size())) counts.resize(e.curve + 1, 0);
    ++counts[e.curve];
  }
  return counts;
}

VertexHandle split_edge(Model& model, EdgeHandle e, const Vec3& p) {
  TriMesh& mesh = model.mesh;
  const VertexHandle a = mesh.from_vertex_handle(mesh.halfedge_handle(e, 0));
  const int mb = model.model_vertex(mesh.to_vertex_handle(mesh.halfedge_handle(e, 0)));

  // The same model edge on every sheet: edges between copies of a and copies of b.
  std::vector<EdgeHandle> sheets{e};
  model.for_each_copy(a, [&](VertexHandle ac) {
    for (auto h : mesh.voh_range(ac))
      if (model.model_vertex(h.to()) == mb && h.edge() != e) sheets.push_back(h.edge());
  });

  VertexHandle first;
  for (EdgeHandle se : sheets) {
    const int curve = model.curve(se);
    // Surfaces on both sides, keyed by the vertex opposite the edge.
    VertexHandle opposite[2];
    int surface[2] = {Model::kNone, Model::kNone};
    for (int i = 0; i < 2; ++i) {
      HalfedgeHandle h = mesh.halfedge_handle(se, i);
      if (mesh.is_boundary(h)) continue;
      opposite[i] = mesh.to_vertex_handle(mesh.next_halfedge_handle(h));
      surface[i] = model.surface(mesh.face_handle(h));
    }
    const VertexHandle ends[2] = {mesh.from_vertex_handle(mesh.halfedge_handle(se, 0)),
                                  mesh.to_vertex_handle(mesh.halfedge_handle(se, 0))};
    const VertexHandle v = first.is_valid() ? model.add_copy(first) : model.add_vertex(p);
    if (!first.is_valid()) first = v;
    mesh.split(se, v);
    for (auto h : mesh.voh_range(v)) {
      const VertexHandle to = h.to();
      mesh.property(model.e_curve, h.edge()) =
          (to == ends[0] || to == ends[1]) ? curve : Model::kNone;
      if (h.face().is_valid()) {
        // The face of h is (v, to, x): its side is the one whose opposite vertex it holds.
        const VertexHandle x = h.next().to();
        const bool side0 = (to == opposite[0] || x == opposite[0]);
        mesh.property(model.f_surface, h.face()) = side0 ? surface[0] : surface[1];
      }
    }
  }
  return first;
}

QuadModel make_poly_model(const Model& tri, const std::vector<std::vector<VertexHandle>>& faces) {
  QuadModel poly;
  const TriMesh& src = tri.mesh;
  std::vector<VertexHandle> map(src.n_vertices());
  for (auto v : src.vertices()) {
    if (v.deleted()) continue;
    VertexHandle nv = poly.mesh.add_vertex(src.point(v));
    map[v.idx()] = nv;
    poly.mesh.property(poly.v_model, nv) = tri.model_vertex(v);
    poly.mesh.property(poly.v_corner, nv) = tri.corner(v);
    poly.mesh.property(poly.v_label, nv) = tri.label(v);
  }
  for (auto v : src.vertices())
    if (!v.deleted()) poly.mesh.property(poly.v_next_copy, map[v.idx()]) = map[tri.next_copy(v).idx()];
  poly.num_model_vertices = tri.num_model_vertices;
  poly.num_surfaces = tri.num_surfaces;
  poly.classified = tri.classified;
  poly.surface_names = tri.surface_names;

  std::vector<VertexHandle> corners;
  for (const auto& face : faces) {
    corners.clear();
    for (VertexHandle v : face) corners.push_back(map[v.idx()]);
    // The surface of a polygon is the surface of the triangles around its first edge.
    const HalfedgeHandle h = src.find_halfedge(face[0], face[1]);
    const int surface = h.is_valid() && !src.is_boundary(h) ? tri.surface(src.face_handle(h))
                                                             : tri.surface(*src.vf_range(face[0]).begin());
    FaceHandle f = poly.mesh.add_face(corners);
    if (!f.is_valid()) throw MeshingError("make_poly_model: polygon does not fit the mesh");
    poly.mesh.property(poly.f_surface, f) = surface;
  }
  std::vector<VertexHandle> back(poly.mesh.n_vertices());
  for (auto v : src.vertices())
    if (!v.deleted()) back[map[v.idx()].idx()] = v;
  for (auto e : poly.mesh.edges()) {
    const HalfedgeHandle h = src.find_halfedge(back[e.v0().idx()], back[e.v1().idx()]);
    poly.mesh.property(poly.e_curve, e) = h.is_valid() ? tri.curve(h) : QuadModel::kNone;
  }
  return poly;
}

template <class Mesh>
void compact(ModelT<Mesh>& model) {
  model.mesh.garbage_collection();
  std::vector<int> remap(model.num_model_vertices, -1);
  int next = 0;
  for (auto v : model.mesh.vertices()) {
    int& m = remap[model.model_vertex(v)];
    if (m < 0) m = next++;
  }
  for (auto v : model.mesh.vertices()) model.mesh.property(model.v_model, v) = remap[model.model_vertex(v)];
  model.num_model_vertices = next;
  for (Curve& c : model.curves)
    for (int& v : c.vertices) v = remap[v];
  // Garbage collection renumbers vertices: relink the copy lists by model vertex.
  std::vector<VertexHandle> last(next);
  std::vector<VertexHandle> first(next);
  for (auto v : model.mesh.vertices()) {
    const int m = model.model_vertex(v);
    if (last[m].is_valid()) model.mesh.property(model.v_next_copy, last[m]) = v;
    else first[m] = v;
    last[m] = v;
  }
  for (int m = 0; m < next; ++m) model.mesh.property(model.v_next_copy, last[m]) = first[m];
}

template void update_curves(Model&);
template void update_curves(QuadModel&);
template std::vector<int> curve_edge_counts(const Model&);
template std::vector<int> curve_edge_counts(const QuadModel&);
template void compact(Model&);
template void compact(QuadModel&);

}  // namespace lq
