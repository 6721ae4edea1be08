#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "core/shapes.hpp"
#include "remesh/flip.hpp"
#include "remesh/local_ops.hpp"
#include "remesh_checks.hpp"

using namespace lq;
using lq::remesh_test::classified;

namespace {

struct Counts {
  int model_vertices, vertices, edges, faces;
};

// Live elements, after compaction.
Counts counts(Model& model) {
  compact(model);
  update_curves(model);
  return {model.num_model_vertices, int(model.mesh.n_vertices()), int(model.mesh.n_edges()),
          int(model.mesh.n_faces())};
}

VertexHandle vertex_at(const Model& model, const Vec3& p) {
  for (auto v : model.mesh.vertices())
    if ((model.mesh.point(v) - p).norm() < 1e-12) return v;
  return VertexHandle();
}

int curve_edges(const Model& model) {
  int n = 0;
  for (auto e : model.mesh.edges()) n += model.is_curve(e) ? 1 : 0;
  return n;
}

int surfaces_unset(const Model& model) {
  int n = 0;
  for (auto f : model.mesh.faces()) n += model.surface(f) < 0 ? 1 : 0;
  return n;
}

}  // namespace

TEST_CASE("a triangle split adds one vertex, two faces, three interior edges", "[remesh]") {
  Model model = classified(shapes::square(2));  // 9 vertices, 16 edges, 8 faces
  const int curves = curve_edges(model);
  const VertexHandle v = split_face_at(model, FaceHandle(0), Vec3(0.2, 0.3, 0.5));
  for (auto e : model.mesh.ve_range(v)) CHECK_FALSE(model.is_curve(e));
  const Counts c = counts(model);
  CHECK(c.vertices == 10);
  CHECK(c.faces == 10);
  CHECK(c.edges == 19);
  CHECK(curve_edges(model) == curves);
  CHECK(surfaces_unset(model) == 0);
}

TEST_CASE("edge splits: interior edges inside the sheet, curve edges on their curve", "[remesh]") {
  Model model = classified(shapes::square(2));
  const int curves = curve_edges(model);
  EdgeHandle interior, boundary;
  for (auto e : model.mesh.edges()) {
    if (model.is_curve(e) && !boundary.is_valid()) boundary = e;
    if (!model.mesh.is_boundary(e) && !interior.is_valid()) interior = e;
  }
  const int curve_id = model.curve(boundary);
  split_edge_at(model, model.mesh.halfedge_handle(interior, 0), 0.5);
  split_edge_at(model, model.mesh.halfedge_handle(boundary, 0), 0.25);
  const Counts c = counts(model);
  CHECK(c.vertices == 11);
  CHECK(c.faces == 8 + 2 + 1);
  CHECK(c.edges == 16 + 3 + 2);
  CHECK(curve_edges(model) == curves + 1);
  CHECK(curve_edge_counts(model)[curve_id] == 3);
  CHECK(surfaces_unset(model) == 0);
}

TEST_CASE("a non-manifold curve edge splits on its three sheets", "[remesh]") {
  Model model = classified(shapes::two_boxes(2));
  const int nonmanifold = count_nonmanifold_edges(model);
  const auto before = surface_topology(model);
  EdgeHandle shared;
  for (auto e : model.mesh.edges())
    if (model.is_curve(e) && (model.has_copies(e.v0()) && model.has_copies(e.v1()))) shared = e;
  REQUIRE(shared.is_valid());
  const int faces = int(model.mesh.n_faces());
  const int model_vertices = model.num_model_vertices;
  split_edge_at(model, model.mesh.halfedge_handle(shared, 0), 0.5);
  const Counts c = counts(model);
  CHECK(c.model_vertices == model_vertices + 1);
  CHECK(c.faces == faces + 3);  // the three faces at the edge each split in two
  CHECK(count_nonmanifold_edges(model) == nonmanifold + 1);
  const auto after = surface_topology(model);
  for (std::size_t i = 0; i < before.size(); ++i) CHECK(after[i].euler() == before[i].euler());
}

TEST_CASE("vertex roles: corners fixed, curve vertices on their curve, inner vertices free", "[remesh]") {
  Model model = classified(shapes::square(2));
  CHECK(vertex_role(model, vertex_at(model, Vec3(0, 0, 0))) == VertexRole::fixed);
  CHECK(vertex_role(model, vertex_at(model, Vec3(0.5, 0, 0))) == VertexRole::curve);
  CHECK(vertex_role(model, vertex_at(model, Vec3(0.5, 0.5, 0))) == VertexRole::surface);
}

