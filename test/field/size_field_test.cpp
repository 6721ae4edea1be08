#include <catch2/catch.hpp>

#include <cmath>

#include "core/error.hpp"
#include "core/shapes.hpp"
#include "field/field_records.hpp"
#include "field/size_field.hpp"
#include "field_test_shapes.hpp"

using namespace lq;
using lq::test::build;
using lq::test::mark_surface_boundaries;

namespace {

SizeOptions uniform_only(double size) {
  SizeOptions o;
  o.size = size;
  o.curvature = false;
  o.small_features = false;
  return o;
}

// Neighbouring sizes obey h_j <= h_i + (g - 1) d_ij.
void check_graded(const Model& model, const SizeField& sizes, double gradation) {
  for (auto e : model.mesh.edges()) {
    const double d = model.mesh.calc_edge_length(e);
    CHECK(std::fabs(sizes.at(e.v0()) - sizes.at(e.v1())) <= (gradation - 1) * d + 1e-12);
  }
}

VertexHandle nearest_vertex(const Model& model, const Vec3& p) {
  VertexHandle best;
  for (auto v : model.mesh.vertices())
    if (!best.is_valid() || (model.mesh.point(v) - p).norm() < (model.mesh.point(best) - p).norm()) best = v;
  return best;
}

}  // namespace

TEST_CASE("uniform size: absolute, relative, from a quad count", "[size]") {
  Model cube = build(shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1), 4));
  mark_surface_boundaries(cube);
  const SizeField absolute = compute_size_field(cube, uniform_only(0.1));
  CHECK(absolute.min() == 0.1);
  CHECK(absolute.max() == 0.1);

  SizeOptions relative = uniform_only(0);
  relative.size_rel = 0.02;
  CHECK(compute_size_field(cube, relative).max() == Approx(0.02 * std::sqrt(3.0)));

  SizeOptions quads = uniform_only(0);
  quads.quads = 600;  // area 6: h = 0.1
  const SizeField from_count = compute_size_field(cube, quads);
  CHECK(from_count.min() == Approx(0.1));
  CHECK(from_count.max() == Approx(0.1));

  // Interpolation in a face is linear in the barycentric coordinates.
  const FaceHandle f(0);
  CHECK(absolute.size_at(f, Vec3(0.2, 0.3, 0.5)) == Approx(0.1));
}

TEST_CASE("curvature: 2 pi r / n_c on a sphere and along a circle", "[size]") {
  const Model sphere = build(shapes::sphere(1, 12));
  SizeOptions o = uniform_only(1.0);
  o.curvature = true;
  o.gradation = 0;
  const SizeField sizes = compute_size_field(sphere, o);
  const double expected = 2 * M_PI / 16;
  CHECK(sizes.min() > 0.75 * expected);
  CHECK(sizes.max() < 1.25 * expected);

  // A flat annulus-free case: the open cylinder's boundary circles are curves
  // of radius 0.5; the surface curves too (radius 0.5): both bound h.
  const Model tube = build(shapes::cylinder(0.5, 1, 64, 8));
  o.points_per_turn = 32;
  const SizeField tube_sizes = compute_size_field(tube, o);
  for (auto v : tube.mesh.vertices()) CHECK(tube_sizes.at(v) == Approx(2 * M_PI * 0.5 / 32).epsilon(0.05));
}

TEST_CASE("small features: thin walls and short curves", "[size]") {
  // A plate 1 x 1 x 0.05: rays from the top hit the bottom 0.05 below.
  Model plate = build(shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 0.05), 8));
  mark_surface_boundaries(plate);
  SizeOptions o = uniform_only(0.5);
  o.small_features = true;
  const SizeField sizes = compute_size_field(plate, o);
  const VertexHandle centre = nearest_vertex(plate, Vec3(0.5, 0.5, 0.05));
  CHECK(sizes.at(centre) == Approx(0.025).epsilon(1e-9));
  for (auto v : plate.mesh.vertices()) {
    const Vec3 p = plate.mesh.point(v);
    bool on_curve = false;
    for (auto e : v.edges()) on_curve |= plate.is_curve(e);
    if (!on_curve && (p[2] == 0.05 || p[2] == 0)) CHECK(sizes.at(v) <= 0.025 + 1e-12);  // inside top and bottom
  }
  // Without the thickness bound and the curve bound the centre keeps the request.
  o.small_features = false;
  CHECK(compute_size_field(plate, o).at(centre) == Approx(0.5));

  // The boundary of the unit square is one closed curve 4 long: h <= 2 on it,
  // however large the request; inside no ray meets anything.
  Model square = build(shapes::square(4));
  mark_surface_boundaries(square);
  REQUIRE(square.curves.size() == 1);
  SizeOptions big = uniform_only(10);
  big.small_features = true;
  big.gradation = 0;
  const SizeField square_sizes = compute_size_field(square, big);
  for (auto v : square.mesh.vertices()) CHECK(square_sizes.at(v) == (square.mesh.is_boundary(v) ? 2.0 : 10.0));
  CHECK(curve_segments(1.0, 0.3) == 3);
  CHECK(curve_segments(0.1, 1.0) == 2);
}

