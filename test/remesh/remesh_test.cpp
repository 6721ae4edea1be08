#include <catch2/catch.hpp>

#include <cmath>
#include <set>
#include <tuple>

#include "core/error.hpp"
#include "core/shapes.hpp"
#include "remesh_checks.hpp"

using namespace lq;
using namespace lq::remesh_test;

namespace {

// A checkerboard grid of m x m cells on the unit square.
std::vector<std::pair<Vec3, int>> square_grid(int m) {
  std::vector<std::pair<Vec3, int>> p;
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i <= m; ++i) p.push_back({Vec3(double(i) / m, double(j) / m, 0), (i + j) % 2});
  return p;
}

// The lattice points of spacing 1/m on the faces of a union of unit cubes,
// labelled by the parity of their integer coordinates.
std::vector<std::pair<Vec3, int>> lattice_on(const Model& t0, int m, const Vec3& lo, const Vec3& hi) {
  std::vector<std::pair<Vec3, int>> p;
  const TriangleTree tree(t0.mesh);
  const int n[3] = {int(std::lround((hi[0] - lo[0]) * m)), int(std::lround((hi[1] - lo[1]) * m)),
                    int(std::lround((hi[2] - lo[2]) * m))};
  for (int i = 0; i <= n[0]; ++i)
    for (int j = 0; j <= n[1]; ++j)
      for (int k = 0; k <= n[2]; ++k) {
        const Vec3 x = lo + Vec3(i, j, k) / m;
        if (tree.closest(x).distance < 1e-12) p.push_back({x, (i + j + k) % 2});
      }
  return p;
}

RemeshResult remesh_copy(const Model& t0, Model& t1, const PointSet& points, const RemeshOptions& options = {}) {
  t1 = t0;
  return remesh_to_points(t1, points, options);
}

}  // namespace

TEST_CASE("a checkerboard grid on the square: every original vertex replaced", "[remesh]") {
  const Model t0 = classified(shapes::square(7));
  const PointSet points = point_set(t0, square_grid(10));
  REQUIRE(points.num_curve_points == 4 + 4 * 9);
  Model t1;
  const RemeshResult result = remesh_copy(t0, t1, points);
  check_t1(t0, t1, points, result);
  CHECK(result.report.originals == 64 - 4);
  CHECK(result.report.points_inserted == 121);
  CHECK(t1.mesh.n_vertices() == 121);
  CHECK(t1.mesh.n_faces() == 200);
  CHECK(curve_edge_counts(t1) == std::vector<int>(4, 10));
  CHECK(right_angled_fraction(t1.mesh, 1) == 1.0);  // the grid cells, halved
  // The hypotenuses join same-label vertices: no monochromatic triangle.
  int mono = 0;
  for (auto f : t1.mesh.faces()) {
    std::set<int> labels;
    for (auto v : t1.mesh.fv_range(f)) labels.insert(t1.label(v));
    mono += labels.size() == 1 ? 1 : 0;
  }
  CHECK(mono == 0);
}

TEST_CASE("kites of a checkerboard grid: the diagonal that makes both halves right-angled", "[remesh]") {
  // Every interior point with both indices odd moves by 0.3 of a cell towards
  // +x +y: the cell below-left of it becomes a kite that one diagonal (through
  // the moved point, 103 degrees opposite it on both sides) halves into two
  // right-angled triangles and the other (the Delaunay one: 90 and 64
  // degrees) into one. Both diagonals join same-label points, so pairing
  // makes the same quad either way and the remesher takes the right-angled
  // one; not at the boundary (kites with a corner on it), where the diagonal
  // decides pairing's fans.
  const int m = 10;
  std::vector<std::pair<Vec3, int>> grid = square_grid(m);
  for (int j = 1; j < m; j += 2)
    for (int i = 1; i < m; i += 2) grid[j * (m + 1) + i].first += Vec3(0.3, 0.3, 0) / m;
  const Model t0 = classified(shapes::square(7));
  const PointSet points = point_set(t0, grid);
  Model t1;
  const RemeshResult result = remesh_copy(t0, t1, points);
  check_t1(t0, t1, points, result, {true, 1.0, 0.75});  // 0.625 with the Delaunay diagonals
  const auto vertex_at = [&](const Vec3& x) -> VertexHandle {
    for (auto v : t1.mesh.vertices())
      if ((t1.mesh.point(v) - x).norm() < 1e-9) return v;
    return VertexHandle();
  };
  int inner_kites = 0, split_right = 0;
  for (int j = 3; j < m; j += 2)
    for (int i = 3; i < m; i += 2) {
      ++inner_kites;
      const VertexHandle apex = vertex_at(grid[j * (m + 1) + i].first);
      const VertexHandle base = vertex_at(grid[(j - 1) * (m + 1) + i - 1].first);
      split_right += t1.mesh.find_halfedge(apex, base).is_valid() ? 1 : 0;
    }
  CHECK(inner_kites == 16);
  CHECK(split_right == inner_kites);
}

