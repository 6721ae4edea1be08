#include <catch2/catch.hpp>

#include <cmath>

#include "core/build.hpp"
#include "core/shapes.hpp"
#include "quality/quad_soups.hpp"
#include "quality/quality.hpp"

using namespace lq;

namespace {

Vec3 polar(double radius, double degrees) {
  return Vec3(radius * std::cos(degrees * M_PI / 180), radius * std::sin(degrees * M_PI / 180), 0);
}

// A convex polygon of n corners at radius 1 cut into n quads around its centre:
// spokes to the edge midpoints, the polygon's corners opposite the centre.
MeshSoup polygon_of_quads(int n) {
  std::vector<Vec3> ring;
  for (int i = 0; i < n; ++i) {
    const Vec3 corner = polar(1, 360.0 * i / n), next = polar(1, 360.0 * (i + 1) / n);
    ring.push_back(corner);  // odd ring slots are corners: put the midpoint first below
    ring.push_back((corner + next) / 2);
  }
  std::rotate(ring.begin(), ring.begin() + 1, ring.end());  // midpoint, corner, midpoint, ...
  return test::quad_fan(Vec3(0, 0, 0), ring, true);
}

}  // namespace

TEST_CASE("a regular grid has no irregular vertex", "[quality][valence]") {
  const QuadModel grid = build_model<PolyMesh>(test::pair_triangles(shapes::square(5)));
  const QualityReport r = measure_quality(grid);
  CHECK(r.irregular_interior == 0);
  CHECK(r.irregular_boundary == 0);
  CHECK(r.valence_interior == std::map<int, int>{{4, 16}});
  CHECK(r.valence_boundary == std::map<int, int>{{2, 4}, {3, 16}});  // corners: one quad in 90 degrees
}

TEST_CASE("a pentagon of 5 quads: one valence-5 interior vertex", "[quality][valence]") {
  const QualityReport r = measure_quality(build_model<PolyMesh>(polygon_of_quads(5)));
  CHECK(r.quads == 5);
  CHECK(r.valence_interior == std::map<int, int>{{5, 1}});
  CHECK(r.irregular_interior == 1);
  CHECK(r.irregular_boundary == 0);  // 108-degree corners with one quad, midpoints with two in 180
}

TEST_CASE("per vertex: the pentagon's centre is its one irregular vertex", "[quality][valence]") {
  const QuadModel pentagon = build_model<PolyMesh>(polygon_of_quads(5));
  const std::vector<VertexValence> valences = vertex_valences(pentagon, QualityOptions().feature_angle);
  REQUIRE(valences.size() == pentagon.mesh.n_vertices());
  int irregular = 0;
  for (auto v : pentagon.mesh.vertices()) {
    const VertexValence& r = valences[v.idx()];
    CHECK(r.valence == static_cast<int>(pentagon.mesh.valence(v)));
    if (r.regular) continue;
    ++irregular;
    CHECK(r.interior);
    CHECK(r.valence == 5);
    CHECK(pentagon.mesh.point(v).norm() == Approx(0).margin(1e-12));
  }
  CHECK(irregular == 1);
}

TEST_CASE("a triangle of 3 quads: one valence-3 interior vertex", "[quality][valence]") {
  const QualityReport r = measure_quality(build_model<PolyMesh>(polygon_of_quads(3)));
  CHECK(r.valence_interior == std::map<int, int>{{3, 1}});
  CHECK(r.irregular_interior == 1);
  CHECK(r.irregular_boundary == 0);  // 60-degree corners: max(1, round(2/3)) = 1 quad
}

TEST_CASE("three quads on a straight boundary: one irregular boundary vertex", "[quality][valence]") {
  // Kites around (0,0): spokes at 0, 60, 120, 180 degrees, tips where the tangents meet.
  const double tip = 1 / std::cos(M_PI / 6);
  const std::vector<Vec3> ring = {polar(1, 0),   polar(tip, 30),  polar(1, 60), polar(tip, 90),
                                  polar(1, 120), polar(tip, 150), polar(1, 180)};
  const QualityReport r = measure_quality(build_model<PolyMesh>(test::quad_fan(Vec3(0, 0, 0), ring, false)));
  CHECK(r.quads == 3);
  CHECK(r.irregular_boundary == 1);  // the centre: 3 quads in 180 degrees
  CHECK(r.irregular_interior == 0);
  CHECK(r.valence_interior.empty());
  CHECK(r.valence_boundary == std::map<int, int>{{2, 5}, {3, 2}, {4, 1}});
}

