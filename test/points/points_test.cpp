#include <catch2/catch.hpp>

#include <cmath>

#include "core/error.hpp"
#include "core/shapes.hpp"
#include "field/cross_field.hpp"
#include "field/size_field.hpp"
#include "points/points.hpp"
#include "points_checks.hpp"

using namespace lq;
using lq::test::classified;

namespace {

SizeField uniform(const Model& model, double h) { return SizeField(model, std::vector<double>(model.mesh.n_vertices(), h)); }

// Points q at p + h a (a = +-x, +-y) within 10% of h.
std::vector<int> axis_neighbours(const PointSet& set, const GeneratedPoint& p, double h) {
  std::vector<int> found;
  for (const Vec3& a : {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0)})
    for (std::size_t i = 0; i < set.points.size(); ++i)
      if ((set.points[i].position - p.position - h * a).norm() < 0.1 * h) {
        found.push_back(static_cast<int>(i));
        break;
      }
  return found;
}

void check_square_grid(int cells, double h, int per_side) {
  const Model model = classified(shapes::square(cells));
  REQUIRE(model.curves.size() == 4);
  const CrossField cross = compute_cross_field(model);
  const SizeField size = uniform(model, h);
  PointReport report;
  const PointSet set = generate_points(model, cross, size, {}, &report);
  CHECK(report.corner_points == 4);
  CHECK(report.curve_points == 4 * (per_side - 1));
  CHECK(report.surface_points == (per_side - 1) * (per_side - 1));
  CHECK(set.num_curve_points == 4 * per_side);
  CHECK(set.points.size() == static_cast<std::size_t>((per_side + 1) * (per_side + 1)));
  int complete = 0, interior = 0, grid_edges = 0, same_label = 0;
  for (const GeneratedPoint& p : set.points) {
    if (p.kind != PointKind::surface) continue;
    ++interior;
    const std::vector<int> n = axis_neighbours(set, p, h);
    complete += n.size() == 4 ? 1 : 0;
    for (int q : n) ++grid_edges, same_label += set.points[q].label == p.label ? 1 : 0;
  }
  CHECK(complete >= 0.95 * interior);
  CHECK(complete == interior);  // the field is exactly the axes: a perfect grid
  CHECK(grid_edges == 4 * interior);
  CHECK(same_label == 0);  // a checkerboard
  // From the boundary too: a curve point and its grid neighbours have opposite labels.
  int boundary_same = 0;
  for (const GeneratedPoint& p : set.points)
    if (p.kind != PointKind::surface)
      for (int q : axis_neighbours(set, p, h)) boundary_same += set.points[q].label == p.label ? 1 : 0;
  CHECK(boundary_same == 0);
  test::check_on_t0(model, set, 1e-12);
  test::check_curves_and_corners(model, set);
  CHECK(test::check_exclusion(model, cross, size, set, PointOptions().alpha) > 0);
}

}  // namespace

TEST_CASE("square, axis field, uniform h: a checkerboard grid", "[points]") {
  SECTION("h a multiple of the T0 grid") { check_square_grid(20, 0.1, 10); }
  SECTION("h across the T0 triangles") { check_square_grid(17, 0.1, 10); }
  SECTION("coarse T0, walks over several triangles") { check_square_grid(3, 1.0 / 12, 12); }
}
