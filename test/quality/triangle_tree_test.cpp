#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <random>

#include "core/build.hpp"
#include "core/shapes.hpp"
#include "quality/quality.hpp"
#include "quality/triangle_tree.hpp"

using namespace lq;

namespace {

// The closest point over all triangles, one by one.
TriangleTree::Result brute_force(const TriangleTree& tree, const Vec3& p) {
  TriangleTree::Result best;
  best.distance = std::numeric_limits<double>::infinity();
  for (const auto& t : tree.triangles()) {
    const Vec3 q = closest_point_on_triangle(p, t.a, t.b, t.c);
    if ((q - p).norm() < best.distance) best = {q, FaceHandle(t.face), (q - p).norm()};
  }
  return best;
}

}  // namespace

TEST_CASE("closest point on a triangle, region by region", "[quality][tree]") {
  const Vec3 a(0, 0, 0), b(2, 0, 0), c(0, 2, 0);
  CHECK((closest_point_on_triangle(Vec3(0.5, 0.5, 3), a, b, c) - Vec3(0.5, 0.5, 0)).norm() < 1e-15);  // face
  CHECK((closest_point_on_triangle(Vec3(-1, -1, 1), a, b, c) - a).norm() < 1e-15);                  // vertex a
  CHECK((closest_point_on_triangle(Vec3(3, -1, 0), a, b, c) - b).norm() < 1e-15);                   // vertex b
  CHECK((closest_point_on_triangle(Vec3(-1, 5, 0), a, b, c) - c).norm() < 1e-15);                   // vertex c
  CHECK((closest_point_on_triangle(Vec3(1, -4, 2), a, b, c) - Vec3(1, 0, 0)).norm() < 1e-15);       // edge ab
  CHECK((closest_point_on_triangle(Vec3(-3, 1, 0), a, b, c) - Vec3(0, 1, 0)).norm() < 1e-15);       // edge ca
  CHECK((closest_point_on_triangle(Vec3(2, 2, 0), a, b, c) - Vec3(1, 1, 0)).norm() < 1e-15);        // edge bc
  // A degenerate triangle behaves as its segments.
  CHECK((closest_point_on_triangle(Vec3(1, 1, 0), a, b, Vec3(1, 0, 0)) - Vec3(1, 0, 0)).norm() < 1e-15);
  CHECK((closest_point_on_triangle(Vec3(1, 1, 0), a, a, a) - a).norm() < 1e-15);
}

TEST_CASE("TriangleTree agrees with brute force, with and without hints", "[quality][tree]") {
  const Model sphere = build_model<TriMesh>(shapes::sphere(1.0, 6));
  const TriangleTree tree(sphere.mesh);
  REQUIRE(tree.triangles().size() == 6 * 36 * 2);
  CHECK(tree.bbox_diagonal() == Approx(2 * std::sqrt(3.0)));

  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-1.6, 1.6);
  std::uniform_int_distribution<int> face(0, static_cast<int>(sphere.mesh.n_faces()) - 1);
  for (int i = 0; i < 500; ++i) {
    const Vec3 p(coord(rng), coord(rng), coord(rng));
    const TriangleTree::Result expected = brute_force(tree, p);
    const TriangleTree::Result plain = tree.closest(p);
    const TriangleTree::Result hinted = tree.closest(p, FaceHandle(face(rng)));
    CHECK(plain.distance == Approx(expected.distance).margin(1e-12));
    CHECK(hinted.distance == Approx(expected.distance).margin(1e-12));
    CHECK((plain.point - p).norm() == Approx(plain.distance).margin(1e-12));
    // The face returned holds the point returned.
    const auto& t = tree.triangles();
    bool holds = false;
    for (const auto& tri : t)
      if (tri.face == plain.face.idx())
        holds = holds || (closest_point_on_triangle(plain.point, tri.a, tri.b, tri.c) - plain.point).norm() < 1e-12;
    CHECK(holds);
  }
}

TEST_CASE("TriangleTree from a triangle list and from quads", "[quality][tree]") {
  std::vector<TriangleTree::Triangle> list = {{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), 7},
                                              {Vec3(0, 0, 5), Vec3(1, 0, 5), Vec3(0, 1, 5), 3}};
  const TriangleTree tree(list);
  const TriangleTree::Result r = tree.closest(Vec3(0.2, 0.2, 4));
  CHECK(r.face.idx() == 3);
  CHECK(r.distance == Approx(1));
  CHECK(tree.closest(Vec3(0.2, 0.2, 4), FaceHandle(7)).face.idx() == 3);  // a wrong hint is only slower
  CHECK(tree.closest(Vec3(0.2, 0.2, 4), FaceHandle(100)).face.idx() == 3);  // an unknown one is ignored

  PolyMesh quad;
  quad.add_face(quad.add_vertex(Vec3(0, 0, 0)), quad.add_vertex(Vec3(1, 0, 0)), quad.add_vertex(Vec3(1, 1, 0)),
                quad.add_vertex(Vec3(0, 1, 0)));
  const TriangleTree quads(quad);
  CHECK(quads.triangles().size() == 2);
  CHECK(quads.closest(Vec3(0.9, 0.9, -2)).distance == Approx(2));
  CHECK(quads.closest(Vec3(0.9, 0.9, -2)).face.idx() == 0);

  const TriangleTree empty(std::vector<TriangleTree::Triangle>{});
  CHECK(!empty.closest(Vec3(0, 0, 0)).face.is_valid());
}

// Run by hand: `test_quality "[.perf]"`. Prints the time of 100k queries.
TEST_CASE("TriangleTree speed: 100k closest-point queries", "[.perf]") {
  const Model sphere = build_model<TriMesh>(shapes::sphere(1.0, 60));  // 43200 triangles
  const TriangleTree tree(sphere.mesh);
  std::mt19937 rng(1);
  std::normal_distribution<double> gauss(0, 1);
  std::uniform_real_distribution<double> shell(0.95, 1.05), cube(-1.2, 1.2);
  // Points within 5% of the radius from the sphere, ordered along a random walk-like sweep.
  std::vector<Vec3> near(100000), anywhere(10000);
  for (Vec3& p : near) p = Vec3(gauss(rng), gauss(rng), gauss(rng)).normalize() * shell(rng);
  std::sort(near.begin(), near.end(), [](const Vec3& a, const Vec3& b) {
    return std::atan2(a[1], a[0]) + 10 * std::round(a[2] * 20) < std::atan2(b[1], b[0]) + 10 * std::round(b[2] * 20);
  });
  for (Vec3& p : anywhere) p = Vec3(cube(rng), cube(rng), cube(rng));
  auto seconds = [](auto&& run) {
    const auto t0 = std::chrono::steady_clock::now();
    run();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  double sum = 0;
  const double plain = seconds([&] { for (const Vec3& p : near) sum += tree.closest(p).distance; });
  FaceHandle hint;
  const double hinted = seconds([&] {
    for (const Vec3& p : near) {
      const TriangleTree::Result r = tree.closest(p, hint);
      hint = r.face;
      sum -= r.distance;
    }
  });
  const double far = seconds([&] { for (const Vec3& p : anywhere) sum += tree.closest(p).distance; });
  WARN("100k queries on 43200 triangles: near the surface " << plain << " s, the same hinted by the previous answer "
       << hinted << " s; 10k uniform in the bounding cube " << far << " s");
  CHECK(std::isfinite(sum));
}
