#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "core/build.hpp"
#include "core/error.hpp"
#include "core/shapes.hpp"
#include "optimize/projection.hpp"
#include "optimize/regularize.hpp"
#include "optimize/smooth.hpp"
#include "quad/quad_pair.hpp"
#include "quality/quality.hpp"
#include "quality/triangle_tree.hpp"

using namespace lq;

namespace {

// An (nu x nv)-cell quad grid of the map (i, j) -> point(i, j); with `wrap_u`
// column nu is column 0 (a tube).
MeshSoup quad_grid(int nu, int nv, bool wrap_u, const std::function<Vec3(int, int)>& point) {
  MeshSoup soup;
  const int columns = wrap_u ? nu : nu + 1;
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i < columns; ++i) soup.points.push_back(point(i, j));
  auto id = [&](int i, int j) { return j * columns + (wrap_u ? i % nu : i); };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) soup.add_face({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  return soup;
}

// One surface (id 0); boundary edges get the curve id curve_of(midpoint), and
// the given points become corners.
template <class Mesh>
void mark(ModelT<Mesh>& model, const std::function<int(const Vec3&)>& curve_of, const std::vector<Vec3>& corners) {
  for (auto f : model.mesh.faces()) model.mesh.property(model.f_surface, f) = 0;
  model.num_surfaces = 1;
  for (auto e : model.mesh.edges())
    model.mesh.property(model.e_curve, e) =
        model.mesh.is_boundary(e) ? curve_of((model.mesh.point(e.v0()) + model.mesh.point(e.v1())) / 2)
                                  : ModelT<Mesh>::kNone;
  int id = 0;
  for (const Vec3& c : corners)
    for (auto v : model.mesh.vertices())
      if ((model.mesh.point(v) - c).norm() < 1e-12) model.set_corner(v, id++);
}

// Sides of a rectangle [x0, x1] x [y0, y1]: 0 bottom, 1 right, 2 top, 3 left (the rest).
std::function<int(const Vec3&)> rectangle_sides(double x1, double y0, double y1) {
  return [=](const Vec3& m) {
    if (std::abs(m[1] - y0) < 1e-9) return 0;
    if (std::abs(m[0] - x1) < 1e-9) return 1;
    if (std::abs(m[1] - y1) < 1e-9) return 2;
    return 3;
  };
}
std::vector<Vec3> rectangle_corners(double x0, double x1, double y0, double y1) {
  return {Vec3(x0, y0, 0), Vec3(x1, y0, 0), Vec3(x1, y1, 0), Vec3(x0, y1, 0)};
}

// T0: the rectangle as a triangulated square grid, curves and corners marked.
Model rectangle_t0(double x0, double x1, double y0, double y1, int n) {
  MeshSoup soup = shapes::square(n);
  for (Vec3& p : soup.points) p = Vec3(x0 + (x1 - x0) * p[0], y0 + (y1 - y0) * p[1], 0);
  Model t0 = build_model<TriMesh>(soup);
  mark(t0, rectangle_sides(x1, y0, y1), rectangle_corners(x0, x1, y0, y1));
  return t0;
}

// Deterministic jitter in [-1, 1].
double jitter(int i, int j, int k) {
  unsigned h = 2166136261u;
  for (int x : {i, j, k}) h = (h ^ static_cast<unsigned>(x + 7)) * 16777619u;
  return (h % 20001) / 10000.0 - 1.0;
}

// A cylinder of radius 1 and length 2 along z, its two rims marked as curves:
// T0 (48 x 12 triangles) and a 16 x 6 quad grid on it whose interior vertices
// are jittered by up to `jitter_amount` of a cell.
constexpr int kCylinderAround = 16, kCylinderHeight = 6;
constexpr double kCylinderLength = 2;
int cylinder_rim(const Vec3& m) { return m[2] < kCylinderLength / 2 ? 0 : 1; }

Model cylinder_t0() {
  Model t0 = build_model<TriMesh>(shapes::cylinder(1, kCylinderLength, 48, 12));
  mark(t0, cylinder_rim, {});
  return t0;
}

QuadModel jittered_cylinder_grid(double jitter_amount) {
  QuadModel quads = build_model<PolyMesh>(quad_grid(kCylinderAround, kCylinderHeight, true, [&](int i, int j) {
    const bool interior = j > 0 && j < kCylinderHeight;
    const double t = 2 * M_PI * (i + (interior ? jitter_amount * jitter(i, j, 0) : 0)) / kCylinderAround;
    const double z = kCylinderLength * (j + (interior ? jitter_amount * jitter(i, j, 1) : 0)) / kCylinderHeight;
    return Vec3(std::cos(t), std::sin(t), z);
  }));
  mark(quads, cylinder_rim, {});
  return quads;
}

double min_sj(const QuadModel& model) {
  double sj = std::numeric_limits<double>::max();
  for (auto f : model.mesh.faces()) sj = std::min(sj, scaled_jacobian(model.mesh, f));
  return sj;
}

bool all_quad(const QuadModel& model) {
  for (auto f : model.mesh.faces())
    if (model.mesh.valence(f) != 4) return false;
  return true;
}

// Bottom row x0 a v b y0 on y = 0, top row d c e on y = 1: the middle quad
// (a, v, b, c) has a straight angle at v.
MeshSoup flat_quad_row() {
  MeshSoup soup;
  soup.points = {Vec3(-2, 0, 0), Vec3(-1, 0, 0), Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0),
                 Vec3(-2, 1, 0), Vec3(0, 1, 0),  Vec3(2, 1, 0)};
  soup.add_face({0, 1, 6, 5});
  soup.add_face({1, 2, 3, 6});
  soup.add_face({3, 4, 7, 6});
  return soup;
}

}  // namespace

