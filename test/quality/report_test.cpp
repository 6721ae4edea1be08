#include <catch2/catch.hpp>

#include <cmath>

#include "core/build.hpp"
#include "core/shapes.hpp"
#include "quality/quad_soups.hpp"
#include "quality/quality.hpp"

using namespace lq;

namespace {
// The 20 x 10 grid of unit-spaced quads (200 quads), as a soup.
MeshSoup grid_20_by_10() {
  MeshSoup soup;
  for (int j = 0; j <= 10; ++j)
    for (int i = 0; i <= 20; ++i) soup.points.push_back(Vec3(i, j, 0));
  auto id = [](int i, int j) { return j * 21 + i; };
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 20; ++i) soup.add_face({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  return soup;
}
}  // namespace

TEST_CASE("report of a quad box", "[quality][report]") {
  const QuadModel box = build_model<PolyMesh>(test::pair_triangles(shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1), 3)));
  const QualityReport r = measure_quality(box);
  CHECK(r.vertices == 56);
  CHECK(r.faces == 54);
  CHECK(r.quads == 54);
  CHECK(r.non_quads == 0);
  CHECK(r.all_quad());
  CHECK(r.faces_by_size == std::map<int, int>{{4, 54}});
  CHECK(r.sj_min == Approx(1));
  CHECK(r.sj_mean == Approx(1));
  CHECK(r.sj_p01 == Approx(1));
  CHECK(r.inverted == 0);
  CHECK(r.nonmanifold_edges == 0);
  CHECK(r.surfaces.size() == 6);
  CHECK(std::isnan(r.hausdorff_rel));  // no reference
}

TEST_CASE("the table of a quad box, as quad-stats prints it", "[quality][report]") {
  const QuadModel box = build_model<PolyMesh>(test::pair_triangles(shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1), 3)));
  const std::string table = to_table(measure_quality(box));
  CHECK(table.rfind("vertices            56\nfaces               54  (by corners 4:54)\n"
                    "quads / non-quads   54 / 0  all-quad\n"
                    "scaled Jacobian     min 1.0000  mean 1.0000  p01 1.0000  inverted 0\n", 0) == 0);
  CHECK(table.find("hausdorff") == std::string::npos);  // no reference
  CHECK(table.find("surface  faces  euler  loops\n") != std::string::npos);
  CHECK(table.substr(table.size() - 29) == "      5      9      1      1\n");  // the last of 6 surfaces, a disk
}

TEST_CASE("sj statistics: minimum, mean, nearest-rank 1st percentile", "[quality][report]") {
  MeshSoup soup = grid_20_by_10();
  // Pull two grid corners inwards: their quads become kites, all others stay squares.
  soup.points[0] = Vec3(0.3, 0.3, 0);
  soup.points[20] = Vec3(19.8, 0.2, 0);
  const double kite_a = scaled_jacobian(Vec3(0.3, 0.3, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0));
  const double kite_b = scaled_jacobian(Vec3(19, 0, 0), Vec3(19.8, 0.2, 0), Vec3(20, 1, 0), Vec3(19, 1, 0));
  REQUIRE(kite_a < kite_b);
  REQUIRE(kite_b < 1);
  const QualityReport r = measure_quality(build_model<PolyMesh>(soup));
  CHECK(r.quads == 200);
  CHECK(r.sj_min == Approx(kite_a));
  CHECK(r.sj_p01 == Approx(kite_b));  // rank ceil(200 / 100) = 2
  CHECK(r.sj_mean == Approx((198 + kite_a + kite_b) / 200));
  CHECK(r.inverted == 0);
}

TEST_CASE("inverted quads and non-quads are counted", "[quality][report]") {
  MeshSoup soup;
  soup.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.25, 0.25, 0), Vec3(0, 1, 0), Vec3(2, 0, 0), Vec3(2, 1, 0),
                 Vec3(1, 1, 0), Vec3(3, 0, 0), Vec3(3, 1, 0), Vec3(2.5, 1.5, 0)};
  soup.add_face({0, 1, 2, 3});        // reflex at (0.25, 0.25): sj = -0.8
  soup.add_face({1, 4, 5, 6});        // unit square
  soup.add_face({4, 7, 8, 9, 5});     // a pentagon
  const QualityReport r = measure_quality(build_model<PolyMesh>(soup));
  CHECK(r.faces == 3);
  CHECK(r.quads == 2);
  CHECK(r.non_quads == 1);
  CHECK(!r.all_quad());
  CHECK(r.faces_by_size == std::map<int, int>{{4, 2}, {5, 1}});
  CHECK(r.inverted == 1);
  CHECK(r.sj_min == Approx(-0.8));
  CHECK(r.sj_mean == Approx(0.1));
}

TEST_CASE("JSON output has DESIGN.md's quality keys in order", "[quality][report]") {
  QualityReport r;
  r.sj_min = 0.5;
  r.sj_mean = 0.75;
  r.sj_p01 = 0.625;
  r.inverted = 2;
  r.irregular_interior = 3;
  r.irregular_boundary = 4;
  r.valence_interior = {{3, 2}, {4, 7}, {5, 1}};
  CHECK(quality_json_fields(r) ==
        "\"sj_min\": 0.5, \"sj_mean\": 0.75, \"sj_p01\": 0.625, \"inverted\": 2, \"irregular_interior\": 3, "
        "\"irregular_boundary\": 4, \"hausdorff_rel\": null, \"interior_vertices\": 10, \"min_fan_angle\": null, \"sj_bound\": null");
  r.faces_by_size = {{4, 10}, {3, 1}};
  r.surfaces = {SurfaceTopology{0, 11, 20, 10, 1}};
  const std::string json = to_json(r);
  CHECK(json.find("\"faces_by_size\": {\"3\": 1, \"4\": 10}") != std::string::npos);
  CHECK(json.find("{\"surface\": 0, \"faces\": 11, \"euler\": 1, \"boundary_loops\": 1}") != std::string::npos);
  CHECK(json.find("\"quality\": {\"sj_min\": 0.5,") != std::string::npos);
}
