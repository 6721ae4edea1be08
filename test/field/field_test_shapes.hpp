// Shapes of the field tests, classified the way lq::classify would do it for
// tagged shapes (the field module does not link the classify stage).
#pragma once

#include <map>
#include <utility>

#include "core/build.hpp"
#include "core/model.hpp"

namespace lq::test {

inline Model build(const MeshSoup& soup) { return build_model<TriMesh>(soup); }

// Curves between surfaces and along the boundary: one curve id per pair of
// surfaces (or surface and outside), corners where three or more curve edges
// meet, and model.curves rebuilt.
inline void mark_surface_boundaries(Model& model) {
  constexpr int kOutside = -2;  // not a surface id, nor kNone of an untagged shape
  TriMesh& mesh = model.mesh;
  std::map<std::pair<int, int>, int> curve_of;
  for (auto e : mesh.edges()) {
    const int a = e.h0().is_boundary() ? kOutside : model.surface(e.h0().face());
    const int b = e.h1().is_boundary() ? kOutside : model.surface(e.h1().face());
    if (a == b) continue;
    const auto key = std::minmax(a, b);
    const auto it = curve_of.emplace(key, static_cast<int>(curve_of.size())).first;
    mesh.property(model.e_curve, e) = it->second;
  }
  int corners = 0;
  for (auto v : mesh.vertices()) {
    int count = 0;
    for (auto e : mesh.ve_range(v)) count += model.is_curve(e) || mesh.is_boundary(e) ? 1 : 0;
    if (count >= 3 && !model.is_corner(v)) model.set_corner(v, corners++);
  }
  update_curves(model);
}

}  // namespace lq::test
