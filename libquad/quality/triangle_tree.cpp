#include "quality/triangle_tree.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/box_tree.hpp"
#include "core/error.hpp"

namespace lq {
namespace {

using namespace box_tree;

Box triangle_box(const TriangleTree::Triangle& t) { return box_around({t.a, t.b, t.c}); }

Vec3 closest_point_on_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.sqrnorm();
  if (len2 <= 0) return a;
  const double t = std::clamp(OpenMesh::dot(p - a, ab) / len2, 0.0, 1.0);
  return a + t * ab;
}

}  // namespace

struct TriangleTree::Index {
  BoxTree tree;
};

// Voronoi regions of the triangle (vertices, edges, interior) tested in turn,
// with the dot products of p - corner against the two edges from a.
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a;
  // A degenerate triangle is its longest edge: the region tests below divide by its area.
  const double area2 = OpenMesh::cross(ab, ac).sqrnorm();
  if (!(area2 > 1e-24 * ab.sqrnorm() * ac.sqrnorm())) {
    const Vec3 candidates[3] = {closest_point_on_segment(p, a, b), closest_point_on_segment(p, b, c),
                                closest_point_on_segment(p, c, a)};
    return *std::min_element(std::begin(candidates), std::end(candidates),
                             [&](const Vec3& x, const Vec3& y) { return (x - p).sqrnorm() < (y - p).sqrnorm(); });
  }
  const Vec3 ap = p - a;
  const double d1 = OpenMesh::dot(ab, ap), d2 = OpenMesh::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = OpenMesh::dot(ab, bp), d4 = OpenMesh::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = OpenMesh::dot(ab, cp), d6 = OpenMesh::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + (vb * denom) * ab + (vc * denom) * ac;
}

template <class Mesh>
TriangleTree::TriangleTree(const Mesh& mesh) {
  std::vector<Vec3> corners;
  for (auto f : mesh.faces()) {
    if (mesh.status(f).deleted()) continue;
    corners.clear();
    for (auto v : mesh.fv_range(f)) corners.push_back(mesh.point(v));
    for (std::size_t i = 1; i + 1 < corners.size(); ++i)
      triangles_.push_back({corners[0], corners[i], corners[i + 1], f.idx()});
  }
  build();
}

TriangleTree::TriangleTree(std::vector<Triangle> triangles) : triangles_(std::move(triangles)) { build(); }

TriangleTree::~TriangleTree() = default;
TriangleTree::TriangleTree(TriangleTree&&) noexcept = default;
TriangleTree& TriangleTree::operator=(TriangleTree&&) noexcept = default;

void TriangleTree::build() {
  std::stable_sort(triangles_.begin(), triangles_.end(),
                   [](const Triangle& x, const Triangle& y) { return x.face < y.face; });
  if (!triangles_.empty() && triangles_.front().face < 0)
    throw MeshingError("TriangleTree: triangle with a negative face id");
  const int max_face = triangles_.empty() ? -1 : triangles_.back().face;
  face_begin_.assign(max_face + 2, 0);
  for (const Triangle& t : triangles_) ++face_begin_[t.face + 1];
  for (std::size_t i = 1; i < face_begin_.size(); ++i) face_begin_[i] += face_begin_[i - 1];

  std::vector<BoxEntry> entries;
  entries.reserve(triangles_.size());
  Vec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  for (std::size_t i = 0; i < triangles_.size(); ++i) {
    const Triangle& t = triangles_[i];
    for (const Vec3& q : {t.a, t.b, t.c}) lo.minimize(q), hi.maximize(q);
    entries.emplace_back(triangle_box(t), static_cast<int>(i));
  }
  diagonal_ = triangles_.empty() ? 0.0 : (hi - lo).norm();
  index_ = std::make_unique<Index>();
  index_->tree = decltype(index_->tree)(entries.begin(), entries.end());  // packed bulk load
}

void TriangleTree::improve(const Vec3& p, int triangle, Result& best, double& best2) const {
  const Triangle& t = triangles_[triangle];
  const Vec3 c = closest_point_on_triangle(p, t.a, t.b, t.c);
  const double d2 = (c - p).sqrnorm();
  if (d2 < best2) {
    best2 = d2;
    best.point = c;
    best.face = FaceHandle(t.face);
  }
}

TriangleTree::Result TriangleTree::closest_in_cube(const Vec3& p, Result best, double best2) const {
  // Every triangle nearer than the bound has its box inside the cube around p.
  const Vec3 r(std::sqrt(best2));
  const Box cube(box_point(p - r), box_point(p + r));
  index_->tree.query(bgi::intersects(cube), boost::make_function_output_iterator(
                                                [&](const BoxEntry& e) { improve(p, e.second, best, best2); }));
  best.distance = std::sqrt(best2);
  return best;
}

TriangleTree::Result TriangleTree::closest_from(const Vec3& p, Result best, double best2) const {
  // The few nearest boxes first: when the farthest of them is already beyond the
  // best triangle, no other triangle can be nearer.
  constexpr unsigned kNearest = 8;
  const BoxPoint q = box_point(p);
  double farthest_box2 = 0;
  unsigned found = 0;
  index_->tree.query(bgi::nearest(q, kNearest), boost::make_function_output_iterator([&](const BoxEntry& e) {
                       ++found;
                       farthest_box2 = std::max(farthest_box2, bg::comparable_distance(q, e.first));
                       improve(p, e.second, best, best2);
                     }));
  if (found < kNearest || farthest_box2 >= best2) {
    best.distance = std::sqrt(best2);
    return best;
  }
  return closest_in_cube(p, best, best2);
}

TriangleTree::Result TriangleTree::closest(const Vec3& p) const {
  if (triangles_.empty()) return Result{};
  return closest_from(p, Result{}, std::numeric_limits<double>::infinity());
}

TriangleTree::Result TriangleTree::closest(const Vec3& p, FaceHandle hint) const {
  const int id = hint.idx();
  if (id < 0 || id + 1 >= static_cast<int>(face_begin_.size()) || face_begin_[id] == face_begin_[id + 1])
    return closest(p);
  Result best;
  double best2 = std::numeric_limits<double>::infinity();
  Vec3 lo = triangles_[face_begin_[id]].a, hi = lo;
  for (int i = face_begin_[id]; i < face_begin_[id + 1]; ++i) {
    improve(p, i, best, best2);
    const Triangle& t = triangles_[i];
    for (const Vec3& c : {t.a, t.b, t.c}) lo.minimize(c), hi.maximize(c);
  }
  // Near its hint face (within the face's own size) the cube of the hint's
  // distance holds few triangles: search it directly.
  if (best2 <= (hi - lo).sqrnorm()) return closest_in_cube(p, best, best2);
  return closest_from(p, best, best2);
}

template TriangleTree::TriangleTree(const TriMesh&);
template TriangleTree::TriangleTree(const PolyMesh&);

}  // namespace lq
