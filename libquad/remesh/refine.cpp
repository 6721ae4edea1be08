#include "remesh/refine.hpp"

#include <algorithm>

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

}  // namespace lq