TEST_CASE("collapses: an inner vertex onto a neighbour, a curve vertex along its curve, never a corner", "[remesh]") {
  Model model = classified(shapes::square(2));
  CHECK_FALSE(collapse_vertex(model, vertex_at(model, Vec3(0, 0, 0))));
  REQUIRE(collapse_vertex(model, vertex_at(model, Vec3(0.5, 0.5, 0))));
  Counts c = counts(model);
  CHECK(c.vertices == 8);
  CHECK(c.faces == 6);
  CHECK(c.edges == 13);
  const int curves = curve_edges(model);
  REQUIRE(collapse_vertex(model, vertex_at(model, Vec3(0.5, 0, 0))));
  c = counts(model);
  CHECK(c.vertices == 7);
  CHECK(c.faces == 5);
  CHECK(c.edges == 11);
  CHECK(curve_edges(model) == curves - 1);  // two curve edges became one
  CHECK(model.curves.size() == 4);
  for (const auto& s : surface_topology(model)) CHECK(s.euler() == 1);
}

TEST_CASE("a non-manifold curve vertex collapses on all its sheets at once", "[remesh]") {
  Model model = classified(shapes::two_boxes(2));
  const int nonmanifold = count_nonmanifold_edges(model);  // 4 curves of 2 edges
  const auto before = surface_topology(model);
  const VertexHandle v = vertex_at(model, Vec3(1, 0.5, 0));
  REQUIRE(v.is_valid());
  REQUIRE(model.has_copies(v));
  REQUIRE(vertex_role(model, v) == VertexRole::curve);
  const int model_vertices = model.num_model_vertices;
  const int faces = int(model.mesh.n_faces());
  REQUIRE(collapse_vertex(model, v));
  const Counts c = counts(model);
  CHECK(c.model_vertices == model_vertices - 1);
  CHECK(c.faces == faces - 3);  // one face per sheet side at the edge
  CHECK(count_nonmanifold_edges(model) == nonmanifold - 1);
  const auto after = surface_topology(model);
  for (std::size_t i = 0; i < before.size(); ++i) {
    CHECK(after[i].euler() == before[i].euler());
    CHECK(after[i].boundary_loops == before[i].boundary_loops);
  }
}

TEST_CASE("no collapse of the centre of a star: every choice would flip or flatten a triangle", "[remesh]") {
  // A five-pointed star (tips at radius 1, inner corners at 0.3) fanned from its centre.
  MeshSoup soup;
  soup.points.push_back(Vec3(0, 0, 0));
  for (int i = 0; i < 10; ++i) {
    const double r = i % 2 ? 0.3 : 1.0, a = i * M_PI / 5;
    soup.points.push_back(Vec3(r * std::cos(a), r * std::sin(a), 0));
  }
  for (int i = 0; i < 10; ++i) {
    const int f[3] = {0, 1 + i, 1 + (i + 1) % 10};
    soup.add_face(f, 3);
  }
  Model model = classified(soup);
  const VertexHandle centre = vertex_at(model, Vec3(0, 0, 0));
  REQUIRE(vertex_role(model, centre) == VertexRole::surface);
  CHECK_FALSE(collapse_vertex(model, centre));
  CHECK(counts(model).faces == 10);
  // A regular decagon instead: the centre goes.
  Model convex = classified([] {
    MeshSoup s;
    s.points.push_back(Vec3(0, 0, 0));
    for (int i = 0; i < 10; ++i) s.points.push_back(Vec3(std::cos(i * M_PI / 5), std::sin(i * M_PI / 5), 0));
    for (int i = 0; i < 10; ++i) {
      const int f[3] = {0, 1 + i, 1 + (i + 1) % 10};
      s.add_face(f, 3);
    }
    return s;
  }());
  CHECK(collapse_vertex(convex, vertex_at(convex, Vec3(0, 0, 0))));
  CHECK(counts(convex).faces == 8);
}

