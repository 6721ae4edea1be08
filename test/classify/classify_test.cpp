#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <set>

#include "classify/classify.hpp"
#include "core/build.hpp"
#include "core/shapes.hpp"

using namespace lq;

namespace {

Model build(const MeshSoup& soup) { return build_model<TriMesh>(soup); }

// Mesh edges (over all sheets) per curve id.
std::vector<int> mesh_edges_per_curve(const Model& model) {
  std::vector<int> count(model.curves.size(), 0);
  for (auto e : model.mesh.edges())
    if (model.is_curve(e)) ++count.at(model.curve(e));
  return count;
}

// Every copy of a model vertex agrees on its corner id, and every corner ends a curve.
void check_corners_consistent(const Model& model) {
  for (auto v : model.mesh.vertices())
    model.for_each_copy(v, [&](VertexHandle c) { CHECK(model.corner(c) == model.corner(v)); });
  std::set<int> corner_vertices;
  for (auto v : model.mesh.vertices())
    if (model.is_corner(v)) corner_vertices.insert(model.model_vertex(v));
  for (const Curve& c : model.curves) {
    REQUIRE(c.vertices.size() >= 2);
    if (!c.closed() || corner_vertices.count(c.vertices.front())) {
      CHECK(corner_vertices.count(c.vertices.front()) == 1);
      CHECK(corner_vertices.count(c.vertices.back()) == 1);
    }
    for (std::size_t i = 1; i + 1 < c.vertices.size(); ++i) CHECK(corner_vertices.count(c.vertices[i]) == 0);
  }
}

// Three unit squares ("fins") sharing the edge x = y = 0, z in [0, 1], at 120 degrees.
MeshSoup fins(int n) {
  MeshSoup soup;
  for (int k = 0; k < 3; ++k) {
    MeshSoup fin = shapes::square(n);
    const double t = 2 * M_PI * k / 3;
    const int base = static_cast<int>(soup.points.size());
    for (const Vec3& p : fin.points) soup.points.push_back(Vec3(p[0] * std::cos(t), p[0] * std::sin(t), p[1]));
    for (std::size_t f = 0; f < fin.num_faces(); ++f)
      soup.add_face({base + fin.face(f)[0], base + fin.face(f)[1], base + fin.face(f)[2]});
  }
  return soup;
}

}  // namespace

TEST_CASE("untagged cube: surfaces from dihedral features", "[classify]") {
  Model model = build(shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1), 3, false));
  const ClassifyReport r = classify(model);
  CHECK_FALSE(r.input_surfaces);
  CHECK(r.surfaces == 6);
  CHECK(model.num_surfaces == 6);
  CHECK(r.curves == 12);
  CHECK(r.corners == 8);
  CHECK(r.loops == 0);
  CHECK(r.feature_edges == 12 * 3);
  CHECK(r.boundary_loops == 0);
  CHECK(r.nonmanifold_edges == 0);
  REQUIRE(model.curves.size() == 12);
  for (int n : curve_edge_counts(model)) CHECK(n == 3);
  // Surface ids follow the lowest face index: the faces come patch by patch.
  int expected = 0;
  for (auto f : model.mesh.faces()) {
    if (model.surface(f) == expected) ++expected;
    CHECK(model.surface(f) < expected);
  }
  CHECK(expected == 6);
  check_corners_consistent(model);
}

TEST_CASE("tagged cube: the tags give the same classification", "[classify]") {
  Model model = build(shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1), 4, true));
  const ClassifyReport r = classify(model);
  CHECK(r.input_surfaces);
  CHECK(r.surfaces == 6);
  CHECK(r.curves == 12);
  CHECK(r.corners == 8);
  for (int n : curve_edge_counts(model)) CHECK(n == 4);
  check_corners_consistent(model);
}