TEST_CASE("a jittered planar grid smooths back to a near-regular grid", "[smooth]") {
  const int n = 8;
  const double h = 1.0 / n;
  QuadModel quads = build_model<PolyMesh>(quad_grid(n, n, false, [&](int i, int j) {
    const bool interior = i > 0 && i < n && j > 0 && j < n;
    const double dx = interior ? 0.3 * h * jitter(i, j, 0) : 0, dy = interior ? 0.3 * h * jitter(i, j, 1) : 0;
    return Vec3(i * h + dx, j * h + dy, 0);
  }));
  mark(quads, rectangle_sides(1, 0, 1), rectangle_corners(0, 1, 0, 1));
  const Model t0 = rectangle_t0(0, 1, 0, 1, 5);
  std::vector<Vec3> boundary_before;
  for (auto v : quads.mesh.vertices())
    if (quads.mesh.is_boundary(v)) boundary_before.push_back(quads.mesh.point(v));
  const double before = min_sj(quads);
  REQUIRE(before < 0.8);

  SmoothOptions options;
  options.iterations = 30;
  SmoothReport report;
  smooth_quads(quads, t0, options, &report);

  CHECK(report.sj_min_before == Approx(before));
  CHECK(min_sj(quads) > 0.9);
  CHECK(report.sj_min_after == Approx(min_sj(quads)));
  CHECK(report.doublets_removed == 0);
  CHECK(report.flat_boundary_fixed == 0);
  CHECK(quads.mesh.n_faces() == n * n);
  std::size_t k = 0;
  for (auto v : quads.mesh.vertices()) {
    CHECK(std::abs(quads.mesh.point(v)[2]) < 1e-12);
    if (quads.mesh.is_boundary(v)) CHECK((quads.mesh.point(v) - boundary_before[k++]).norm() < 1e-12);
  }
}

TEST_CASE("a jittered grid on a cylinder stays on the cylinder T0", "[smooth]") {
  const Model t0 = cylinder_t0();
  QuadModel quads = jittered_cylinder_grid(0.25);
  const double before = min_sj(quads);

  SmoothOptions options;
  options.iterations = 5;
  SmoothReport report;
  smooth_quads(quads, t0, options, &report);

  CHECK(min_sj(quads) > before);
  CHECK(min_sj(quads) > 0.9);
  CHECK(report.inverted_after == 0);
  const TriangleTree tree(t0.mesh);
  const double tolerance = 1e-9 * tree.bbox_diagonal();
  for (auto v : quads.mesh.vertices()) CHECK(tree.closest(quads.mesh.point(v)).distance < tolerance);
}

