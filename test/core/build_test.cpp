#include <catch2/catch.hpp>

#include "core/build.hpp"
#include "core/error.hpp"
#include "core/shapes.hpp"

using namespace lq;

namespace {
template <class Mesh>
int euler(const Mesh& m) {
  return int(m.n_vertices()) - int(m.n_edges()) + int(m.n_faces());
}
int boundary_edges(const TriMesh& m) {
  int n = 0;
  for (auto e : m.edges()) n += m.is_boundary(e);
  return n;
}
}  // namespace

TEST_CASE("box welds into a closed sphere-like sheet", "[build]") {
  BuildReport report;
  Model model = build_model<TriMesh>(shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1), 3), {}, &report);
  CHECK(model.mesh.n_vertices() == 6 * 9 + 2);  // 6 n^2 + 2 for n = 3
  CHECK(model.mesh.n_faces() == 6 * 9 * 2);
  CHECK(euler(model.mesh) == 2);
  CHECK(boundary_edges(model.mesh) == 0);
  CHECK(model.num_surfaces == 6);
  CHECK(report.vertex_copies == 0);
  CHECK(report.flipped_faces == 0);
}

TEST_CASE("two boxes sharing a face: copies along the 3-sheet curves", "[build]") {
  BuildReport report;
  Model model = build_model<TriMesh>(shapes::two_boxes(2), {}, &report);
  CHECK(model.num_surfaces == 11);
  // The shared square has 4 edges of 2 segments each: 8 non-manifold edges.
  CHECK(report.nonmanifold_edges == 8);
  // Model vertices: two 3x3x3 lattices' surfaces glued: 2*26 - 9.
  CHECK(model.num_model_vertices == 2 * 26 - 9);
  // Each of the 8 shared-square boundary vertices sits on 3 sheets: 2 extra copies.
  CHECK(report.vertex_copies == 8 * 2);
  for (auto v : model.mesh.vertices()) {
    int copies = 0;
    model.for_each_copy(v, [&](VertexHandle) { ++copies; });
    CHECK((copies == 1 || copies == 3));
  }
}

TEST_CASE("inconsistent orientation is repaired", "[build]") {
  MeshSoup soup = shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1), 2, false);
  std::swap(soup.face_vertices[0], soup.face_vertices[1]);
  BuildReport report;
  Model model = build_model<TriMesh>(soup, {}, &report);
  CHECK(report.flipped_faces == 1);
  CHECK(boundary_edges(model.mesh) == 0);
  CHECK(euler(model.mesh) == 2);
}

TEST_CASE("a collinear sliver is removed and its neighbour split", "[build]") {
  MeshSoup soup;
  soup.points = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(1, -1, 0)};
  soup.add_face({0, 1, 3});
  soup.add_face({0, 2, 1});  // zero area: 2 lies on edge 0-1
  soup.add_face({0, 4, 2});
  soup.add_face({2, 4, 1});
  BuildReport report;
  Model model = build_model<TriMesh>(soup, {}, &report);
  CHECK(report.degenerate_faces == 1);
  CHECK(report.t_junctions_fixed == 1);
  CHECK(model.mesh.n_faces() == 4);
  CHECK(boundary_edges(model.mesh) == 4);
}

TEST_CASE("bad soups are refused", "[build]") {
  MeshSoup nan;
  nan.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, std::nan(""), 0)};
  nan.add_face({0, 1, 2});
  CHECK_THROWS_AS(build_model<TriMesh>(nan), InputError);
  MeshSoup range;
  range.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  range.add_face({0, 1, 3});
  CHECK_THROWS_AS(build_model<TriMesh>(range), InputError);
  MeshSoup flat;
  flat.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)};
  flat.add_face({0, 1, 2});
  CHECK_THROWS_AS(build_model<TriMesh>(flat), InputError);
}

