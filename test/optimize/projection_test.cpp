#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

#include "core/build.hpp"
#include "core/shapes.hpp"
#include "optimize/projection.hpp"

using namespace lq;

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

Vec3 on_cylinder(double angle, double radius, double z) { return Vec3(radius * std::cos(angle), radius * std::sin(angle), z); }

}  // namespace

// The skipped searches rest on this: the search from a hint tests the hint
// triangle first with the same arithmetic, so its distance bounds the answer
// bit for bit, and the triangle found gives back exactly the distance found.
TEST_CASE("a hint triangle's distance bounds the projection from it, to the last bit", "[projection]") {
  const Model t0 = build_model<TriMesh>(shapes::cylinder(1, 2, 48, 12));
  const T0Projector projector(t0);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> angle(0, 2 * M_PI), radius(0.8, 1.2), height(0.1, 1.9);
  std::uniform_int_distribution<int> triangle(0, static_cast<int>(t0.mesh.n_faces()) - 1);
  int strictly_nearer = 0;
  for (int i = 0; i < 500; ++i) {
    const Vec3 p = on_cylinder(angle(random), radius(random), height(random));
    int hint = triangle(random);
    const int surface = t0.surface(FaceHandle(hint));
    REQUIRE(projector.has_surface(surface));
    const double bound = projector.triangle_distance(p, surface, hint);
    const double found = (projector.onto_surface(p, surface, hint) - p).norm();
    CHECK(found <= bound);
    strictly_nearer += found < bound;
    CHECK(projector.triangle_distance(p, surface, hint) == found);
  }
  CHECK(strictly_nearer > 250);  // a random hint is mostly not the nearest triangle
  const int surface = t0.surface(FaceHandle(0));
  CHECK(projector.triangle_distance(Vec3(0, 0, 1), surface, -1) == kInfinity);
  CHECK(projector.triangle_distance(Vec3(0, 0, 1), surface + 1, 0) == kInfinity);  // a triangle of another surface
}

TEST_CASE("quad_offset with a floor is the larger of the floor and the samples' distance", "[projection]") {
  const Model t0 = build_model<TriMesh>(shapes::cylinder(1, 2, 48, 12));
  const T0Projector projector(t0);
  const int surface = t0.surface(FaceHandle(0));
  const T0Projector::SampleTriangles unknown{-1, -1, -1, -1, -1, -1};
  // Quads whose corners lie on the cylinder's axis-parallel lines a few
  // facets apart: their chords and diagonals cut inside it.
  for (const double span : {0.2, 0.5, 0.9}) {
    const std::array<Vec3, 4> corners = {on_cylinder(0, 1, 0.5), on_cylinder(span, 1, 0.5), on_cylinder(span, 1, 0.9),
                                         on_cylinder(0, 1, 0.9)};
    int hint = -1;
    T0Projector::SampleTriangles found = unknown;
    const double exact = projector.quad_offset(corners, surface, hint, 0, found);
    CHECK(exact > 0);
    CHECK(found[0] >= 0);  // the first sample had no bound: searched
    for (const double floor : {0.0, 0.5 * exact, 2 * exact}) {
      int h = -1;
      T0Projector::SampleTriangles fresh = unknown;
      const double offset = projector.quad_offset(corners, surface, h, floor, fresh);
      CHECK(offset == Approx(std::max(floor, exact)).epsilon(1e-12));
      // Again with the triangles found: the bounds skip searches, not the answer.
      h = -1;
      CHECK(projector.quad_offset(corners, surface, h, floor, fresh) == Approx(offset).epsilon(1e-12));
    }
  }
}
