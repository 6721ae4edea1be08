#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.hpp"
#include "quality/quality.hpp"

namespace lq {
namespace {

double total_area(const std::vector<TriangleTree::Triangle>& triangles) {
  double area = 0;
  for (const auto& t : triangles) area += 0.5 * OpenMesh::cross(t.b - t.a, t.c - t.a).norm();
  return area;
}

// Max over samples of `from` of the distance to `to`. Samples are generated
// triangle by triangle, so the face found for one sample is a good hint for the next.
double one_sided(const TriangleTree& from, const TriangleTree& to, std::size_t samples) {
  const auto& triangles = from.triangles();
  const double area = total_area(triangles);
  const double spacing = area > 0 ? std::sqrt(area / static_cast<double>(std::max<std::size_t>(samples, 1)))
                                  : std::numeric_limits<double>::infinity();
  double worst = 0;
  FaceHandle hint;
  auto sample = [&](const Vec3& p) {
    const TriangleTree::Result r = to.closest(p, hint);
    hint = r.face;
    worst = std::max(worst, r.distance);
  };

  // Vertices once each, although every triangle around them lists them.
  std::vector<std::array<double, 3>> corners;
  corners.reserve(3 * triangles.size());
  for (const auto& t : triangles)
    for (const Vec3& q : {t.a, t.b, t.c}) corners.push_back({q[0], q[1], q[2]});
  std::sort(corners.begin(), corners.end());
  corners.erase(std::unique(corners.begin(), corners.end()), corners.end());
  for (const auto& q : corners) sample(Vec3(q[0], q[1], q[2]));

  for (const auto& t : triangles) {
    // Edge points strictly between the corners (each inner edge twice: once per side).
    const Vec3 ends[3][2] = {{t.a, t.b}, {t.b, t.c}, {t.c, t.a}};
    for (const auto& e : ends) {
      const double steps = std::ceil((e[1] - e[0]).norm() / spacing);
      for (int i = 1; i < steps; ++i) sample(e[0] + (i / steps) * (e[1] - e[0]));
    }
    // Inner points of a barycentric grid of k subdivisions: about area / spacing^2 of them.
    const Vec3 ab = t.b - t.a, ac = t.c - t.a;
    const double k = std::ceil(std::sqrt(OpenMesh::cross(ab, ac).norm()) / spacing);
    for (int i = 1; i < k; ++i)
      for (int j = 1; i + j < k; ++j) sample(t.a + (i / k) * ab + (j / k) * ac);
  }
  return worst;
}

}  // namespace

HausdorffDistance hausdorff_distance(const TriangleTree& a, const TriangleTree& b, const HausdorffOptions& options) {
  if (a.empty() || b.empty()) throw MeshingError("hausdorff_distance: a surface has no triangle");
  return {one_sided(a, b, options.samples), one_sided(b, a, options.samples)};
}

}  // namespace lq