TEST_CASE("bow-tie vertex is split into two copies", "[build]") {
  MeshSoup soup;
  soup.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(-1, 0, 0), Vec3(-1, -1, 0)};
  soup.add_face({0, 1, 2});
  soup.add_face({0, 3, 4});
  BuildReport report;
  Model model = build_model<TriMesh>(soup, {}, &report);
  CHECK(report.vertex_copies == 1);
  CHECK(model.num_model_vertices == 5);
  CHECK(model.mesh.n_vertices() == 6);
}

TEST_CASE("a sheet through a non-manifold chain reads back as one sheet", "[build]") {
  // A flat strip z = 0 and a fin standing on its middle line along the chain
  // x = 1, 1.5, 2 (two edges of three faces each). The strip's fan around
  // x = 1 joins its two sides of the first edge, so the strip continues across
  // the chain: x = 1.5 is one vertex of the strip, not one per half-fan, as a
  // split of the chain's edge leaves it in the model.
  const double xs[] = {0, 1, 1.5, 2, 3};
  MeshSoup soup;
  for (double y : {-1.0, 0.0, 1.0})
    for (double x : xs) soup.points.push_back(Vec3(x, y, 0));
  auto at = [](int column, int row) { return row * 5 + column; };
  for (int row = 0; row < 2; ++row)
    for (int c = 0; c < 4; ++c) {
      soup.add_face({at(c, row), at(c + 1, row), at(c + 1, row + 1)});
      soup.add_face({at(c, row), at(c + 1, row + 1), at(c, row + 1)});
    }
  soup.points.push_back(Vec3(1, 0, 1));  // 15
  soup.points.push_back(Vec3(2, 0, 1));  // 16
  soup.add_face({at(1, 1), at(2, 1), 15});
  soup.add_face({at(2, 1), 16, 15});
  soup.add_face({at(2, 1), at(3, 1), 16});
  BuildReport report;
  const Model model = build_model<TriMesh>(soup, {}, &report);
  CHECK(report.nonmanifold_edges == 2);
  CHECK(model.num_model_vertices == 17);
  CHECK(report.vertex_copies == 3);  // one fin copy of each chain vertex
  CHECK(model.mesh.n_vertices() == 20);
  CHECK(boundary_edges(model.mesh) == 12 + 3 + 2);  // the strip's rim, the fin's free sides, its chain sides
  CHECK(euler(model.mesh) == 2);                    // two disks
}

TEST_CASE("split_edge on a non-manifold edge splits every sheet", "[model]") {
  Model model = build_model<TriMesh>(shapes::two_boxes(1));
  // Tag the non-manifold edges as curve 0 so that split keeps the curve.
  EdgeHandle shared;
  for (auto v : model.mesh.vertices())
    if (v.valence() > 0 && model.has_copies(v))
      for (auto h : v.outgoing_halfedges())
        if (model.has_copies(h.to())) {
          model.mesh.property(model.e_curve, h.edge()) = 0;
          if (!shared.is_valid()) shared = h.edge();
        }
  REQUIRE(shared.is_valid());
  const auto faces = model.mesh.n_faces();
  const Vec3 mid = (model.mesh.point(model.mesh.from_vertex_handle(model.mesh.halfedge_handle(shared, 0))) +
                    model.mesh.point(model.mesh.to_vertex_handle(model.mesh.halfedge_handle(shared, 0)))) / 2;
  VertexHandle v = split_edge(model, shared, mid);
  int copies = 0;
  model.for_each_copy(v, [&](VertexHandle c) {
    ++copies;
    CHECK(model.model_vertex(c) == model.model_vertex(v));
  });
  CHECK(copies == 3);
  CHECK(model.mesh.n_faces() == faces + 3);  // one face per sheet side: 3 sheets, 1 face each
  int curve_edges = 0;
  for (auto h : model.mesh.voh_range(v)) curve_edges += model.is_curve(h.edge());
  CHECK(curve_edges == 2);
}
