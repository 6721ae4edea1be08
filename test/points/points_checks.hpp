// Properties every point set must have (issue 5, "Done when"), checked
// independently of the generator: on T0, inside its surface, even curves,
// corners as points, the exclusion property.
#pragma once

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "classify/classify.hpp"
#include "core/build.hpp"
#include "points/points.hpp"

namespace lq::test {

inline Model classified(const MeshSoup& soup) {
  Model model = build_model<TriMesh>(soup);
  classify(model);
  compact(model);
  return model;
}

// The surfaces a point belongs to: its own, or those around its curve edge
// (every sheet) or corner.
inline std::vector<int> surfaces_of(const Model& model, const GeneratedPoint& p) {
  const TriMesh& mesh = model.mesh;
  std::vector<int> s;
  auto add = [&](FaceHandle f) {
    if (f.is_valid() && std::find(s.begin(), s.end(), model.surface(f)) == s.end()) s.push_back(model.surface(f));
  };
  if (p.kind == PointKind::surface) {
    add(p.face);
  } else if (p.kind == PointKind::corner) {
    model.for_each_copy(p.vertex, [&](VertexHandle c) {
      for (auto f : mesh.vf_range(c)) add(f);
    });
  } else {
    const HalfedgeHandle h = mesh.halfedge_handle(p.edge, 0);
    const int to = model.model_vertex(mesh.to_vertex_handle(h));
    model.for_each_copy(mesh.from_vertex_handle(h), [&](VertexHandle c) {
      for (auto out : mesh.voh_range(c))
        if (model.model_vertex(out.to()) == to) add(out.face()), add(out.opp().face());
    });
  }
  return s;
}

// Every point on T0 where its parent element says, within tol; surface
// points inside their own surface; labels 0/1; parents earlier.
inline void check_on_t0(const Model& model, const PointSet& set, double tol) {
  const TriMesh& mesh = model.mesh;
  int bad = 0;
  for (std::size_t i = 0; i < set.points.size(); ++i) {
    const GeneratedPoint& p = set.points[i];
    bad += p.label == 0 || p.label == 1 ? 0 : 1;
    if (static_cast<int>(i) < set.num_curve_points) {
      bad += p.kind == PointKind::surface ? 1 : 0;
    } else {
      bad += p.kind == PointKind::surface ? 0 : 1;
    }
    if (p.kind == PointKind::corner) {
      bad += model.is_corner(p.vertex) && (mesh.point(p.vertex) - p.position).norm() <= tol ? 0 : 1;
    } else if (p.kind == PointKind::curve) {
      const HalfedgeHandle h = mesh.halfedge_handle(p.edge, 0);
      const Vec3 a = mesh.point(mesh.from_vertex_handle(h)), b = mesh.point(mesh.to_vertex_handle(h));
      bad += model.is_curve(p.edge) && model.curve(p.edge) == p.curve && p.t > 0 && p.t < 1 &&
                     (a + p.t * (b - a) - p.position).norm() <= tol
                 ? 0
                 : 1;
    } else {
      Vec3 x(0, 0, 0);
      int k = 0;
      for (auto v : mesh.fv_range(p.face)) x += p.bary[k++] * mesh.point(v);
      const bool inside = p.bary[0] >= 0 && p.bary[1] >= 0 && p.bary[2] >= 0 &&
                          std::fabs(p.bary[0] + p.bary[1] + p.bary[2] - 1) < 1e-12;
      const bool seed = p.parent == -1 && p.label == 0;
      bad += inside && (x - p.position).norm() <= tol && p.surface == model.surface(p.face) &&
                     (seed || (p.parent >= 0 && p.parent < static_cast<int>(i) &&
                               p.label == 1 - set.points[p.parent].label))
                 ? 0
                 : 1;
    }
  }
  CHECK(bad == 0);
}

// Every curve cut into an even number (>= 2) of segments, every corner a point.
inline void check_curves_and_corners(const Model& model, const PointSet& set) {
  std::vector<int> on_curve(model.curves.size(), 0);
  std::vector<char> corner_point(model.num_model_vertices, 0);
  for (const GeneratedPoint& p : set.points) {
    if (p.kind == PointKind::curve) ++on_curve.at(p.curve);
    if (p.kind == PointKind::corner) corner_point.at(model.model_vertex(p.vertex)) = 1;
  }
  int odd = 0, missing = 0;
  for (std::size_t c = 0; c < model.curves.size(); ++c) {
    const Curve& curve = model.curves[c];
    if (curve.vertices.size() < 2) continue;
    bool corner_start = false;
    for (auto v : model.mesh.vertices())
      if (model.model_vertex(v) == curve.vertices.front()) corner_start = model.is_corner(v);
    const int segments = curve.closed() && !corner_start ? on_curve[c] : on_curve[c] + 1;
    odd += segments >= 2 && segments % 2 == 0 ? 0 : 1;
  }
  for (auto v : model.mesh.vertices()) missing += model.is_corner(v) && !corner_point[model.model_vertex(v)] ? 1 : 0;
  CHECK(odd == 0);
  CHECK(missing == 0);
}

// No point of a surface within alpha h(q) of a later surface point q of that
// surface, in the L-infinity norm of q's frame (cross, normal), which is the
// order the front accepted them in. Returns the number of pairs checked.
inline long long check_exclusion(const Model& model, const CrossField& cross, const SizeField& size,
                                 const PointSet& set, double alpha) {
  struct Entry {
    double x;
    int point;
    int surface;
  };
  std::vector<Entry> entries;
  double reach = 0;
  for (std::size_t i = 0; i < set.points.size(); ++i) {
    for (int s : surfaces_of(model, set.points[i]))
      entries.push_back({set.points[i].position[0], static_cast<int>(i), s});
    if (set.points[i].kind == PointKind::surface)
      reach = std::max(reach, alpha * size.size_at(set.points[i].face, set.points[i].bary));
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) { return a.x < b.x; });
  long long pairs = 0, violations = 0;
  for (std::size_t j = 0; j < entries.size(); ++j) {
    const GeneratedPoint& q = set.points[entries[j].point];
    if (q.kind != PointKind::surface || entries[j].surface != q.surface) continue;
    const Cross c = cross.cross_at(q.face, q.bary);
    const Vec3 n = model.mesh.calc_face_normal(q.face);
    const double r = alpha * size.size_at(q.face, q.bary);
    // The frame's cube of half side r lies within r sqrt(3) in x.
    auto check = [&](const Entry& e) {
      if (e.surface != q.surface || e.point >= entries[j].point) return;
      ++pairs;
      const Vec3 d = set.points[e.point].position - q.position;
      if (std::fabs(OpenMesh::dot(d, c.first)) < r && std::fabs(OpenMesh::dot(d, c.second)) < r &&
          std::fabs(OpenMesh::dot(d, n)) < r)
        ++violations;
    };
    for (std::size_t i = j; i-- > 0 && entries[j].x - entries[i].x <= 2 * reach;) check(entries[i]);
    for (std::size_t i = j + 1; i < entries.size() && entries[i].x - entries[j].x <= 2 * reach; ++i) check(entries[i]);
  }
  CHECK(violations == 0);
  return pairs;
}

}  // namespace lq::test