TEST_CASE("a needle already in the fan does not block the collapse that improves it", "[remesh]") {
  // The centre of a fan whose ring has a boundary edge a-b 0.001 long: the
  // needle (centre, a, b) has shape 0.0017. Onto u, next to a, it becomes
  // (u, a, b) of shape 0.0034; onto any other ring vertex the needle gets
  // worse or another one appears.
  MeshSoup soup;
  soup.points = {Vec3(0, 0, 0), Vec3(0.5, -0.05, 0), Vec3(1, 0, 0), Vec3(1, 0.001, 0)};
  for (int i = 1; i <= 5; ++i) soup.points.push_back(Vec3(std::cos(i * M_PI / 3), std::sin(i * M_PI / 3), 0));
  const int ring = static_cast<int>(soup.points.size()) - 1;
  for (int i = 1; i <= ring; ++i) {
    const int f[3] = {0, i, i % ring + 1};
    soup.add_face(f, 3);
  }
  Model model = classified(soup);
  const VertexHandle centre = vertex_at(model, Vec3(0, 0, 0));
  REQUIRE(vertex_role(model, centre) == VertexRole::surface);
  REQUIRE(collapse_vertex(model, centre));
  CHECK(counts(model).faces == ring - 2);
  CHECK_FALSE(vertex_at(model, Vec3(0, 0, 0)).is_valid());
  int needles = 0;
  for (auto f : model.mesh.faces()) {
    Vec3 p[3];
    int k = 0;
    for (auto v : model.mesh.fv_range(f)) p[k++] = model.mesh.point(v);
    const double area = ((p[1] - p[0]) % (p[2] - p[0])).norm() / 2;
    const double squares = (p[1] - p[0]).sqrnorm() + (p[2] - p[1]).sqrnorm() + (p[0] - p[2]).sqrnorm();
    if (4 * std::sqrt(3.0) * area / squares < 0.01) {
      ++needles;
      CHECK(vertex_at(model, Vec3(0.5, -0.05, 0)).is_valid());
      CHECK(4 * std::sqrt(3.0) * area / squares > 0.003);  // (u, a, b)
    }
  }
  CHECK(needles == 1);
}

TEST_CASE("swaps: never a curve edge, an interior diagonal of a flat square yes", "[remesh]") {
  Model model = classified(shapes::square(2));
  int curve_ok = 0, interior_ok = 0;
  for (auto e : model.mesh.edges()) {
    if (model.is_curve(e)) curve_ok += swap_ok(model, e) ? 1 : 0;
    else interior_ok += swap_ok(model, e) ? 1 : 0;
  }
  CHECK(curve_ok == 0);
  // The 4 cell diagonals, and the 4 edges from the centre to the side midpoints,
  // whose two triangles make a parallelogram (all diagonals are parallel).
  CHECK(interior_ok == 8);
}

namespace {

// Three sheets (all in the plane z = 0) on the curve a-m-b: a fan A round v
// above it, a fan C below it, and the one triangle B = (a, m, b), whose open
// boundary edge already joins a and b.
struct ThreeSheets {
  Model model;
  VertexHandle v;
};

ThreeSheets three_sheets() {
  MeshSoup soup;
  const Vec3 at[] = {{0, 0, 0}, {1, -1, 0}, {2, 0, 0}, {0.2, 0.3, 0}, {2, 2, 0}, {0, 2, 0}, {1, -2, 0}};
  for (const Vec3& p : at) soup.points.push_back(p);
  enum { a, m, b, v, q, p, s };
  for (auto f : {std::array<int, 3>{a, m, v}, {m, b, v}, {b, q, v}, {q, p, v}, {p, a, v},  // A
                 {m, a, s}, {b, m, s},                                                  // C
                 {a, m, b}})                                                            // B
    soup.add_face(f.data(), 3);
  ThreeSheets t{classified(soup), VertexHandle()};
  t.v = vertex_at(t.model, at[v]);
  return t;
}

// Non-curve edges whose two model vertices another edge joins as well: what
// would be a non-manifold edge or a doubled triangle once written.
int doubled_edges(const Model& model) {
  std::map<std::pair<int, int>, int> joined;
  for (auto e : model.mesh.edges()) {
    if (e.deleted()) continue;
    int i = model.model_vertex(e.v0()), j = model.model_vertex(e.v1());
    ++joined[{std::min(i, j), std::max(i, j)}];
  }
  int n = 0;
  for (auto e : model.mesh.edges()) {
    if (e.deleted() || model.is_curve(e)) continue;
    int i = model.model_vertex(e.v0()), j = model.model_vertex(e.v1());
    n += joined[{std::min(i, j), std::max(i, j)}] > 1 ? 1 : 0;
  }
  return n;
}

}  // namespace

