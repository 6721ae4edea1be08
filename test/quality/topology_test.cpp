#include <catch2/catch.hpp>

#include "core/build.hpp"
#include "core/shapes.hpp"
#include "quality/quad_soups.hpp"
#include "quality/quality.hpp"

using namespace lq;

TEST_CASE("box: six squares, each a disk", "[quality][topology]") {
  const Model box = build_model<TriMesh>(shapes::box(Vec3(0, 0, 0), Vec3(1, 2, 3), 3));
  const std::vector<SurfaceTopology> t = surface_topology(box);
  REQUIRE(t.size() == 6);
  for (int s = 0; s < 6; ++s) {
    CHECK(t[s].surface == s);
    CHECK(t[s].faces == 18);
    CHECK(t[s].vertices == 16);
    CHECK(t[s].euler() == 1);
    CHECK(t[s].boundary_loops == 1);
  }
  // The same box as quads.
  const QuadModel quads = build_model<PolyMesh>(test::pair_triangles(shapes::box(Vec3(0, 0, 0), Vec3(1, 2, 3), 3)));
  for (const SurfaceTopology& s : surface_topology(quads)) {
    CHECK(s.faces == 9);
    CHECK(s.euler() == 1);
    CHECK(s.boundary_loops == 1);
  }
}

TEST_CASE("cylinder, torus and sphere", "[quality][topology]") {
  const std::vector<SurfaceTopology> cylinder = surface_topology(build_model<TriMesh>(shapes::cylinder(1, 2, 12, 4)));
  REQUIRE(cylinder.size() == 1);
  CHECK(cylinder[0].surface == Model::kNone);
  CHECK(cylinder[0].euler() == 0);
  CHECK(cylinder[0].boundary_loops == 2);

  const std::vector<SurfaceTopology> torus = surface_topology(build_model<TriMesh>(shapes::torus(3, 1, 16, 8)));
  REQUIRE(torus.size() == 1);
  CHECK(torus[0].euler() == 0);
  CHECK(torus[0].boundary_loops == 0);

  const auto sphere = surface_topology(build_model<PolyMesh>(test::pair_triangles(shapes::sphere(1, 4))));
  REQUIRE(sphere.size() == 1);
  CHECK(sphere[0].faces == 96);
  CHECK(sphere[0].euler() == 2);
  CHECK(sphere[0].boundary_loops == 0);
}

TEST_CASE("two boxes: non-manifold edges, every square still a disk", "[quality][topology]") {
  const Model tri = build_model<TriMesh>(shapes::two_boxes(2));
  const QuadModel quads = build_model<PolyMesh>(test::pair_triangles(shapes::two_boxes(2)));
  CHECK(count_nonmanifold_edges(tri) == 8);
  CHECK(count_nonmanifold_edges(quads) == 8);
  const std::vector<SurfaceTopology> t = surface_topology(quads);
  REQUIRE(t.size() == 11);
  for (const SurfaceTopology& s : t) {
    CHECK(s.euler() == 1);
    CHECK(s.boundary_loops == 1);
  }
  CHECK(measure_quality(quads).nonmanifold_edges == 8);
  CHECK(count_nonmanifold_edges(build_model<TriMesh>(shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1), 2))) == 0);
}

TEST_CASE("two squares touching at a corner: two loops through one vertex", "[quality][topology]") {
  MeshSoup soup;
  soup.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0),
                 Vec3(2, 1, 0), Vec3(2, 2, 0), Vec3(1, 2, 0)};
  soup.add_face({0, 1, 2, 3});
  soup.add_face({2, 4, 5, 6});
  const QuadModel model = build_model<PolyMesh>(soup);
  REQUIRE(model.num_model_vertices == 7);
  const std::vector<SurfaceTopology> t = surface_topology(model);
  REQUIRE(t.size() == 1);
  CHECK(t[0].vertices == 7);
  CHECK(t[0].edges == 8);
  CHECK(t[0].euler() == 1);
  CHECK(t[0].boundary_loops == 2);
}

TEST_CASE("an annulus: one surface, two loops, Euler 0", "[quality][topology]") {
  // The 3x3 grid without its middle cell.
  MeshSoup grid = test::pair_triangles(shapes::square(3));
  MeshSoup annulus;
  annulus.points = grid.points;
  for (std::size_t f = 0; f < grid.num_faces(); ++f)
    if (f != 4) annulus.add_face(grid.face(f), grid.face_size(f));
  const auto t = surface_topology(build_model<PolyMesh>(annulus));
  REQUIRE(t.size() == 1);
  CHECK(t[0].faces == 8);
  CHECK(t[0].euler() == 0);
  CHECK(t[0].boundary_loops == 2);
}