TEST_CASE("a box: curve points on its 12 edges, surface points on its 6 faces", "[remesh]") {
  const Model t0 = classified(shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1), 3));
  const PointSet points = point_set(t0, lattice_on(t0, 4, Vec3(0, 0, 0), Vec3(1, 1, 1)));
  REQUIRE(points.points.size() == 6 * 16 + 2);  // 6 m^2 + 2 lattice points on a cube's surface
  Model t1;
  const RemeshResult result = remesh_copy(t0, t1, points);
  check_t1(t0, t1, points, result);
  CHECK(t1.mesh.n_vertices() == 98);
  CHECK(t1.mesh.n_faces() == 6 * 32);
  CHECK(curve_edge_counts(t1) == std::vector<int>(12, 4));
}

TEST_CASE("two boxes: the shared square's curves stay conforming on their three sheets", "[remesh]") {
  const Model t0 = classified(shapes::two_boxes(3));
  const PointSet points = point_set(t0, lattice_on(t0, 4, Vec3(0, 0, 0), Vec3(2, 1, 1)));
  Model t1;
  const RemeshResult result = remesh_copy(t0, t1, points);
  check_t1(t0, t1, points, result);
  CHECK(count_nonmanifold_edges(t1) == 4 * 4);
  const std::vector<int> counts = curve_edge_counts(t1);
  CHECK(std::count(counts.begin(), counts.end(), 4) == int(counts.size()));
  // Conforming: every model edge of the shared square has exactly 3 faces.
  CHECK(t1.num_model_vertices == int(points.points.size()));
}

// Points 9 degrees apart around, never on a T0 vertex (7.5 degrees apart):
// their chords stay within 0.14% of the diagonal of the faceted tube, under the
// remesher's tolerance (0.18%).
TEST_CASE("a cylinder: two boundary loops, points projected onto the faceted tube", "[remesh]") {
  const Model t0 = classified(shapes::cylinder(1, 2, 48, 6));
  std::vector<std::pair<Vec3, int>> positions;
  const int around = 40, rows = 9;
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i < around; ++i) {
      const double a = 2 * M_PI * (i + 0.25) / around;
      positions.push_back({Vec3(std::cos(a), std::sin(a), 2.0 * j / rows), (i + j) % 2});
    }
  const PointSet points = point_set(t0, positions);
  REQUIRE(points.num_curve_points == 2 * around);
  Model t1;
  const RemeshResult result = remesh_copy(t0, t1, points);
  check_t1(t0, t1, points, result, {true, 1.0, 0.8});
  CHECK(t1.mesh.n_vertices() == positions.size());
}

TEST_CASE("termination and validity with points nearly on vertices, edges and each other", "[remesh]") {
  const Model t0 = classified(shapes::square(6));
  std::vector<std::pair<Vec3, int>> positions = square_grid(8);
  const double tiny[] = {1e-14, 1e-9, 1e-6, 1e-4};
  int label = 0;
  for (double d : tiny) {
    positions.push_back({Vec3(1.0 / 6 + d, 2.0 / 6, 0), label});        // at a T0 vertex
    positions.push_back({Vec3(2.0 / 6 + d, 0.5 + 0.3 / 6, 0), label});  // on a T0 grid line
    positions.push_back({Vec3(3.0 / 8 + d, 3.0 / 8 + 0.5 * d, 0), label});  // on another point
    positions.push_back({Vec3(0.31 + 1e3 * d, d, 0), label});          // next to the curve y = 0
    label = 1 - label;
  }
  const PointSet points = point_set(t0, positions);
  Model t1;
  const RemeshResult result = remesh_copy(t0, t1, points);
  const RemeshReport& r = result.report;
  CHECK(r.points_inserted + r.points_snapped + r.points_merged == int(positions.size()));
  CHECK(r.points_merged >= 1);  // 1e-14 away from a grid point
  CHECK(r.passes <= RemeshOptions{}.max_passes);
  check_t1(t0, t1, points, result, {false, 0.9, 0.5});
  for (auto f : t1.mesh.faces()) CHECK(t1.mesh.calc_face_normal(f)[2] > 0);
}

TEST_CASE("bad points are input errors", "[remesh]") {
  const Model t0 = classified(shapes::square(2));
  PointSet points;
  GeneratedPoint p;
  p.kind = PointKind::surface;
  p.face = FaceHandle(1000);
  points.points.push_back(p);
  Model t1 = t0;
  CHECK_THROWS_AS(remesh_to_points(t1, points), InputError);
  points.points[0].face = FaceHandle(0);
  points.points[0].label = 7;
  t1 = t0;
  CHECK_THROWS_AS(remesh_to_points(t1, points), InputError);
}