TEST_CASE("gradation: a Dijkstra sweep from the smallest size", "[size]") {
  Model square = build(shapes::square(10));
  const VertexHandle corner = nearest_vertex(square, Vec3(0, 0, 0));
  SizeOptions o = uniform_only(0);
  o.prescribed.assign(square.num_model_vertices, 1.0);
  o.prescribed[square.model_vertex(corner)] = 0.01;
  const SizeField sizes = compute_size_field(square, o);
  check_graded(square, sizes, 1.3);
  // Along the x axis the shortest edge path is straight: h = 0.01 + 0.3 x.
  for (double x : {0.1, 0.5, 1.0})
    CHECK(sizes.at(nearest_vertex(square, Vec3(x, 0, 0))) == Approx(0.01 + 0.3 * x));
  CHECK(sizes.min() == 0.01);

  o.size_min = 0.05;
  o.size_max = 0.2;
  const SizeField clamped = compute_size_field(square, o);
  CHECK(clamped.min() == 0.05);
  CHECK(clamped.max() == 0.2);
  check_graded(square, clamped, 1.3);
}

TEST_CASE("adaptations together stay graded and positive", "[size]") {
  Model two = build(shapes::two_boxes(4));
  mark_surface_boundaries(two);
  SizeOptions o;
  o.size = 0.3;
  const SizeField sizes = compute_size_field(two, o);
  CHECK(sizes.min() > 0);
  CHECK(sizes.max() <= 0.3);
  check_graded(two, sizes, 1.3);
  // Copies of a vertex on the non-manifold curve share one size.
  for (auto v : two.mesh.vertices())
    two.for_each_copy(v, [&](VertexHandle c) { CHECK(sizes.at(c) == sizes.at(v)); });
}

TEST_CASE("size records and prescribed size files", "[size]") {
  const Model square = build(shapes::square(3));
  const int n = square.num_model_vertices;
  std::vector<std::string> plain, records;
  for (int v = 0; v < n; ++v) {
    plain.push_back(std::to_string(0.1 + 0.01 * v));
    records.push_back("size " + std::to_string(v) + " " + std::to_string(0.1 + 0.01 * v));
  }
  const std::vector<double> a = parse_sizes(plain, square, "plain");
  const std::vector<double> b = parse_sizes(records, square, "records");
  REQUIRE(a.size() == static_cast<std::size_t>(n));
  CHECK(a == b);
  CHECK(a[3] == Approx(0.13));

  SizeOptions o = uniform_only(0);
  o.prescribed = a;
  const SizeField sizes = compute_size_field(square, o);
  const SizeField back = size_field_from_records(size_field_records(sizes, square), square, "back");
  CHECK(back.sizes() == sizes.sizes());

  std::vector<std::string> missing = records;
  missing.pop_back();
  CHECK_THROWS_AS(parse_sizes(missing, square, "missing"), InputError);
  CHECK_THROWS_AS(parse_sizes({"size 0 -1"}, square, "negative"), InputError);
  std::vector<std::string> twice = records;
  twice.push_back(records[0]);
  CHECK_THROWS_AS(parse_sizes(twice, square, "twice"), InputError);
  CHECK_THROWS_AS(read_size_file("/nonexistent/sizes.txt", square), InputError);

  SizeOptions bad = uniform_only(0.1);
  bad.gradation = 0.5;
  CHECK_THROWS_AS(compute_size_field(square, bad), InputError);
  bad = uniform_only(-1);
  CHECK_THROWS_AS(compute_size_field(square, bad), InputError);
  bad = uniform_only(0.1);
  bad.size_min = 1, bad.size_max = 0.5;
  CHECK_THROWS_AS(compute_size_field(square, bad), InputError);
}
