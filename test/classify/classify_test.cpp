#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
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

// A closed cone: apex (0, 0, tan(slope)) over the unit disk z = 0, `rings`
// rings of n_around vertices on the side and on the base, radii k / rings.
MeshSoup cone(double slope_degrees, int rings, int n_around) {
  MeshSoup soup;
  const double height = std::tan(slope_degrees * M_PI / 180);
  auto ring = [&](double r, double z) {
    const int first = static_cast<int>(soup.points.size());
    for (int i = 0; i < n_around; ++i) {
      const double t = 2 * M_PI * i / n_around;
      soup.points.push_back(Vec3(r * std::cos(t), r * std::sin(t), z));
    }
    return first;
  };
  // A disk-like patch from a centre vertex through its rings, facing up or down.
  auto fill = [&](int centre, const std::vector<int>& rings_out, bool up) {
    auto add = [&](int a, int b, int c) { up ? soup.add_face({a, b, c}) : soup.add_face({a, c, b}); };
    for (int i = 0; i < n_around; ++i) {
      const int j = (i + 1) % n_around;
      add(centre, rings_out[0] + i, rings_out[0] + j);
      for (std::size_t k = 0; k + 1 < rings_out.size(); ++k) {
        const int a = rings_out[k] + i, b = rings_out[k + 1] + i, c = rings_out[k + 1] + j, d = rings_out[k] + j;
        add(a, b, c);
        add(a, c, d);
      }
    }
  };
  soup.points.push_back(Vec3(0, 0, height));
  std::vector<int> side, base;
  for (int k = 1; k <= rings; ++k) side.push_back(ring(double(k) / rings, height * (rings - k) / rings));
  soup.points.push_back(Vec3(0, 0, 0));
  const int base_centre = static_cast<int>(soup.points.size()) - 1;
  for (int k = 1; k < rings; ++k) base.push_back(ring(double(k) / rings, 0));
  base.push_back(side.back());  // the rim
  fill(0, side, true);
  fill(base_centre, base, false);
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

TEST_CASE("angle features inside a tagged surface: always without input curves, else on request", "[classify]") {
  MeshSoup soup = shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1), 2, true);
  for (int& s : soup.face_surface) s = 7;  // one tag for the whole box
  // Tags without any curve (an OBJ material) say nothing about the creases:
  // found inside the tag, they split it as they split an untagged box.
  Model model = build(soup);
  ClassifyReport r = classify(model);
  CHECK(r.input_surfaces);
  CHECK(r.surfaces == 6);
  CHECK(r.curves == 12);
  CHECK(r.corners == 8);

  // With an input curve (here one mesh edge of the box edge x = y = 0) the
  // tags and curves are taken to be complete.
  auto with_input_curve = [&] {
    Model m = build(soup);
    for (auto e : m.mesh.edges()) {
      const Vec3 &a = m.mesh.point(e.v0()), &b = m.mesh.point(e.v1());
      if (a[0] == 0 && a[1] == 0 && b[0] == 0 && b[1] == 0 && std::min(a[2], b[2]) == 0) m.mesh.property(m.e_curve, e) = 0;
    }
    return m;
  };
  model = with_input_curve();
  r = classify(model);
  CHECK(r.surfaces == 1);
  CHECK(model.surface(*model.mesh.faces().begin()) == 0);  // tag 7 renumbered to 0
  CHECK(r.curves == 1);
  CHECK(r.feature_edges == 1);
  CHECK(r.corners == 2 + 7);  // the curve's ends, and the box corners off it: cone tips (defect 90 degrees)
  CHECK(r.cone_corners == 7);

  ClassifyOptions options;
  options.detect_angle_features_in_tagged_surfaces = true;
  model = with_input_curve();
  r = classify(model, options);
  CHECK(r.surfaces == 6);
  CHECK(r.curves == 13);  // the input curve ends where its id changes, halfway along its box edge
  CHECK(r.corners == 9);
  CHECK(r.cone_corners == 0);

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

TEST_CASE("one material over a step of sliver faces: both creases are curves", "[classify]") {
  // Like bad_c3d_beetle.obj (one usemtl, no curves): a 0.003 wide, 0.065
  // long strip of slivers standing at 90 degrees between two flat strips.
  const std::vector<std::array<double, 2>> profile = {{-0.05, 0}, {0, 0}, {0, 0.003}, {0.05, 0.003}};  // (x, z)
  const int n = 4;  // segments along y
  MeshSoup soup;
  for (const auto& xz : profile)
    for (int j = 0; j <= n; ++j) soup.points.push_back(Vec3(xz[0], 0.065 * j / n, xz[1]));
  for (int i = 0; i + 1 < static_cast<int>(profile.size()); ++i)
    for (int j = 0; j < n; ++j) {
      const int a = i * (n + 1) + j, b = a + n + 1;
      soup.add_face({a, b, b + 1}, 0);
      soup.add_face({a, b + 1, a + 1}, 0);
    }
  soup.surface_names = {"None"};
  Model model = build(soup);
  const ClassifyReport r = classify(model);
  CHECK(r.input_surfaces);
  CHECK(r.surfaces == 3);  // the flat strips and the step between the creases, named after their tag
  CHECK(model.surface_names == std::vector<std::string>(3, "None"));
  CHECK(r.feature_edges == 2 * n + 2 * 3 + 2 * n);  // two creases, the boundary
  CHECK(r.corners == 8);                           // crease ends and the 4 turns of the boundary
  CHECK(r.curves == 10);
  std::map<int, Vec3> position;  // per model vertex
  for (auto v : model.mesh.vertices()) position[model.model_vertex(v)] = model.mesh.point(v);
  int crease_curves = 0;  // curves at x = 0 from y = 0 to y = 0.065
  for (const Curve& c : model.curves) {
    bool on_crease = c.num_edges() == n;
    for (int m : c.vertices) on_crease = on_crease && position[m][0] == 0;
    crease_curves += on_crease && position[c.vertices.front()][1] != position[c.vertices.back()][1];
  }
  CHECK(crease_curves == 2);
  check_corners_consistent(model);
}

