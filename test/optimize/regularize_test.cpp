#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "core/build.hpp"
#include "core/error.hpp"
#include "core/shapes.hpp"
#include "optimize/regularize.hpp"
#include "quality/quality.hpp"

using namespace lq;

namespace {

constexpr int n = 8;  // grid cells per side of the unit square

// The unit square as an n x n quad grid, faces as vertex lists that a test
// edits before building the model.
struct Grid {
  std::vector<Vec3> points;
  std::vector<std::array<int, 4>> faces;
  static int id(int i, int j) { return j * (n + 1) + i; }
  static int cell(int i, int j) { return j * n + i; }
  Grid() {
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) points.push_back(Vec3(double(i) / n, double(j) / n, 0));
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  }
};

// Boundary edges get one curve per side of the square; its four corners are corners.
template <class Mesh>
void mark_square(ModelT<Mesh>& model) {
  for (auto f : model.mesh.faces()) model.mesh.property(model.f_surface, f) = 0;
  model.num_surfaces = 1;
  for (auto e : model.mesh.edges()) {
    const Vec3 m = (model.mesh.point(e.v0()) + model.mesh.point(e.v1())) / 2;
    int curve = ModelT<Mesh>::kNone;
    if (model.mesh.is_boundary(e)) curve = m[1] < 1e-9 ? 0 : m[0] > 1 - 1e-9 ? 1 : m[1] > 1 - 1e-9 ? 2 : 3;
    model.mesh.property(model.e_curve, e) = curve;
  }
  int corner = 0;
  for (auto v : model.mesh.vertices()) {
    const Vec3& p = model.mesh.point(v);
    if ((p[0] < 1e-9 || p[0] > 1 - 1e-9) && (p[1] < 1e-9 || p[1] > 1 - 1e-9)) model.set_corner(v, corner++);
  }
  update_curves(model);
}

QuadModel build(const Grid& grid) {
  MeshSoup soup;
  soup.points = grid.points;
  for (const auto& f : grid.faces) soup.add_face(f.data(), 4);
  QuadModel quads = build_model<PolyMesh>(soup);
  mark_square(quads);
  return quads;
}

Model square_t0() {
  Model t0 = build_model<TriMesh>(shapes::square(4));
  mark_square(t0);
  return t0;
}

struct Boundary {
  std::vector<Vec3> points, corners;
  int curve_edges = 0;
};
Boundary boundary_of(const QuadModel& quads) {
  Boundary b;
  for (auto v : quads.mesh.vertices()) {
    if (quads.mesh.is_boundary(v)) b.points.push_back(quads.mesh.point(v));
    if (quads.is_corner(v)) b.corners.push_back(quads.mesh.point(v));
  }
  for (auto e : quads.mesh.edges()) b.curve_edges += quads.is_curve(e);
  // In position order: a topological change renumbers the vertices.
  auto before = [](const Vec3& p, const Vec3& q) { return std::lexicographical_compare(p.data(), p.data() + 3, q.data(), q.data() + 3); };
  std::sort(b.points.begin(), b.points.end(), before);
  std::sort(b.corners.begin(), b.corners.end(), before);
  return b;
}

// What every regularized square must show: all-quad, 0 irregular interior
// vertices, sj >= 0.3, the same boundary (curve vertices and corners in place).
void check_regular(const QuadModel& quads, const Boundary& before) {
  const QualityReport q = measure_quality(quads);
  CHECK(q.all_quad());
  CHECK(q.inverted == 0);
  CHECK(q.irregular_interior == 0);
  CHECK(q.irregular_boundary == 0);
  CHECK(q.sj_min >= 0.3);
  const Boundary after = boundary_of(quads);
  CHECK(after.curve_edges == before.curve_edges);
  REQUIRE(after.points.size() == before.points.size());
  for (std::size_t k = 0; k < after.points.size(); ++k) CHECK((after.points[k] - before.points[k]).norm() < 1e-12);
  CHECK(after.corners == before.corners);
  for (auto v : quads.mesh.vertices()) CHECK(std::abs(quads.mesh.point(v)[2]) < 1e-12);
}

// Cells (3,3) and (4,3) share the edge (4,3)-(4,4); the hexagon's other
// diagonal (5,3)-(3,4) splits it into two parallelograms.
QuadModel grid_with_a_rotated_edge() {
  Grid grid;
  using G = Grid;
  grid.faces[G::cell(3, 3)] = {G::id(3, 3), G::id(4, 3), G::id(5, 3), G::id(3, 4)};
  grid.faces[G::cell(4, 3)] = {G::id(5, 3), G::id(5, 4), G::id(4, 4), G::id(3, 4)};
  return build(grid);
}

}  // namespace

