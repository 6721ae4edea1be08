#include <algorithm>
#include <map>
#include <tuple>

#include "quality/quality.hpp"

namespace lq {
namespace {

// A halfedge of a face, by the model vertices it joins.
struct FaceSide {
  int from, to;
  HalfedgeHandle h;
  int lo() const { return std::min(from, to); }
  int hi() const { return std::max(from, to); }
};

bool same_edge(const FaceSide& x, const FaceSide& y) { return x.lo() == y.lo() && x.hi() == y.hi(); }

template <class Mesh>
std::vector<FaceSide> face_sides(const ModelT<Mesh>& model, const std::vector<FaceHandle>& faces) {
  std::vector<FaceSide> sides;
  for (FaceHandle f : faces)
    for (auto h : model.mesh.fh_range(f))
      sides.push_back({model.model_vertex(model.mesh.from_vertex_handle(h)),
                       model.model_vertex(model.mesh.to_vertex_handle(h)), h});
  std::sort(sides.begin(), sides.end(), [](const FaceSide& x, const FaceSide& y) {
    return std::make_tuple(x.lo(), x.hi(), x.from) < std::make_tuple(y.lo(), y.hi(), y.from);
  });
  return sides;
}

// Counts the cycles of boundary sides (ordered by their from vertex): each
// side is joined to the side that follows it when turning around its end
// through faces of the surface on its sheet. Where the surface goes on across
// sheets instead (a non-manifold curve inside the surface), which side follows
// is a matter of choice that would depend on vertex numbering: all sides
// leaving that model vertex are joined, so the count does not depend on it.
template <class Mesh>
int count_loops(const ModelT<Mesh>& model, int surface, const std::vector<FaceSide>& boundary,
                const std::vector<int>& boundary_index) {
  const auto& mesh = model.mesh;
  auto turn = [&](HalfedgeHandle h) {
    HalfedgeHandle g = mesh.next_halfedge_handle(h);
    const VertexHandle v = mesh.to_vertex_handle(h);
    for (std::size_t step = 0, n = mesh.valence(v); step <= n; ++step) {
      if (boundary_index[g.idx()] >= 0) return boundary_index[g.idx()];
      const HalfedgeHandle o = mesh.opposite_halfedge_handle(g);
      if (mesh.is_boundary(o) || model.surface(mesh.face_handle(o)) != surface) return -1;
      g = mesh.next_halfedge_handle(o);
    }
    return -1;
  };

  std::vector<int> parent(boundary.size());
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
  auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  int loops = static_cast<int>(boundary.size());
  auto join = [&](int a, int b) {
    a = find(a), b = find(b);
    if (a != b) parent[a] = b, --loops;
  };
  for (std::size_t i = 0; i < boundary.size(); ++i) {
    const int next = turn(boundary[i].h);
    if (next >= 0) {
      join(static_cast<int>(i), next);
      continue;
    }
    const int to = boundary[i].to;
    auto j = std::lower_bound(boundary.begin(), boundary.end(), to,
                              [](const FaceSide& s, int x) { return s.from < x; });
    for (; j != boundary.end() && j->from == to; ++j) join(static_cast<int>(i), static_cast<int>(j - boundary.begin()));
  }
  return loops;
}

}  // namespace

template <class Mesh>
std::vector<SurfaceTopology> surface_topology(const ModelT<Mesh>& model) {
  const auto& mesh = model.mesh;
  std::map<int, std::vector<FaceHandle>> faces_of;
  for (auto f : mesh.faces())
    if (!mesh.status(f).deleted()) faces_of[model.surface(f)].push_back(f);

  std::vector<int> boundary_index(mesh.n_halfedges(), -1);
  std::vector<SurfaceTopology> result;
  for (const auto& [surface, faces] : faces_of) {
    SurfaceTopology topology;
    topology.surface = surface;
    topology.faces = static_cast<int>(faces.size());

    std::vector<int> vertices;
    for (FaceHandle f : faces)
      for (auto v : mesh.fv_range(f)) vertices.push_back(model.model_vertex(v));
    std::sort(vertices.begin(), vertices.end());
    topology.vertices = static_cast<int>(std::unique(vertices.begin(), vertices.end()) - vertices.begin());

    const std::vector<FaceSide> sides = face_sides(model, faces);
    std::vector<FaceSide> boundary;
    for (std::size_t i = 0; i < sides.size();) {
      std::size_t j = i;
      while (j < sides.size() && same_edge(sides[i], sides[j])) ++j;
      ++topology.edges;
      if (j - i == 1) boundary.push_back(sides[i]);
      i = j;
    }
    std::sort(boundary.begin(), boundary.end(), [](const FaceSide& x, const FaceSide& y) { return x.from < y.from; });
    for (std::size_t i = 0; i < boundary.size(); ++i) boundary_index[boundary[i].h.idx()] = static_cast<int>(i);
    topology.boundary_loops = count_loops(model, surface, boundary, boundary_index);
    for (const FaceSide& s : boundary) boundary_index[s.h.idx()] = -1;
    result.push_back(topology);
  }
  return result;
}

template <class Mesh>
int count_nonmanifold_edges(const ModelT<Mesh>& model) {
  std::vector<FaceHandle> faces;
  for (auto f : model.mesh.faces())
    if (!model.mesh.status(f).deleted()) faces.push_back(f);
  const std::vector<FaceSide> sides = face_sides(model, faces);
  int count = 0;
  for (std::size_t i = 0; i < sides.size();) {
    std::size_t j = i;
    while (j < sides.size() && same_edge(sides[i], sides[j])) ++j;
    count += j - i >= 3;
    i = j;
  }
  return count;
}

template std::vector<SurfaceTopology> surface_topology(const Model&);
template std::vector<SurfaceTopology> surface_topology(const QuadModel&);
template int count_nonmanifold_edges(const Model&);
template int count_nonmanifold_edges(const QuadModel&);

}  // namespace lq