TEST_CASE("one projector serves the smoothing and the regularization as their own ones do", "[smooth]") {
  const Model t0 = cylinder_t0();
  QuadModel own = jittered_cylinder_grid(0.3), shared = jittered_cylinder_grid(0.3);
  const double before = min_sj(own);
  SmoothReport own_report, shared_report;
  smooth_quads(own, t0, {}, &own_report);
  const RegularizeReport own_regularized = regularize_quads(own, t0);
  const T0Projector projector(t0);
  smooth_quads(shared, t0, {}, &shared_report, &projector);
  const RegularizeReport shared_regularized = regularize_quads(shared, t0, {}, &projector);

  CHECK(own_report.moves_undone == shared_report.moves_undone);
  CHECK(own_report.evaluations == shared_report.evaluations);
  CHECK(own_report.evaluations > 0);
  CHECK(own_regularized.deviation_after == shared_regularized.deviation_after);
  REQUIRE(own.mesh.n_vertices() == shared.mesh.n_vertices());
  REQUIRE(own.mesh.n_faces() == shared.mesh.n_faces());
  CHECK(own.mesh.n_faces() == static_cast<std::size_t>(kCylinderAround * kCylinderHeight));
  for (auto v : own.mesh.vertices()) CHECK(own.mesh.point(v) == shared.mesh.point(VertexHandle(v.idx())));
  CHECK(min_sj(shared) > before);
}