// A ridge that fades out inside its surface: z = s(x) (1 - |y|) over
// [0, 3] x [-1, 1], s = slope (1 - x / 2)^2 up to x = 2, flat beyond (no crease
// across x). Its crease runs from the boundary at x = 0 into the surface until
// its dihedral angle drops below 40 degrees: the two slopes meet again beyond
// its end, so it separates no two surfaces.
MeshSoup fading_ridge(double slope) {
  const int nx = 30, ny = 8;
  MeshSoup soup;
  for (int i = 0; i <= nx; ++i)
    for (int j = 0; j <= ny; ++j) {
      const double x = 3.0 * i / nx, y = -1 + 2.0 * j / ny, fade = std::max(0.0, 1 - x / 2);
      soup.points.push_back(Vec3(x, y, slope * fade * fade * (1 - std::abs(y))));
    }
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      const int a = i * (ny + 1) + j, b = a + ny + 1;
      soup.add_face({a, b, b + 1});
      soup.add_face({a, b + 1, a + 1});
    }
  return soup;
}

TEST_CASE("a crease inside its surface stays a curve only when it is sharp on average", "[classify]") {
  auto ridge_curves = [](const Model& model) {  // curves without a boundary edge
    std::vector<char> on_boundary(model.curves.size(), 0);
    for (auto e : model.mesh.edges())
      if (model.is_curve(e) && model.mesh.is_boundary(e)) on_boundary[model.curve(e)] = 1;
    return std::count(on_boundary.begin(), on_boundary.end(), 0);
  };
  auto ridge = [](double slope, double inner_crease_angle, ClassifyReport& report) {
    ClassifyOptions options;
    options.inner_crease_angle = inner_crease_angle;
    Model model = build(fading_ridge(slope));
    report = classify(model, options);
    return model;
  };
  ClassifyReport r;
  SECTION("soft (dihedral 68 degrees at the boundary, 55 on average): dropped") {
    const Model model = ridge(1.1, 60, r);
    CHECK(r.surfaces == 1);
    CHECK(ridge_curves(model) == 0);
    CHECK(r.curves == 5);  // the boundary, between its 4 turns and its kink where the ridge meets it
    CHECK(r.corners == 5);
    const Model kept = ridge(1.1, ClassifyOptions().inner_crease_angle, r);  // by default every crease stays
    CHECK(ridge_curves(kept) == 1);
    CHECK(r.corners == 6);  // and the ridge's inner end
    check_corners_consistent(kept);
  }
  SECTION("sharp (82 degrees at the boundary, 64 on average): kept") {
    const Model model = ridge(3.0, 60, r);
    CHECK(r.surfaces == 1);
    CHECK(ridge_curves(model) == 1);
    CHECK(r.corners == 6);
    check_corners_consistent(model);
  }
}

TEST_CASE("a cone tip off every curve is a corner", "[classify]") {
  auto apex_is_the_corner = [](const Model& model) {
    for (auto v : model.mesh.vertices())
      if (model.is_corner(v)) return model.mesh.point(v)[0] == 0 && model.mesh.point(v)[1] == 0 && model.mesh.point(v)[2] > 0;
    return false;
  };
  SECTION("slope 20 degrees (angle defect 22): the apex") {
    Model model = build(cone(20, 4, 16));
    const ClassifyReport r = classify(model);
    CHECK(r.surfaces == 2);  // side and base, split by the rim
    CHECK(r.curves == 1);
    CHECK(r.loops == 1);
    CHECK(r.corners == 1);
    CHECK(r.cone_corners == 1);
    CHECK(apex_is_the_corner(model));
    check_corners_consistent(model);
  }
  SECTION("slope 8 degrees (angle defect 3.5, below cone_defect): none") {
    Model model = build(cone(8, 4, 16));
    const ClassifyReport r = classify(model);
    CHECK(r.curves == 1);
    CHECK(r.corners == 0);
  }
  SECTION("apex 0.3% of the diagonal above its link: none, unless cone_height_rel is below that") {
    Model model = build(cone(20, 40, 16));  // the first ring at radius 0.025: 0.0091 below the apex
    ClassifyReport r = classify(model);
    CHECK(r.corners == 0);
    model = build(cone(20, 40, 16));
    ClassifyOptions options;
    options.cone_height_rel = 0.002;
    r = classify(model, options);
    CHECK(r.corners == 1);
    CHECK(r.cone_corners == 1);
    CHECK(apex_is_the_corner(model));
  }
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

// The spheres below have 8 cells per cube side: sphere(1, 4) is so coarse
// (192 triangles) that its vertices are cone tips at the default options.
TEST_CASE("a user curve loop splits a sphere without corners", "[classify]") {
  Model model = build(shapes::sphere(1.0, 8));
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
  CHECK(model.curves[0].num_edges() == 32);
}

TEST_CASE("user curves end where their input id changes; input corners stay", "[classify]") {
  Model model = build(shapes::sphere(1.0, 8));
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
  CHECK(counts[0] == 16);  // the equator's 32 edges split at its two y = 0 vertices
  CHECK(counts[1] == 16);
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
