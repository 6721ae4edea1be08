#include "optimize/projection.hpp"

#include <algorithm>
#include <limits>
#include <vector>

#include "core/error.hpp"
#include "quality/triangle_tree.hpp"

namespace lq {

// One closest-point tree per surface and per curve. A curve's feature edges go
// into a TriangleTree as degenerate triangles (a, b, b), whose closest point is
// the closest point on the segment; their "face" id is the t0 edge index.
struct T0Projector::Trees {
  // The trees by id, and the last one looked up: the callers project onto
  // one surface or curve in long runs, and a map search is a noticeable part
  // of a projection near its hint. Not for concurrent use.
  struct ById {
    std::map<int, TriangleTree> trees;
    mutable int last_id = 0;
    mutable const TriangleTree* last = nullptr;
    const TriangleTree* find(int id) const {
      if (last && id == last_id) return last;
      auto it = trees.find(id);
      if (it == trees.end()) return nullptr;
      last_id = id;
      return last = &it->second;
    }
  };
  ById surfaces, curves;
};

T0Projector::T0Projector(const Model& t0) : t0_(t0), trees_(std::make_unique<Trees>()) {
  const TriMesh& mesh = t0.mesh;
  std::map<int, std::vector<TriangleTree::Triangle>> surface_triangles, curve_segments;
  for (auto f : mesh.faces()) {
    if (f.deleted()) continue;
    auto h = mesh.halfedge_handle(f);
    surface_triangles[t0.surface(f)].push_back(
        {mesh.point(mesh.from_vertex_handle(h)), mesh.point(mesh.to_vertex_handle(h)),
         mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h))), f.idx()});
  }
  for (auto e : mesh.edges()) {
    if (e.deleted() || !t0.is_curve(e)) continue;
    const Vec3 a = mesh.point(e.v0()), b = mesh.point(e.v1());
    curve_segments[t0.curve(e)].push_back({a, b, b, e.idx()});
  }
  if (surface_triangles.empty()) throw InputError("smooth: the reference surface T0 has no triangle");
  for (auto& [id, triangles] : surface_triangles) trees_->surfaces.trees.emplace(id, TriangleTree(std::move(triangles)));
  for (auto& [id, segments] : curve_segments) trees_->curves.trees.emplace(id, TriangleTree(std::move(segments)));
}

T0Projector::~T0Projector() = default;

bool T0Projector::has_surface(int surface) const { return trees_->surfaces.find(surface) != nullptr; }
bool T0Projector::has_curve(int curve) const { return trees_->curves.find(curve) != nullptr; }

Vec3 T0Projector::triangle_normal(int triangle) const {
  const TriMesh& mesh = t0_.mesh;
  auto h = mesh.halfedge_handle(FaceHandle(triangle));
  const Vec3 a = mesh.point(mesh.from_vertex_handle(h));
  const Vec3 b = mesh.point(mesh.to_vertex_handle(h));
  const Vec3 c = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)));
  return OpenMesh::cross(b - a, c - a).normalize_cond();
}

double T0Projector::triangle_distance(const Vec3& p, int surface, int triangle) const {
  const TriMesh& mesh = t0_.mesh;
  const FaceHandle f(triangle);
  if (triangle < 0 || triangle >= static_cast<int>(mesh.n_faces()) || mesh.status(f).deleted() ||
      t0_.surface(f) != surface)
    return std::numeric_limits<double>::infinity();
  // The corners in the order the trees hold them: the same arithmetic as their search.
  auto h = mesh.halfedge_handle(f);
  const Vec3 a = mesh.point(mesh.from_vertex_handle(h));
  const Vec3 b = mesh.point(mesh.to_vertex_handle(h));
  const Vec3 c = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)));
  return (closest_point_on_triangle(p, a, b, c) - p).norm();
}

namespace {

// A hint the tree does not hold (another surface's triangle) just falls back
// to the tree's own nearest-box search.
template <class Trees>
Vec3 closest(const Trees& trees, int id, const char* what, const Vec3& p, int& hint) {
  const TriangleTree* tree = trees.find(id);
  if (!tree) throw InputError(std::string("smooth: ") + what + " " + std::to_string(id) + " has no counterpart in T0");
  const TriangleTree::Result r = tree->closest(p, FaceHandle(hint));
  hint = r.face.idx();
  return r.point;
}

}  // namespace

Vec3 T0Projector::onto_surface(const Vec3& p, int surface, int& hint) const {
  return closest(trees_->surfaces, surface, "surface", p, hint);
}

double T0Projector::quad_offset(const std::array<Vec3, 4>& corners, int surface, int& hint, double floor,
                                SampleTriangles& found) const {
  double offset = floor;
  int i = 0;
  auto sample = [&](const Vec3& p) {
    int& known = found[i++];
    if (triangle_distance(p, surface, hint) <= offset || triangle_distance(p, surface, known) <= offset) return;
    offset = std::max(offset, (onto_surface(p, surface, hint) - p).norm());
    known = hint;
  };
  for (int k = 0; k < 2; ++k) {
    sample(0.5 * (corners[k] + corners[k + 2]));
    sample((corners[k] + corners[k + 1] + corners[k + 2]) / 3);
    sample((corners[k] + corners[k + 2] + corners[(k + 3) % 4]) / 3);
  }
  return offset;
}

Vec3 T0Projector::onto_curve(const Vec3& p, int curve, int& hint) const {
  return closest(trees_->curves, curve, "curve", p, hint);
}

}  // namespace lq