TEST_CASE("a doublet is merged into one quad", "[smooth]") {
  // A 3 x 3 grid whose middle quad (a, x, b, y) is split into two quads
  // (a, x, b, v) and (b, y, a, v) around a valence-2 vertex v.
  MeshSoup soup;
  for (int j = 0; j <= 3; ++j)
    for (int i = 0; i <= 3; ++i) soup.points.push_back(Vec3(i / 3.0, j / 3.0, 0));
  auto id = [](int i, int j) { return j * 4 + i; };
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i)
      if (i != 1 || j != 1) soup.add_face({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  soup.points.push_back(Vec3(0.5, 0.5, 0));
  const int v = 16, a = id(1, 1), x = id(2, 1), b = id(2, 2), y = id(1, 2);
  soup.add_face({a, x, b, v});
  soup.add_face({b, y, a, v});
  QuadModel quads = build_model<PolyMesh>(soup);
  mark(quads, rectangle_sides(1, 0, 1), rectangle_corners(0, 1, 0, 1));
  REQUIRE(quads.mesh.n_vertices() == 17);
  REQUIRE(quads.mesh.n_faces() == 10);
  REQUIRE(min_sj(quads) < 1e-9);  // the straight angle of the doublet at v

  SmoothReport report;
  smooth_quads(quads, rectangle_t0(0, 1, 0, 1, 3), {}, &report);

  CHECK(report.doublets_removed == 1);
  CHECK(quads.mesh.n_vertices() == 16);
  CHECK(quads.mesh.n_faces() == 9);
  CHECK(all_quad(quads));
  for (auto w : quads.mesh.vertices())
    if (!quads.mesh.is_boundary(w)) CHECK(quads.mesh.valence(w) == 4);
  CHECK(min_sj(quads) > 0.99);
  CHECK(quads.num_model_vertices == 16);
}

TEST_CASE("a Laplacian move that would invert a quad is undone", "[smooth]") {
  // v's edge neighbours n0..n3 make a dart: their centre (0.05, 0) lies left
  // of n2 = (0.2, 0), outside the kernel of v's star.
  MeshSoup soup;
  soup.points = {Vec3(0.5, 0, 0),                                                    // v
                 Vec3(2, 0, 0),     Vec3(-1, 1, 0),    Vec3(0.2, 0, 0), Vec3(-1, -1, 0),  // n0..n3
                 Vec3(1, 1.2, 0),   Vec3(-0.6, 0.2, 0), Vec3(-0.6, -0.2, 0), Vec3(1, -1.2, 0)};  // d0..d3
  soup.add_face({0, 1, 5, 2});
  soup.add_face({0, 2, 6, 3});
  soup.add_face({0, 3, 7, 4});
  soup.add_face({0, 4, 8, 1});
  QuadModel quads = build_model<PolyMesh>(soup);
  for (auto f : quads.mesh.faces()) quads.mesh.property(quads.f_surface, f) = 0;
  const Model t0 = rectangle_t0(-3, 3, -3, 3, 2);
  const double before = min_sj(quads);
  REQUIRE(before > 0);
  // The Laplacian target really inverts the quad (v, n1, d1, n2).
  const Vec3 target = (soup.points[1] + soup.points[2] + soup.points[3] + soup.points[4]) / 4;
  CHECK(scaled_jacobian(target, soup.points[2], soup.points[6], soup.points[3]) < 0);

  SmoothReport report;
  smooth_quads(quads, t0, {}, &report);

  CHECK(report.moves_undone == 1);
  CHECK(quads.mesh.point(VertexHandle(0)) == Vec3(0.5, 0, 0));
  CHECK(min_sj(quads) == Approx(before));
  CHECK(report.inverted_after == 0);
}

TEST_CASE("a flat quad at a boundary vertex is split so the vertex gets two quads", "[smooth]") {
  // flat_quad_row: the middle quad has a straight angle at v = (0, 0).
  QuadModel quads = build_model<PolyMesh>(flat_quad_row());
  mark(quads, rectangle_sides(2, 0, 1), rectangle_corners(-2, 2, 0, 1));
  const double before = min_sj(quads);
  REQUIRE(std::abs(before) < 1e-12);

  SmoothReport report;
  smooth_quads(quads, rectangle_t0(-2, 2, 0, 1, 4), {}, &report);

  CHECK(report.flat_boundary_fixed == 1);
  CHECK(quads.mesh.n_faces() == 5);
  CHECK(quads.mesh.n_vertices() == 10);
  CHECK(all_quad(quads));
  CHECK(min_sj(quads) > 0.2);
  CHECK(report.inverted_after == 0);
  for (auto w : quads.mesh.vertices()) {
    CHECK(std::abs(quads.mesh.point(w)[2]) < 1e-12);
    // Every boundary vertex now has two quads, or is a corner or c.
    if (quads.mesh.is_boundary(w) && !quads.is_corner(w) && quads.mesh.point(w)[1] < 0.5)
      CHECK(quads.mesh.valence(w) == 3);
  }
  // The curve marks survive the remeshing: 4 bottom, 1 right, 2 top and 1 left edges.
  int curve_edges = 0;
  for (auto e : quads.mesh.edges()) curve_edges += quads.is_curve(e);
  CHECK(curve_edges == 4 + 1 + 2 + 1);
}

TEST_CASE("a flat quad at a corner is split so the corner gets two quads", "[smooth]") {
  // flat_quad_row again, but v = (0, 0) is a corner between two
  // bottom curves (x < 0: curve 4, x > 0: curve 0): the split does not move
  // v, so corners take it too (the inner-quad split would make five quads
  // of the flat one instead).
  QuadModel quads = build_model<PolyMesh>(flat_quad_row());
  const auto sides = rectangle_sides(2, 0, 1);
  auto curve_of = [&](const Vec3& m) { return sides(m) == 0 && m[0] < 0 ? 4 : sides(m); };
  std::vector<Vec3> corners = rectangle_corners(-2, 2, 0, 1);
  corners.push_back(Vec3(0, 0, 0));
  mark(quads, curve_of, corners);
  Model t0 = rectangle_t0(-2, 2, 0, 1, 4);
  mark(t0, curve_of, corners);
  int marked = 0;
  for (auto w : quads.mesh.vertices()) marked += quads.is_corner(w) && quads.mesh.point(w) == Vec3(0, 0, 0);
  REQUIRE(marked == 1);
  REQUIRE(std::abs(min_sj(quads)) < 1e-12);

  SmoothReport report;
  smooth_quads(quads, t0, {}, &report);

  CHECK(report.flat_boundary_fixed == 1);
  CHECK(report.inner_splits == 0);
  CHECK(quads.mesh.n_faces() == 5);
  CHECK(quads.mesh.n_vertices() == 10);
  CHECK(all_quad(quads));
  CHECK(min_sj(quads) > 0.2);
  CHECK(report.inverted_after == 0);
  for (auto w : quads.mesh.vertices())
    if (quads.mesh.point(w) == Vec3(0, 0, 0)) CHECK(quads.mesh.valence(w) == 3);
}

TEST_CASE("smoothing refuses a polygon that is not a quad", "[smooth]") {
  MeshSoup soup;
  soup.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0.5, 1.5, 0), Vec3(0, 1, 0)};
  soup.add_face({0, 1, 2, 3, 4});
  QuadModel quads = build_model<PolyMesh>(soup);
  CHECK_THROWS_AS(smooth_quads(quads, rectangle_t0(-1, 2, -1, 2, 2)), InputError);
}