TEST_CASE("box corners are regular on their surfaces, irregular without features", "[quality][valence]") {
  const QuadModel tagged = build_model<PolyMesh>(test::pair_triangles(shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1), 3)));
  const QualityReport r = measure_quality(tagged);
  CHECK(r.irregular_interior == 0);
  CHECK(r.irregular_boundary == 0);
  CHECK(r.valence_interior == std::map<int, int>{{4, 24}});
  CHECK(r.valence_boundary == std::map<int, int>{{3, 8}, {4, 24}});

  // Without surface ids the sharp edges still cut the fans (feature_angle)...
  const QuadModel plain =
      build_model<PolyMesh>(test::pair_triangles(shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1), 3, false)));
  const QualityReport sharp = measure_quality(plain);
  CHECK(sharp.irregular_interior == 0);
  CHECK(sharp.irregular_boundary == 0);
  // ...and without them every vertex is interior: the 8 corners have valence 3.
  QualityOptions smooth;
  smooth.feature_angle = 180;
  const QualityReport r3 = measure_quality(plain, smooth);
  CHECK(r3.valence_interior == std::map<int, int>{{3, 8}, {4, 48}});
  CHECK(r3.irregular_interior == 8);
  CHECK(r3.valence_boundary.empty());
}

TEST_CASE("a feature curve across a grid splits its vertices' fans", "[quality][valence]") {
  QuadModel grid = build_model<PolyMesh>(test::pair_triangles(shapes::square(4)));
  int marked = 0;
  for (auto e : grid.mesh.edges()) {
    const Vec3 p = grid.mesh.point(e.v0()), q = grid.mesh.point(e.v1());
    if (p[0] == 0.5 && q[0] == 0.5) {
      grid.mesh.property(grid.e_curve, e) = 0;
      ++marked;
    }
  }
  REQUIRE(marked == 4);
  const QualityReport r = measure_quality(grid);
  CHECK(r.valence_interior == std::map<int, int>{{4, 6}});  // 9 inner vertices, 3 on the curve
  CHECK(r.valence_boundary == std::map<int, int>{{2, 4}, {3, 12}, {4, 3}});
  CHECK(r.irregular_interior == 0);
  CHECK(r.irregular_boundary == 0);  // two quads on each side of the curve, one per side at its ends

  // Two curves crossing at the centre make it a corner of four 90-degree fans: still regular.
  for (auto e : grid.mesh.edges()) {
    const Vec3 p = grid.mesh.point(e.v0()), q = grid.mesh.point(e.v1());
    if (p[1] == 0.5 && q[1] == 0.5) grid.mesh.property(grid.e_curve, e) = 1;
  }
  const QualityReport crossed = measure_quality(grid);
  CHECK(crossed.valence_interior == std::map<int, int>{{4, 4}});
  CHECK(crossed.irregular_boundary == 0);
}

TEST_CASE("the narrowest fan bounds the minimum scaled Jacobian", "[quality][valence]") {
  // The triangle's corners hold one quad each in 60 degrees: no quad there can
  // beat sin 60.
  const QualityReport triangle = measure_quality(build_model<PolyMesh>(polygon_of_quads(3)));
  CHECK(triangle.min_fan_angle == Approx(60));
  CHECK(triangle.sj_bound() == Approx(std::sin(M_PI / 3)));
  CHECK(triangle.sj_min <= triangle.sj_bound() + 1e-12);
  const QualityReport grid = measure_quality(build_model<PolyMesh>(test::pair_triangles(shapes::square(5))));
  CHECK(grid.min_fan_angle == Approx(90));
  CHECK(grid.sj_bound() == Approx(1));
  CHECK(grid.sj_min == Approx(1));
}
