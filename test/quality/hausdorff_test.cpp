#include <catch2/catch.hpp>

#include <cmath>

#include "core/build.hpp"
#include "core/shapes.hpp"
#include "quality/quality.hpp"
#include "quality/quad_soups.hpp"

using namespace lq;

namespace {
MeshSoup moved(MeshSoup soup, const Vec3& by) {
  for (Vec3& p : soup.points) p += by;
  return soup;
}
}  // namespace

TEST_CASE("Hausdorff distance between two parallel squares is their gap", "[quality][hausdorff]") {
  const QuadModel quads = build_model<PolyMesh>(test::pair_triangles(shapes::square(4)));
  const Model below = build_model<TriMesh>(moved(shapes::square(7), Vec3(0, 0, 0.1)));
  const HausdorffDistance d = hausdorff_distance(quads.mesh, below.mesh);
  CHECK(d.a_to_b == Approx(0.1));
  CHECK(d.b_to_a == Approx(0.1));

  const QualityReport report = measure_quality(quads, below);
  CHECK(report.hausdorff == Approx(0.1));
  CHECK(report.hausdorff_rel == Approx(0.1 / std::sqrt(2.0)));  // T0's diagonal: sqrt(1 + 1 + 0)
}

TEST_CASE("Hausdorff distance of squares shifted in their plane", "[quality][hausdorff]") {
  // [0,1]^2 against [0.5,1.5]x[0,1]: the far edges are 0.5 away from the other square.
  const Model a = build_model<TriMesh>(shapes::square(3));
  const Model b = build_model<TriMesh>(moved(shapes::square(5), Vec3(0.5, 0, 0)));
  const HausdorffDistance d = hausdorff_distance(a.mesh, b.mesh);
  CHECK(d.a_to_b == Approx(0.5));
  CHECK(d.b_to_a == Approx(0.5));
}

TEST_CASE("Hausdorff distance is not symmetric one-sided", "[quality][hausdorff]") {
  // A small square in the middle of a big one: every point of the small one lies
  // on the big one, the big one's corners are far from the small one.
  MeshSoup small = shapes::square(2);
  for (Vec3& p : small.points) p = Vec3(0.25, 0.25, 0) + 0.5 * p;
  const Model a = build_model<TriMesh>(small);
  const Model b = build_model<TriMesh>(shapes::square(2));
  const HausdorffDistance d = hausdorff_distance(a.mesh, b.mesh);
  CHECK(d.a_to_b == Approx(0).margin(1e-12));
  CHECK(d.b_to_a == Approx(0.25 * std::sqrt(2.0)));
  CHECK(d.value() == d.b_to_a);
}

TEST_CASE("Hausdorff sampling finds a bump inside a face", "[quality][hausdorff]") {
  // One coarse square against a fine one whose middle vertex is lifted by 0.2:
  // the maximum is at a point that only interior samples of the coarse square see.
  MeshSoup bumped = shapes::square(2);
  for (Vec3& p : bumped.points)
    if (p[0] == 0.5 && p[1] == 0.5) p[2] = 0.2;
  const Model flat = build_model<TriMesh>(shapes::square(1));
  const Model bump = build_model<TriMesh>(bumped);
  const HausdorffDistance d = hausdorff_distance(flat.mesh, bump.mesh);
  CHECK(d.b_to_a == Approx(0.2));  // the lifted vertex is a sample
  CHECK(d.a_to_b > 0.1);           // the flat square's centre sees the bump's slopes
  CHECK(d.a_to_b < 0.2);
}