TEST_CASE("an inverted quad pair is re-split along another hexagon diagonal", "[smooth]") {
  // A hexagon H0..H5, reflex at H1: its split along H0-H3 has the inverted quad
  // (H0, H1, H2, H3); along H1-H4 both quads are convex. Every vertex is a
  // corner, so only an edge rotation can help.
  MeshSoup soup;
  soup.points = {Vec3(2, 0, 0),   Vec3(0.5, 0.3, 0), Vec3(-1, 1.7, 0),
                 Vec3(-2, 0, 0),  Vec3(-1, -1.7, 0), Vec3(1, -1.7, 0)};
  soup.add_face({0, 1, 2, 3});
  soup.add_face({3, 4, 5, 0});
  QuadModel quads = build_model<PolyMesh>(soup);
  mark(quads, [](const Vec3&) { return 0; }, soup.points);
  for (auto v : quads.mesh.vertices()) quads.set_label(v, v.idx() % 2);
  REQUIRE(scaled_jacobian(soup.points[0], soup.points[1], soup.points[2], soup.points[3]) < 0);
  REQUIRE(scaled_jacobian(soup.points[1], soup.points[2], soup.points[3], soup.points[4]) > 0.2);
  REQUIRE(scaled_jacobian(soup.points[4], soup.points[5], soup.points[0], soup.points[1]) > 0.2);

  SmoothReport report;
  smooth_quads(quads, rectangle_t0(-3, 3, -3, 3, 2), {}, &report);

  CHECK(report.edges_rotated == 1);
  CHECK(report.inverted_after == 0);
  REQUIRE(quads.mesh.n_faces() == 2);
  CHECK(quads.mesh.n_vertices() == 6);
  CHECK(all_quad(quads));
  CHECK(min_sj(quads) > 0.2);
  for (int i = 0; i < 6; ++i) CHECK(quads.mesh.point(VertexHandle(i)) == soup.points[i]);
  // The new diagonal H1-H4 is the one interior edge, joins opposite labels, and
  // the six hexagon sides keep their curve.
  int curve_edges = 0;
  for (auto e : quads.mesh.edges()) {
    CHECK(quads.label(e.v0()) != quads.label(e.v1()));
    if (quads.mesh.is_boundary(e)) {
      CHECK(quads.curve(e) == 0);
      ++curve_edges;
    } else {
      CHECK(quads.curve(e) == QuadModel::kNone);
      const int a = std::min(e.v0().idx(), e.v1().idx()), b = std::max(e.v0().idx(), e.v1().idx());
      CHECK(a == 1);
      CHECK(b == 4);
    }
  }
  CHECK(curve_edges == 6);
}

namespace {

// The flat quads that pairing cannot avoid: C1 = (0, 0) and C2 = (2, 0) are
// corners, S = (1, 0) a curve Steiner point between them, and the quad
// (C1, S, C2, X) has every side on a curve, so no vertex move and no hexagon
// fix can give S a second quad. The sides are curves 0 (C1-S-C2), 1 (C2-X)
// and 2 (X-C1); C1, C2 and X are corners.
int triangle_side(const Vec3& m) {
  if (std::abs(m[1]) < 1e-9) return 0;
  return m[0] > 1 ? 1 : 2;
}
const std::vector<Vec3> kTriangle = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(1, 1.5, 0)};

}  // namespace

