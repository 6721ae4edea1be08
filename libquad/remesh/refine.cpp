#include "remesh/refine.hpp"

#include <algorithm>
#include <cmath>

#include "remesh/local_ops.hpp"

namespace lq {

int refine_uniformly(Model& model, const RefineOptions& options) {
  if (options.max_edge_length <= 0) return 0;
  TriMesh& mesh = model.mesh;
  const double limit2 = options.max_edge_length * options.max_edge_length;
  int added = 0;
  std::vector<std::pair<double, EdgeHandle>> long_edges;
  for (int pass = 0; pass < options.max_passes; ++pass) {
    long_edges.clear();
    for (auto e : mesh.edges())
      if (!e.deleted() && mesh.calc_edge_sqr_length(e) > limit2) long_edges.push_back({mesh.calc_edge_sqr_length(e), e});
    if (long_edges.empty()) break;
    // Longest first: splitting an edge creates shorter ones, never longer ones.
    std::sort(long_edges.begin(), long_edges.end(),
              [](const auto& a, const auto& b) { return a.first > b.first || (a.first == b.first && a.second < b.second); });
    for (const auto& [length2, e] : long_edges) {
      // A sheet-twin of an edge split earlier in this pass is already shorter.
      if (mesh.calc_edge_sqr_length(e) != length2) continue;
      split_edge(model, e, mesh.calc_edge_midpoint(e));
      ++added;
    }
  }
  return added;
}

int collapse_short_edges(Model& model, double min_edge_length, double max_distance, int first_vertex) {
  TriMesh& mesh = model.mesh;
  const double limit2 = min_edge_length * min_edge_length;
  CollapseOptions options;
  options.max_distance = max_distance;
  int removed = 0;
  const int end = static_cast<int>(mesh.n_vertices());  // a collapse adds no vertex
  for (int i = std::max(first_vertex, 0); i < end; ++i) {
    const VertexHandle v(i);
    if (mesh.status(v).deleted() || vertex_role(model, v) == VertexRole::fixed) continue;
    bool short_edge = false;
    for (auto h : mesh.voh_range(v)) short_edge = short_edge || mesh.calc_edge_sqr_length(h) < limit2;
    if (short_edge && collapse_vertex(model, v, options)) ++removed;
  }
  return removed;
}

int split_curve_ears(Model& model, double min_angle_degrees) {
  TriMesh& mesh = model.mesh;
  const double min_cos = std::cos(min_angle_degrees * M_PI / 180.0);
  std::vector<EdgeHandle> ears;
  for (auto f : mesh.faces()) {
    for (auto h : mesh.fh_range(f)) {
      // h = (a -> m), next = (m -> b): m is the apex, (b, a) the third edge.
      const HalfedgeHandle next = mesh.next_halfedge_handle(h);
      const EdgeHandle third = mesh.edge_handle(mesh.next_halfedge_handle(next));
      if (!model.is_curve(mesh.edge_handle(h)) || !model.is_curve(mesh.edge_handle(next)) ||
          model.is_curve(third) || mesh.is_boundary(third))
        continue;
      const Vec3 m = mesh.point(mesh.to_vertex_handle(h));
      const Vec3 u = (mesh.point(mesh.from_vertex_handle(h)) - m).normalize_cond();
      const Vec3 v = (mesh.point(mesh.to_vertex_handle(next)) - m).normalize_cond();
      if ((u | v) < min_cos) ears.push_back(third);
    }
  }
  std::sort(ears.begin(), ears.end());
  ears.erase(std::unique(ears.begin(), ears.end()), ears.end());
  for (EdgeHandle e : ears) split_edge(model, e, mesh.calc_edge_midpoint(e));
  return static_cast<int>(ears.size());
}

}  // namespace lq