TEST_CASE("a grid with one edge rotated gets it rotated back", "[regularize]") {
  QuadModel quads = grid_with_a_rotated_edge();
  REQUIRE(measure_quality(quads).irregular_interior == 4);
  const Boundary before = boundary_of(quads);

  const RegularizeReport report = regularize_quads(quads, square_t0());
  CHECK(report.irregular_before == 4);
  CHECK(report.irregular_after == 0);
  CHECK(report.deviation_after == 0);
  CHECK(report.edges_rotated == 1);
  CHECK(quads.mesh.n_faces() == n * n);
  check_regular(quads, before);
}

TEST_CASE("the rotated edge comes back under 0, 1 or 3 relaxation iterations", "[regularize]") {
  // The relaxation's last iteration is first made unprojected as a quick
  // check, then again projected; with none, the rotation alone is checked.
  for (int iterations : {0, 1, 3}) {
    INFO("relax_iterations " << iterations);
    QuadModel quads = grid_with_a_rotated_edge();
    const Boundary before = boundary_of(quads);
    RegularizeOptions options;
    options.relax_iterations = iterations;
    const RegularizeReport report = regularize_quads(quads, square_t0(), options);
    CHECK(report.irregular_after == 0);
    CHECK(report.edges_rotated == 1);
    CHECK(report.undone == 0);
    check_regular(quads, before);
  }
}

TEST_CASE("a 3-3 diamond (a split vertex) is collapsed away", "[regularize]") {
  Grid grid;
  using G = Grid;
  // Vertex (4,4) splits into itself, moved down, and a new vertex above it:
  // the two cells above take the new vertex, the diamond fills the gap.
  const int top = static_cast<int>(grid.points.size());
  grid.points.push_back(Vec3(0.5, 0.5 + 0.3 / n, 0));
  grid.points[G::id(4, 4)] = Vec3(0.5, 0.5 - 0.3 / n, 0);
  grid.faces[G::cell(3, 4)][1] = top;
  grid.faces[G::cell(4, 4)][0] = top;
  grid.faces.push_back({G::id(3, 4), G::id(4, 4), G::id(5, 4), top});
  QuadModel quads = build(grid);
  REQUIRE(measure_quality(quads).irregular_interior == 4);  // two of valence 3, two of 5
  const Boundary before = boundary_of(quads);

  const RegularizeReport report = regularize_quads(quads, square_t0());
  CHECK(report.irregular_before == 4);
  CHECK(report.irregular_after == 0);
  CHECK(report.diagonals_collapsed == 1);
  CHECK(quads.mesh.n_faces() == n * n);
  check_regular(quads, before);
}

TEST_CASE("a doublet is merged away", "[regularize]") {
  Grid grid;
  using G = Grid;
  // Cell (2,5) cut along its diagonal (2,5)-(3,6) by a vertex near its centre.
  const int v = static_cast<int>(grid.points.size());
  grid.points.push_back(Vec3(2.5 / n, 5.5 / n, 0));
  grid.faces[G::cell(2, 5)] = {v, G::id(2, 5), G::id(3, 5), G::id(3, 6)};
  grid.faces.push_back({v, G::id(3, 6), G::id(2, 6), G::id(2, 5)});
  QuadModel quads = build(grid);
  REQUIRE(measure_quality(quads).irregular_interior == 3);  // the doublet and the diagonal's ends (5)
  const Boundary before = boundary_of(quads);

  const RegularizeReport report = regularize_quads(quads, square_t0());
  CHECK(report.doublets_removed == 1);
  CHECK(report.irregular_after == 0);
  CHECK(quads.mesh.n_faces() == n * n);
  check_regular(quads, before);
}

TEST_CASE("a collapsed diagonal (valence 6 between two 3s) is split back", "[regularize]") {
  Grid grid;
  using G = Grid;
  // Cell (3,3) collapses: corner (4,4) merges into (3,3), which moves to the cell's centre.
  grid.points[G::id(3, 3)] = Vec3(3.5 / n, 3.5 / n, 0);
  for (auto& f : grid.faces)
    for (int& v : f)
      if (v == G::id(4, 4)) v = G::id(3, 3);
  grid.faces.erase(grid.faces.begin() + G::cell(3, 3));
  QuadModel quads = build(grid);
  REQUIRE(measure_quality(quads).irregular_interior == 3);  // one of valence 6, two of 3
  const Boundary before = boundary_of(quads);

  const RegularizeReport report = regularize_quads(quads, square_t0());
  CHECK(report.irregular_before == 3);
  CHECK(report.irregular_after == 0);
  CHECK(report.vertices_split == 1);
  CHECK(quads.mesh.n_faces() == n * n);
  check_regular(quads, before);
}