TEST_CASE("a quad flat at a Steiner point between curves gets an inner quad", "[smooth]") {
  MeshSoup soup;
  soup.points = {kTriangle[0], Vec3(1, 0, 0), kTriangle[1], kTriangle[2]};
  soup.add_face({0, 1, 2, 3});
  QuadModel quads = build_model<PolyMesh>(soup);
  mark(quads, triangle_side, kTriangle);
  // Bipartite labels as pairing gives them.
  for (auto v : quads.mesh.vertices()) quads.set_label(v, v.idx() % 2);
  REQUIRE(std::abs(min_sj(quads)) < 1e-12);
  MeshSoup triangle;
  triangle.points = kTriangle;
  triangle.add_face({0, 1, 2});
  Model t0 = build_model<TriMesh>(triangle);
  mark(t0, triangle_side, kTriangle);

  SmoothReport report;
  smooth_quads(quads, t0, {}, &report);

  CHECK(report.flat_boundary_fixed == 0);  // no neighbour to form a hexagon with
  CHECK(report.inner_splits == 1);
  CHECK(all_quad(quads));
  CHECK(quads.mesh.n_faces() == 5);
  CHECK(quads.mesh.n_vertices() == 8);
  CHECK(min_sj(quads) > 0.2);
  CHECK(report.inverted_after == 0);
  // Curves, corners and labels kept: 2 + 1 + 1 curve edges, S has two quads.
  int curve_edges = 0;
  for (auto e : quads.mesh.edges()) {
    curve_edges += quads.is_curve(e);
    CHECK(quads.label(e.v0()) != quads.label(e.v1()));
  }
  CHECK(curve_edges == 4);
  for (auto v : quads.mesh.vertices()) {
    if (quads.is_corner(v)) CHECK(quads.mesh.point(v) == kTriangle[quads.corner(v)]);
    if (quads.mesh.point(v) == Vec3(1, 0, 0)) CHECK(quads.mesh.valence(v) == 3);
  }
}

TEST_CASE("pairing a triangle whose three sides are one-edge curves smooths to valid quads", "[smooth]") {
  // Each side is odd: three Steiner points, and the two quads of the hexagon
  // are each flat at one of them.
  MeshSoup triangle;
  triangle.points = kTriangle;
  triangle.add_face({0, 1, 2});
  Model t0 = build_model<TriMesh>(triangle);
  for (auto f : t0.mesh.faces()) t0.mesh.property(t0.f_surface, f) = 0;
  t0.num_surfaces = 1;
  for (auto e : t0.mesh.edges()) {
    const int side = triangle_side((t0.mesh.point(e.v0()) + t0.mesh.point(e.v1())) / 2);
    t0.mesh.property(t0.e_curve, e) = side;
  }
  for (auto v : t0.mesh.vertices()) t0.set_corner(v, v.idx());
  update_curves(t0);
  t0.classified = true;
  Model tri = t0;
  PairReport pair;
  QuadModel quads = pair_triangles(tri, {}, &pair);
  REQUIRE(pair.curve_steiner_points == 3);
  REQUIRE(quads.mesh.n_faces() == 2);
  REQUIRE(min_sj(quads) < 1e-12);

  SmoothReport report;
  smooth_quads(quads, t0, {}, &report);

  CHECK(report.inner_splits == 2);
  CHECK(all_quad(quads));
  CHECK(quads.mesh.n_faces() == 10);
  CHECK(min_sj(quads) > 0.2);
  CHECK(report.inverted_after == 0);
  int curve_edges = 0;
  for (auto e : quads.mesh.edges()) curve_edges += quads.is_curve(e);
  CHECK(curve_edges == 6);
}

// Three grid vertices in a row, pushed 1.3 cells to the right: the last one
// passes its right neighbour and both quads at it are bow ties. The compass
// search alone ends with one of them collapsed onto a line (sj 0), which no
// single-vertex move repairs; the joint jump of its free corners does.
TEST_CASE("a row of vertices pushed past their neighbours untangles", "[smooth]") {
  const int n = 8;
  const double h = 1.0 / n;
  QuadModel quads = build_model<PolyMesh>(quad_grid(n, n, false, [&](int i, int j) {
    const bool pushed = j == 4 && i >= 3 && i <= 5;
    return Vec3(i * h + (pushed ? 1.3 * h : 0), j * h, 0);
  }));
  mark(quads, rectangle_sides(1, 0, 1), rectangle_corners(0, 1, 0, 1));
  const Model t0 = rectangle_t0(0, 1, 0, 1, 5);
  int inverted_before = 0;
  for (auto f : quads.mesh.faces()) inverted_before += scaled_jacobian(quads.mesh, f) <= 0;
  REQUIRE(inverted_before == 2);

  SmoothOptions options;
  options.iterations = 0;  // the untangling step alone
  SmoothReport report;
  smooth_quads(quads, t0, options, &report);

  CHECK(report.inverted_after == 0);
  CHECK(min_sj(quads) > 0.5);
  CHECK(report.inner_splits == 0);
  CHECK(report.edges_rotated == 0);
  CHECK(quads.mesh.n_faces() == n * n);
}

