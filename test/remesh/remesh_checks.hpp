// Shared by the remesh tests: point sets built on T0 from positions, and the
// properties every T1 must have.
#pragma once

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <vector>

#include "classify/classify.hpp"
#include "core/build.hpp"
#include "points/points.hpp"
#include "quality/quality.hpp"
#include "quality/triangle_tree.hpp"
#include "remesh/remesh.hpp"
#include "test_support.hpp"

namespace lq::remesh_test {

using lq::testing::sheets_per_curve;

inline Model classified(const MeshSoup& soup) {
  Model model = build_model<TriMesh>(soup);
  classify(model);
  return model;
}

// The point of T0 at `position` (projected onto T0 first): a corner point on
// a corner, a curve point on a curve edge, a surface point elsewhere.
inline GeneratedPoint point_on(const Model& t0, const Vec3& position, int label) {
  const TriMesh& mesh = t0.mesh;
  const double tol = 1e-9 * bbox_diagonal(mesh);
  GeneratedPoint p;
  p.label = label;
  FaceHandle best;
  Vec3 closest;
  double best_d = 1e300;
  for (auto f : mesh.faces()) {
    Vec3 c[3];
    int k = 0;
    for (auto u : mesh.fv_range(f)) c[k++] = mesh.point(u);
    const Vec3 q = closest_point_on_triangle(position, c[0], c[1], c[2]);
    if ((q - position).norm() < best_d - tol) best_d = (q - position).norm(), best = f, closest = q;
  }
  p.position = closest;
  for (auto v : mesh.vertices())
    if (t0.is_corner(v) && (mesh.point(v) - closest).norm() < tol) {
      p.kind = PointKind::corner;
      p.vertex = v;
      return p;
    }
  for (auto e : mesh.edges()) {
    if (!t0.is_curve(e)) continue;
    const auto h = mesh.halfedge_handle(e, 0);
    const Vec3 a = mesh.point(mesh.from_vertex_handle(h)), b = mesh.point(mesh.to_vertex_handle(h));
    const double t = ((closest - a) | (b - a)) / (b - a).sqrnorm();
    if (t > 0 && t < 1 && (a + t * (b - a) - closest).norm() < tol) {
      p.kind = PointKind::curve;
      p.edge = e;
      p.t = t;
      p.curve = t0.curve(e);
      return p;
    }
  }
  p.kind = PointKind::surface;
  p.face = best;
  p.surface = t0.surface(best);
  Vec3 c[3];
  int k = 0;
  for (auto u : mesh.fv_range(best)) c[k++] = mesh.point(u);
  const Vec3 n = (c[1] - c[0]) % (c[2] - c[0]);
  const double la = (((c[2] - c[1]) % (closest - c[1])) | n) / n.sqrnorm();
  const double lb = (((c[0] - c[2]) % (closest - c[2])) | n) / n.sqrnorm();
  p.bary = Vec3(la, lb, 1 - la - lb);
  return p;
}

// Points in contract order: corners and curve points first.
inline PointSet point_set(const Model& t0, const std::vector<std::pair<Vec3, int>>& positions) {
  PointSet set;
  std::vector<GeneratedPoint> surface;
  for (const auto& [x, label] : positions) {
    GeneratedPoint p = point_on(t0, x, label);
    (p.kind == PointKind::surface ? surface : set.points).push_back(p);
  }
  set.num_curve_points = static_cast<int>(set.points.size());
  set.points.insert(set.points.end(), surface.begin(), surface.end());
  return set;
}

// Fraction of triangles with an angle within 90 +- tolerance degrees.
inline double right_angled_fraction(const TriMesh& mesh, double tolerance = 15) {
  int right = 0, total = 0;
  for (auto f : mesh.faces()) {
    Vec3 c[3];
    int k = 0;
    for (auto u : mesh.fv_range(f)) c[k++] = mesh.point(u);
    bool has = false;
    for (int i = 0; i < 3; ++i) {
      const Vec3 u = c[(i + 1) % 3] - c[i], v = c[(i + 2) % 3] - c[i];
      const double angle = std::atan2((u % v).norm(), u | v) * 180 / M_PI;
      has = has || std::abs(angle - 90) <= tolerance;
    }
    right += has ? 1 : 0;
    ++total;
  }
  return total ? double(right) / total : 0;
}

// Triangles of t1 folded against T0: normal more than 60 degrees from the
// normal of the T0 face nearest to the triangle's centroid. Where the centroid
// lies on several T0 faces at once (a defective model's sheets lying on each
// other with opposite normals, bad_c3d_beetle), the tree's pick among them is
// arbitrary: such a triangle is folded only against every one of them.
inline int folded_triangles(const TriMesh& t0, const TriMesh& t1) {
  const TriangleTree tree(t0);
  const double cos_bound = std::cos(60 * M_PI / 180);
  const double on_t0 = 1e-9 * bbox_diagonal(t0);
  int folded = 0;
  for (auto f : t1.faces()) {
    const Vec3 centroid = t1.calc_face_centroid(f);
    const Vec3 normal = t1.calc_face_normal(f);
    const auto hit = tree.closest(centroid);
    if ((normal | t0.calc_face_normal(hit.face)) >= cos_bound) continue;
    bool agrees = false;
    if (hit.distance <= on_t0)
      for (auto g : t0.faces()) {
        if ((normal | t0.calc_face_normal(g)) < cos_bound) continue;
        Vec3 c[3];
        int k = 0;
        for (auto u : t0.fv_range(g)) c[k++] = t0.point(u);
        if ((closest_point_on_triangle(centroid, c[0], c[1], c[2]) - centroid).norm() <= on_t0) {
          agrees = true;
          break;
        }
      }
    folded += agrees ? 0 : 1;
  }
  return folded;
}

struct Expectations {
  bool all_removed = true;        // every original vertex goes
  double min_removed = 1.0;       // else at least this fraction
  double min_right_angled = 0.8;  // triangles with an angle within 90 +- 15 degrees
};

// T1 against T0: every point a vertex, topology per surface, curves, corners,
// non-manifold edges and the sheets along every curve kept, labels set, no
// fold against T0, Hausdorff distance below 0.2% of the diagonal, parents on T0.
inline void check_t1(const Model& t0, const Model& t1, const PointSet& points, const RemeshResult& result,
                     const Expectations& expect = {}) {
  const TriMesh& mesh = t1.mesh;
  const double diag = bbox_diagonal(t0.mesh);
  const RemeshReport& r = result.report;
  CHECK(r.points == int(points.points.size()));
  CHECK(r.points_inserted + r.points_snapped + r.points_merged == r.points);
  if (expect.all_removed) CHECK(r.originals_removed == r.originals);
  CHECK(r.removed_fraction() >= expect.min_removed);

  // Every point is a vertex, within `snap` times the longest edge of its
  // parent element of T0 (snapped, merged, projected onto an edge) or at its
  // position: vertices sorted by x, each point checked against those close in x.
  const double snap = RemeshOptions{}.snap;
  std::vector<Vec3> sorted;
  for (auto v : mesh.vertices()) sorted.push_back(mesh.point(v));
  std::sort(sorted.begin(), sorted.end(), [](const Vec3& a, const Vec3& b) { return a[0] < b[0]; });
  int missing = 0;
  for (const GeneratedPoint& p : points.points) {
    double scale = 0;
    if (p.kind == PointKind::curve) scale = t0.mesh.calc_edge_length(p.edge);
    if (p.kind == PointKind::surface)
      for (auto h : t0.mesh.fh_range(p.face)) scale = std::max(scale, t0.mesh.calc_edge_length(h));
    const double tol = 1e-9 * diag + snap * scale;
    auto it = std::lower_bound(sorted.begin(), sorted.end(), p.position[0] - tol,
                               [](const Vec3& a, double x) { return a[0] < x; });
    bool found = false;
    for (; it != sorted.end() && (*it)[0] <= p.position[0] + tol && !found; ++it) found = (*it - p.position).norm() <= tol;
    missing += found ? 0 : 1;
  }
  CHECK(missing == 0);

  // Topology and features.
  const auto before = surface_topology(t0), after = surface_topology(t1);
  REQUIRE(before.size() == after.size());
  for (std::size_t i = 0; i < before.size(); ++i) {
    CHECK(before[i].euler() == after[i].euler());
    CHECK(before[i].boundary_loops == after[i].boundary_loops);
  }
  CHECK(t1.curves.size() == t0.curves.size());
  int corners0 = 0, corners1 = 0;
  std::set<int> m0, m1;
  for (auto v : t0.mesh.vertices())
    if (t0.is_corner(v) && m0.insert(t0.model_vertex(v)).second) ++corners0;
  for (auto v : mesh.vertices())
    if (t1.is_corner(v) && m1.insert(t1.model_vertex(v)).second) ++corners1;
  CHECK(corners0 == corners1);
  const bool nonmanifold0 = count_nonmanifold_edges(t0) > 0;
  CHECK((count_nonmanifold_edges(t1) > 0) == nonmanifold0);
  CHECK(sheets_per_curve(t1) == sheets_per_curve(t0));
  int unlabeled = 0;
  for (auto v : mesh.vertices()) unlabeled += (t1.label(v) == 0 || t1.label(v) == 1) ? 0 : 1;
  CHECK(unlabeled == 0);

  // Geometry: no fold against T0, close to T0, right angles.
  CHECK(folded_triangles(t0.mesh, mesh) == 0);
  CHECK(hausdorff_distance(mesh, t0.mesh).value() < 0.002 * diag);
  CHECK(right_angled_fraction(mesh) >= expect.min_right_angled);

  // Parents: every vertex lies on its T0 face.
  REQUIRE(result.t0_face.size() == mesh.n_vertices());
  int off_parent = 0;
  for (auto v : mesh.vertices()) {
    const int f = result.t0_face[v.idx()];
    if (f < 0 || f >= int(t0.mesh.n_faces())) {
      ++off_parent;
      continue;
    }
    Vec3 c[3];
    int k = 0;
    for (auto u : t0.mesh.fv_range(FaceHandle(f))) c[k++] = t0.mesh.point(u);
    if ((closest_point_on_triangle(mesh.point(v), c[0], c[1], c[2]) - mesh.point(v)).norm() > 1e-9 * diag) ++off_parent;
  }
  CHECK(off_parent == 0);
}

}  // namespace lq::remesh_test
