#include <catch2/catch.hpp>

#include <cmath>

#include "quality/quality.hpp"

using namespace lq;

TEST_CASE("scaled Jacobian of hand-computed quads", "[quality][sj]") {
  SECTION("unit square: every corner is a right angle") {
    CHECK(scaled_jacobian(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)) == Approx(1));
  }
  SECTION("rectangle tilted in space, any size") {
    const Vec3 u = Vec3(1, 2, 2) / 3.0, w = Vec3(2, 1, -2) / 3.0;  // orthonormal
    const Vec3 o(5, -1, 3);
    CHECK(scaled_jacobian(o, o + 7.0 * u, o + 7.0 * u + 0.01 * w, o + 0.01 * w) == Approx(1));
  }
  SECTION("60-degree rhombus: sin 60 at every corner") {
    const double s = std::sin(M_PI / 3), c = std::cos(M_PI / 3);
    CHECK(scaled_jacobian(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1 + c, s, 0), Vec3(c, s, 0)) == Approx(s));
  }
  SECTION("isosceles trapezoid (0,0) (2,0) (1.5,1) (0.5,1): 2/sqrt(5)") {
    // Base corners: (2,0) x (0.5,1) / (2 * sqrt(1.25)); top corners are their supplements.
    CHECK(scaled_jacobian(Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(1.5, 1, 0), Vec3(0.5, 1, 0)) ==
          Approx(2 / std::sqrt(5.0)));
  }
  SECTION("reflex (arrowhead) quad: the reflex corner gives -0.8") {
    // Corner (0.25,0.25): (c-b) x (d-c) = (-0.75,0.25) x (-0.25,0.75) = -0.5, over |.|^2 = 0.625.
    CHECK(scaled_jacobian(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.25, 0.25, 0), Vec3(0, 1, 0)) == Approx(-0.8));
  }
  SECTION("bow-tie (self-crossing) quad: -1/sqrt(2)") {
    // Principal normal (1,0) x (-1,2) = +z; corner d: (1,0) x (-1,-1) / sqrt(2) = -1/sqrt(2).
    CHECK(scaled_jacobian(Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)) == Approx(-std::sqrt(0.5)));
  }
  SECTION("orientation of the plane does not matter, only the corners' agreement") {
    // The square listed clockwise: the principal normal flips with the corner normals.
    CHECK(scaled_jacobian(Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0), Vec3(1, 0, 0)) == Approx(1));
  }
  SECTION("degenerate quads are 0") {
    CHECK(scaled_jacobian(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)) == 0);  // collapsed edge
    CHECK(scaled_jacobian(Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)) == 0);  // symmetric bow-tie
  }
}

TEST_CASE("scaled Jacobian of a mesh face", "[quality][sj]") {
  PolyMesh mesh;
  const VertexHandle v[5] = {mesh.add_vertex(Vec3(0, 0, 0)), mesh.add_vertex(Vec3(1, 0, 0)),
                             mesh.add_vertex(Vec3(1, 1, 0)), mesh.add_vertex(Vec3(0, 1, 0)),
                             mesh.add_vertex(Vec3(2, 0, 0))};
  const FaceHandle quad = mesh.add_face(v[0], v[1], v[2], v[3]);
  const FaceHandle triangle = mesh.add_face(v[1], v[4], v[2]);
  CHECK(scaled_jacobian(mesh, quad) == Approx(1));
  CHECK(std::isnan(scaled_jacobian(mesh, triangle)));
}