TEST_CASE("an edge rotated at a curve vertex comes back without moving the curve", "[regularize]") {
  Grid grid;
  using G = Grid;
  // Cells (0,2) and (0,3) share the edge (0,3)-(1,3), whose end (0,3) is on
  // the left curve; the hexagon's diagonal (0,2)-(1,4) instead leaves (0,3)
  // one straight quad and (0,2) three.
  grid.faces[G::cell(0, 2)] = {G::id(0, 2), G::id(1, 2), G::id(1, 3), G::id(1, 4)};
  grid.faces[G::cell(0, 3)] = {G::id(1, 4), G::id(0, 4), G::id(0, 3), G::id(0, 2)};
  QuadModel quads = build(grid);
  const QualityReport q = measure_quality(quads);
  REQUIRE(q.irregular_interior == 2);
  REQUIRE(q.irregular_boundary == 2);
  const Boundary before = boundary_of(quads);

  const RegularizeReport report = regularize_quads(quads, square_t0());
  CHECK(report.deviation_before == 4);
  CHECK(report.deviation_after == 0);
  CHECK(report.edges_rotated == 1);
  CHECK(quads.mesh.n_faces() == n * n);
  check_regular(quads, before);
}

TEST_CASE("an edge rotated on a cylinder comes back, the vertices on the cylinder T0", "[regularize]") {
  const int around = 16, height = 6;
  const double r = 1, length = 2;
  auto rims = [&](auto& model) {
    for (auto f : model.mesh.faces()) model.mesh.property(model.f_surface, f) = 0;
    model.num_surfaces = 1;
    for (auto e : model.mesh.edges())
      model.mesh.property(model.e_curve, e) =
          model.mesh.is_boundary(e) ? (model.mesh.point(e.v0())[2] < length / 2 ? 0 : 1) : -1;
    update_curves(model);
  };
  Model t0 = build_model<TriMesh>(shapes::cylinder(r, length, 48, 12));
  rims(t0);
  MeshSoup soup;
  for (int j = 0; j <= height; ++j)
    for (int i = 0; i < around; ++i) {
      const double t = 2 * M_PI * i / around;
      soup.points.push_back(Vec3(r * std::cos(t), r * std::sin(t), length * j / height));
    }
  auto id = [&](int i, int j) { return j * around + i % around; };
  for (int j = 0; j < height; ++j)
    for (int i = 0; i < around; ++i) {
      // Cells (5,2) and (6,2) split their hexagon along (7,2)-(5,3) instead of (6,2)-(6,3).
      std::array<int, 4> f = {id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)};
      if (j == 2 && i == 5) f = {id(5, 2), id(6, 2), id(7, 2), id(5, 3)};
      if (j == 2 && i == 6) f = {id(7, 2), id(7, 3), id(6, 3), id(5, 3)};
      soup.add_face(f.data(), 4);
    }
  QuadModel quads = build_model<PolyMesh>(soup);
  rims(quads);
  REQUIRE(measure_quality(quads).irregular_interior == 4);

  const RegularizeReport report = regularize_quads(quads, t0);
  CHECK(report.edges_rotated == 1);
  const QualityReport q = measure_quality(quads, t0);
  CHECK(q.all_quad());
  CHECK(q.irregular_interior == 0);
  CHECK(q.sj_min > 0.9);
  CHECK(q.faces == around * height);
  // On T0, a 48-gon prism inside the circle: within its sagitta of the circle.
  const double sagitta = r * (1 - std::cos(M_PI / 48));
  for (auto v : quads.mesh.vertices()) {
    const Vec3& p = quads.mesh.point(v);
    CHECK(std::hypot(p[0], p[1]) <= r + 1e-12);
    CHECK(std::hypot(p[0], p[1]) >= r - sagitta - 1e-12);
  }
}

TEST_CASE("a face that is not a quad is refused", "[regularize]") {
  MeshSoup soup = shapes::square(2);
  QuadModel tris = build_model<PolyMesh>(soup);
  mark_square(tris);
  CHECK_THROWS_AS(regularize_quads(tris, square_t0()), InputError);
}
