// Curve edges of T0 by their model vertices (internal to libquad/points): the
// curve table names model vertices, a point names one mesh edge. A model edge
// of a non-manifold curve has one mesh edge per sheet; the canonical one, that
// points and records use, is the one of lowest index.
#pragma once

#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "core/model.hpp"
#include "core/soup.hpp"

namespace lq::points_detail {

class CurveEdges {
 public:
  explicit CurveEdges(const Model& model) : representative_(model.num_model_vertices) {
    const TriMesh& mesh = model.mesh;
    for (auto v : mesh.vertices())
      if (!v.deleted() && !representative_.at(model.model_vertex(v)).is_valid())
        representative_[model.model_vertex(v)] = v;
    for (auto e : mesh.edges()) {
      if (e.deleted() || !model.is_curve(e)) continue;
      const int a = model.model_vertex(e.v0()), b = model.model_vertex(e.v1());
      edges_[edge_key(a, b)].push_back(e);  // edges() runs in index order: the first is the lowest
    }
  }

  // Every mesh edge (one per sheet) of the model edge {a, b}; empty when none.
  const std::vector<EdgeHandle>& sheets(int a, int b) const {
    static const std::vector<EdgeHandle> none;
    const auto it = edges_.find(edge_key(a, b));
    return it == edges_.end() ? none : it->second;
  }
  EdgeHandle canonical(int a, int b) const {
    const std::vector<EdgeHandle>& e = sheets(a, b);
    return e.empty() ? EdgeHandle() : e.front();
  }
  // The first copy of model vertex m.
  VertexHandle representative(int m) const { return representative_.at(m); }

 private:
  std::vector<VertexHandle> representative_;
  std::unordered_map<std::uint64_t, std::vector<EdgeHandle>> edges_;
};

}  // namespace lq::points_detail