TEST_CASE("no collapse or swap joins two vertices another sheet already joins", "[remesh]") {
  ThreeSheets t = three_sheets();
  REQUIRE(t.v.is_valid());
  REQUIRE(t.model.mesh.n_faces() == 8);
  REQUIRE(doubled_edges(t.model) == 0);
  // Anything goes geometrically: only the topology is tested.
  const CollapseOptions any{180, 180, 180, 0, 0};
  const SwapCheck any_swap{180, 180, 0};

  // On A, swapping m-v gives a-b: B's edge a second time, (a, m, b) twice.
  EdgeHandle mv;
  for (auto h : t.model.mesh.voh_range(t.v))
    if ((t.model.mesh.point(h.to()) - Vec3(1, -1, 0)).norm() < 1e-12) mv = h.edge();
  REQUIRE(mv.is_valid());
  CHECK_FALSE(swap_ok(t.model, mv, any_swap));
  CHECK(delaunay_flips(t.model, FlipOptions{180, 4}) >= 0);
  CHECK(doubled_edges(t.model) == 0);

  // v next to a: moving it onto a (the best shape) would also give a-b on A.
  ThreeSheets c = three_sheets();
  REQUIRE(vertex_role(c.model, c.v) == VertexRole::surface);
  REQUIRE(collapse_vertex(c.model, c.v, any));
  CHECK(doubled_edges(c.model) == 0);
  CHECK(counts(c.model).faces == 6);
}

TEST_CASE("a collapse's fit sees each candidate whole: the fan it replaces, the triangles it leaves", "[remesh]") {
  Model model = classified(shapes::square(2));
  const VertexHandle v = vertex_at(model, Vec3(0.5, 0.5, 0));
  const int fan = int(model.mesh.valence(v));
  std::vector<LocalChange> seen;
  const ChangeFit refuse = [&](const LocalChange& change) {
    seen.push_back(change);
    return false;
  };
  CHECK_FALSE(collapse_vertex(model, v, {}, {}, refuse));
  CHECK_FALSE(model.mesh.status(v).deleted());
  REQUIRE(!seen.empty());
  for (const LocalChange& change : seen) {
    CHECK(change.removed == v);
    CHECK(int(change.before.size()) == fan);
    CHECK(int(change.after.size()) == fan - 2);
    for (const NewTriangle& t : change.after)
      for (int k = 0; k < 3; ++k) {
        CHECK(t.vertex[k] != v);
        CHECK(t.corner[k] == model.mesh.point(t.vertex[k]));
      }
  }
  const ChangeFit accept = [](const LocalChange&) { return true; };
  REQUIRE(collapse_vertex(model, v, {}, {}, accept));
  CHECK(counts(model).faces == 6);
}

TEST_CASE("a swap's fit sees its two faces and the two triangles that replace them", "[remesh]") {
  Model model = classified(shapes::square(2));
  EdgeHandle inner;
  for (auto e : model.mesh.edges())
    if (!is_feature_edge(model, e) && swap_ok(model, e)) inner = e;
  REQUIRE(inner.is_valid());
  LocalChange seen;
  const ChangeFit refuse = [&](const LocalChange& change) {
    seen = change;
    return false;
  };
  CHECK_FALSE(swap_ok(model, inner, {}, {}, refuse));
  const FaceHandle f0 = model.mesh.face_handle(model.mesh.halfedge_handle(inner, 0));
  const FaceHandle f1 = model.mesh.face_handle(model.mesh.halfedge_handle(inner, 1));
  CHECK(seen.before == std::vector<FaceHandle>{f0, f1});
  CHECK_FALSE(seen.removed.is_valid());
  REQUIRE(seen.after.size() == 2);
  // The new triangles share the other diagonal: the vertices opposite the edge.
  const VertexHandle c = model.mesh.opposite_vh(model.mesh.halfedge_handle(inner, 0));
  const VertexHandle d = model.mesh.opposite_vh(model.mesh.halfedge_handle(inner, 1));
  for (const NewTriangle& t : seen.after) {
    CHECK(std::count(t.vertex.begin(), t.vertex.end(), c) == 1);
    CHECK(std::count(t.vertex.begin(), t.vertex.end(), d) == 1);
  }
}