TEST_CASE("a quad flat at a fixed vertex goes by the collapse of its diagonal", "[smooth]") {
  // The 2 x 2 square grid of [0, 2]^2 with its centre C = (1, 1) split in two:
  // the quad Q = (C, (1, 0), A, (1, 2)) is straight at C whatever A does, and
  // C is a corner, so no move makes Q valid. Merging A into C (both label 0)
  // gives back the four unit squares.
  MeshSoup soup;
  soup.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(2, 1, 0), Vec3(2, 2, 0),
                 Vec3(1, 2, 0), Vec3(0, 2, 0), Vec3(0, 1, 0), Vec3(1, 1, 0), Vec3(1.5, 1, 0)};
  soup.add_face({0, 1, 8, 7});
  soup.add_face({7, 8, 5, 6});
  soup.add_face({8, 1, 9, 5});
  soup.add_face({1, 2, 3, 9});
  soup.add_face({9, 3, 4, 5});
  QuadModel quads = build_model<PolyMesh>(soup);
  std::vector<Vec3> corners(soup.points.begin(), soup.points.begin() + 9);
  mark(quads, rectangle_sides(2, 0, 2), corners);
  for (auto v : quads.mesh.vertices()) {
    const Vec3 p = quads.mesh.point(v);
    quads.set_label(v, static_cast<int>(std::floor(p[0] + p[1])) % 2);  // A (1.5, 1): 0 like C
  }
  REQUIRE(scaled_jacobian(soup.points[8], soup.points[1], soup.points[9], soup.points[5]) <= 1e-12);

  SmoothReport report;
  smooth_quads(quads, rectangle_t0(0, 2, 0, 2, 4), {}, &report);

  CHECK(report.diagonals_collapsed == 1);
  CHECK(report.inner_splits == 0);
  CHECK(report.inverted_after == 0);
  CHECK(quads.mesh.n_faces() == 4);
  CHECK(quads.mesh.n_vertices() == 9);
  CHECK(all_quad(quads));
  CHECK(min_sj(quads) > 0.999);
  for (auto e : quads.mesh.edges()) CHECK(quads.label(e.v0()) != quads.label(e.v1()));
  for (auto v : quads.mesh.vertices()) CHECK(quads.is_corner(v));
}

TEST_CASE("quads that cut off a tip of T0 are fitted closer to it without a lower minimum sj", "[smooth]") {
  // T0: the unit square with its middle vertex lifted into a tip of height
  // 0.01 (0.7% of the diagonal); the quads: a 5 x 5 grid on the plane, its
  // middle cell spanning the tip's whole base, the other interior vertices
  // jittered: their minimum sj is what the fit may go down to (above
  // fit_sj_floor, lowered for this).
  const double height = 0.01;
  Model t0 = rectangle_t0(0, 1, 0, 1, 10);
  for (auto v : t0.mesh.vertices())
    if ((t0.mesh.point(v) - Vec3(0.5, 0.5, 0)).norm() < 1e-9) t0.mesh.set_point(v, Vec3(0.5, 0.5, height));
  const int n = 5;
  const double h = 1.0 / n;
  QuadModel quads = build_model<PolyMesh>(quad_grid(n, n, false, [&](int i, int j) {
    const bool jittered = i > 0 && i < n && j > 0 && j < n && !((i == 2 || i == 3) && (j == 2 || j == 3));
    return Vec3(i * h + (jittered ? 0.3 * h * jitter(i, j, 0) : 0), j * h + (jittered ? 0.3 * h * jitter(i, j, 1) : 0), 0);
  }));
  mark(quads, rectangle_sides(1, 0, 1), rectangle_corners(0, 1, 0, 1));
  const double before_sj = min_sj(quads);
  const double before = hausdorff_distance(quads.mesh, t0.mesh).b_to_a;
  REQUIRE(before == Approx(height).epsilon(1e-6));

  SmoothOptions options;
  options.iterations = 0;  // no Laplacian step: the fit alone moves the vertices
  options.fit_sj_floor = 0.2;
  smooth_quads(quads, t0, options);

  CHECK(all_quad(quads));
  CHECK(quads.mesh.n_faces() == n * n);
  CHECK(min_sj(quads) >= before_sj - 1e-12);
  const HausdorffDistance after = hausdorff_distance(quads.mesh, t0.mesh);
  CHECK(after.b_to_a < 0.6 * before);
  CHECK(after.a_to_b < 0.6 * before);
}