TEST_CASE("angle features inside a tagged surface only on request", "[classify]") {
  MeshSoup soup = shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1), 2, true);
  for (int& s : soup.face_surface) s = 7;  // one tag for the whole box
  Model model = build(soup);
  ClassifyReport r = classify(model);
  CHECK(r.surfaces == 1);
  CHECK(r.curves == 0);
  CHECK(r.corners == 0);
  CHECK(model.surface(*model.mesh.faces().begin()) == 0);  // tag 7 renumbered to 0

  ClassifyOptions options;
  options.detect_angle_features_in_tagged_surfaces = true;
  r = classify(model, options);
  CHECK(r.surfaces == 1);  // tags are kept: the crease curves lie inside surface 0
  CHECK(r.curves == 12);
  CHECK(r.corners == 8);

  // The curves just found would count as user curves now: start afresh.
  model = build(soup);
  options = {};
  options.use_input_surfaces = false;
  options.angle = 100;  // above the cube's 90 degrees: no feature at all
  r = classify(model, options);
  CHECK_FALSE(r.input_surfaces);
  CHECK(r.surfaces == 1);
  CHECK(r.curves == 0);
}

TEST_CASE("two cubes sharing a face: non-manifold curves on three sheets", "[classify]") {
  const int n = 2;
  Model model = build(shapes::two_boxes(n));
  const ClassifyReport r = classify(model);
  CHECK(r.surfaces == 11);
  CHECK(r.curves == 12 + 12 - 4);
  CHECK(r.corners == 12);
  CHECK(r.nonmanifold_edges == 4 * n);
  CHECK(r.feature_edges == 20 * n);
  CHECK(r.boundary_loops == 0);
  REQUIRE(model.curves.size() == 20);

  // Model vertex positions, to find the shared square x = 1.
  std::vector<Vec3> position(model.num_model_vertices);
  for (auto v : model.mesh.vertices()) position[model.model_vertex(v)] = model.mesh.point(v);
  const std::vector<int> model_edges = curve_edge_counts(model);
  const std::vector<int> mesh_edges = mesh_edges_per_curve(model);
  int shared = 0;
  for (std::size_t c = 0; c < model.curves.size(); ++c) {
    bool on_square = true;
    for (int v : model.curves[c].vertices) on_square = on_square && position[v][0] == 1.0;
    CHECK(model_edges[c] == n);
    // One chain of model vertices; its edges exist on every sheet that meets there.
    CHECK(mesh_edges[c] == (on_square ? 3 : 1) * n);
    shared += on_square;
  }
  CHECK(shared == 4);
  // The three copies of a shared-square edge carry the same curve id.
  for (auto e : model.mesh.edges()) {
    if (!model.is_curve(e) || !model.has_copies(e.v0()) || !model.has_copies(e.v1())) continue;
    const int mb = model.model_vertex(e.v1());
    int copies = 0;
    model.for_each_copy(e.v0(), [&](VertexHandle a) {
      for (auto h : model.mesh.voh_range(a))
        if (model.model_vertex(h.to()) == mb) {
          ++copies;
          CHECK(model.curve(h.edge()) == model.curve(e));
        }
    });
    CHECK(copies == 3);
  }
  check_corners_consistent(model);
}

TEST_CASE("three fins on one edge: untagged sheets split at the non-manifold edge", "[classify]") {
  const int n = 3;
  Model model = build(fins(n));
  const ClassifyReport r = classify(model);
  CHECK(r.nonmanifold_edges == n);
  CHECK(r.surfaces == 3);
  // The shared edge, and 3 sides per fin split at the fin's two right-angled corners.
  CHECK(r.curves == 1 + 3 * 3);
  CHECK(r.corners == 2 + 3 * 2);
  check_corners_consistent(model);
}

TEST_CASE("open tube: two boundary loops without corners", "[classify]") {
  Model model = build(shapes::cylinder(1.0, 2.0, 16, 4));
  const ClassifyReport r = classify(model);
  CHECK(r.surfaces == 1);
  CHECK(r.curves == 2);
  CHECK(r.loops == 2);
  CHECK(r.corners == 0);
  CHECK(r.boundary_loops == 2);
  REQUIRE(model.curves.size() == 2);
  for (const Curve& c : model.curves) {
    CHECK(c.closed());
    CHECK(c.num_edges() == 16);
  }
}

TEST_CASE("smooth closed shapes have no curves", "[classify]") {
  SECTION("torus") {
    Model model = build(shapes::torus(2.0, 0.5, 32, 16));
    const ClassifyReport r = classify(model);
    CHECK(r.surfaces == 1);
    CHECK(r.curves == 0);
    CHECK(r.corners == 0);
    CHECK(r.boundary_loops == 0);
    CHECK(model.curves.empty());
  }
  SECTION("sphere") {
    Model model = build(shapes::sphere(1.0, 8));
    const ClassifyReport r = classify(model);
    CHECK(r.surfaces == 1);
    CHECK(r.curves == 0);
    CHECK(r.corners == 0);
  }
}

TEST_CASE("a user curve loop splits a sphere without corners", "[classify]") {
  Model model = build(shapes::sphere(1.0, 4));
  for (auto e : model.mesh.edges())
    if (model.mesh.point(e.v0())[2] == 0 && model.mesh.point(e.v1())[2] == 0)
      model.mesh.property(model.e_curve, e) = 0;
  const ClassifyReport r = classify(model);
  CHECK(r.surfaces == 2);
  CHECK(r.curves == 1);
  CHECK(r.loops == 1);
  CHECK(r.corners == 0);
  REQUIRE(model.curves.size() == 1);
  CHECK(model.curves[0].closed());
  CHECK(model.curves[0].num_edges() == 16);
}

TEST_CASE("user curves end where their input id changes; input corners stay", "[classify]") {
  Model model = build(shapes::sphere(1.0, 4));
  // The equator as two user curves: id 1 where both ends have y >= 0, id 0 elsewhere.
  for (auto e : model.mesh.edges()) {
    const Vec3 &a = model.mesh.point(e.v0()), &b = model.mesh.point(e.v1());
    if (a[2] == 0 && b[2] == 0) model.mesh.property(model.e_curve, e) = (a[1] >= 0 && b[1] >= 0) ? 1 : 0;
  }
  // A user corner off every curve: the north pole.
  for (auto v : model.mesh.vertices())
    if (model.mesh.point(v)[2] == 1.0) model.set_corner(v, 0);
  const ClassifyReport r = classify(model);
  CHECK(r.surfaces == 2);
  CHECK(r.curves == 2);  // the two halves meet at (+-1, 0, 0), smoothly, between the same surfaces
  CHECK(r.loops == 0);
  CHECK(r.corners == 3);
  const std::vector<int> counts = curve_edge_counts(model);
  REQUIRE(counts.size() == 2);
  CHECK(counts[0] == 8);  // the equator's 16 edges split at its two y = 0 vertices
  CHECK(counts[1] == 8);
}

TEST_CASE("flat patches: corners where the boundary turns", "[classify]") {
  SECTION("single triangle") {
    MeshSoup soup;
    soup.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
    soup.add_face({0, 1, 2});
    Model model = build(soup);
    const ClassifyReport r = classify(model);
    CHECK(r.surfaces == 1);
    CHECK(r.curves == 3);
    CHECK(r.corners == 3);
    CHECK(r.boundary_loops == 1);
    check_corners_consistent(model);
  }
  SECTION("square") {
    Model model = build(shapes::square(4));
    const ClassifyReport r = classify(model);
    CHECK(r.surfaces == 1);
    CHECK(r.curves == 4);
    CHECK(r.corners == 4);
    CHECK(r.boundary_loops == 1);
    for (int n : curve_edge_counts(model)) CHECK(n == 4);
  }
  SECTION("disk: a smooth boundary is one loop") {
    Model model = build(shapes::disk(8));
    const ClassifyReport r = classify(model);
    CHECK(r.surfaces == 1);
    CHECK(r.curves == 1);
    CHECK(r.loops == 1);
    CHECK(r.corners == 0);
    CHECK(r.boundary_loops == 1);
  }
  SECTION("a low corner angle breaks the disk boundary at every vertex") {
    Model model = build(shapes::disk(2));
    ClassifyOptions options;
    options.corner_angle = 1.0;
    const ClassifyReport r = classify(model, options);
    CHECK(r.curves == 8);
    CHECK(r.corners == 8);
  }
}

TEST_CASE("classify is repeatable on its own output", "[classify]") {
  Model model = build(shapes::two_boxes(3));
  const ClassifyReport first = classify(model);
  std::map<int, int> curve_sizes;
  const std::vector<Curve> curves = model.curves;
  const ClassifyReport second = classify(model);
  CHECK(second.surfaces == first.surfaces);
  CHECK(second.curves == first.curves);
  CHECK(second.corners == first.corners);
  REQUIRE(model.curves.size() == curves.size());
  for (std::size_t c = 0; c < curves.size(); ++c) CHECK(model.curves[c].vertices == curves[c].vertices);
}
