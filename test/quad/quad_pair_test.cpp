#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <utility>

#include "core/build.hpp"
#include "core/error.hpp"
#include "core/shapes.hpp"
#include "quad/quad_pair.hpp"

using namespace lq;

namespace {

using ModelEdgeKey = std::pair<int, int>;

template <class Mesh>
ModelEdgeKey key(const ModelT<Mesh>& model, VertexHandle a, VertexHandle b) {
  const int ma = model.model_vertex(a), mb = model.model_vertex(b);
  return {std::min(ma, mb), std::max(ma, mb)};
}

// A small classification of our own, independent of lq::classify: open
// boundaries and surface boundaries are curves; corners where the curve graph
// branches or a curve turns by more than 30 degrees.
Model classified(const MeshSoup& soup) {
  Model model = build_model<TriMesh>(soup);
  TriMesh& mesh = model.mesh;
  if (soup.face_surface.empty()) {
    for (auto f : mesh.faces()) mesh.property(model.f_surface, f) = 0;
    model.num_surfaces = 1;
  }
  std::map<ModelEdgeKey, std::vector<EdgeHandle>> sheets;
  for (auto e : mesh.edges()) sheets[key(model, e.v0(), e.v1())].push_back(e);
  std::vector<ModelEdgeKey> features;
  for (const auto& [k, edges] : sheets) {
    bool feature = false;
    for (EdgeHandle e : edges)
      feature = feature || mesh.is_boundary(e) ||
                model.surface(mesh.face_handle(mesh.halfedge_handle(e, 0))) !=
                    model.surface(mesh.face_handle(mesh.halfedge_handle(e, 1)));
    if (feature) features.push_back(k);
  }
  std::vector<VertexHandle> copy(model.num_model_vertices);
  for (auto v : mesh.vertices()) copy[model.model_vertex(v)] = v;
  std::vector<std::vector<int>> incident(model.num_model_vertices);
  for (int i = 0; i < int(features.size()); ++i) {
    incident[features[i].first].push_back(i);
    incident[features[i].second].push_back(i);
  }
  auto other = [&](int e, int v) { return features[e].first == v ? features[e].second : features[e].first; };
  std::vector<char> corner(model.num_model_vertices, 0);
  for (int v = 0; v < model.num_model_vertices; ++v) {
    if (incident[v].empty()) continue;
    if (incident[v].size() != 2) {
      corner[v] = 1;
      continue;
    }
    const Vec3 p = mesh.point(copy[v]);
    const Vec3 in = (p - mesh.point(copy[other(incident[v][0], v)])).normalized();
    const Vec3 out = (mesh.point(copy[other(incident[v][1], v)]) - p).normalized();
    corner[v] = in.dot(out) < std::cos(30.0 * M_PI / 180.0);
  }
  std::vector<int> curve(features.size(), Model::kNone);
  int num_curves = 0;
  auto trace = [&](int v, int e) {
    for (;;) {
      curve[e] = num_curves;
      v = other(e, v);
      if (corner[v]) break;
      const int next = incident[v][0] == e ? incident[v][1] : incident[v][0];
      if (curve[next] != Model::kNone) break;
      e = next;
    }
    ++num_curves;
  };
  for (int v = 0; v < model.num_model_vertices; ++v)
    if (corner[v])
      for (int e : incident[v])
        if (curve[e] == Model::kNone) trace(v, e);
  for (int e = 0; e < int(features.size()); ++e)
    if (curve[e] == Model::kNone) trace(features[e].first, e);
  for (int e = 0; e < int(features.size()); ++e)
    for (EdgeHandle se : sheets[features[e]]) mesh.property(model.e_curve, se) = curve[e];
  int corners = 0;
  for (int v = 0; v < model.num_model_vertices; ++v)
    if (corner[v]) model.set_corner(copy[v], corners++);
  update_curves(model);
  return model;
}

// Euler characteristic V - E + F of every surface, on model vertices and edges.
template <class Mesh>
std::vector<int> surface_euler(const ModelT<Mesh>& model) {
  std::vector<std::set<int>> vertices(model.num_surfaces);
  std::vector<std::set<ModelEdgeKey>> edges(model.num_surfaces);
  std::vector<int> faces(model.num_surfaces, 0);
  for (auto f : model.mesh.faces()) {
    const int s = model.surface(f);
    ++faces[s];
    for (auto h : model.mesh.fh_range(f)) {
      vertices[s].insert(model.model_vertex(h.from()));
      edges[s].insert(key(model, h.from(), h.to()));
    }
  }
  std::vector<int> chi(model.num_surfaces);
  for (int s = 0; s < model.num_surfaces; ++s)
    chi[s] = int(vertices[s].size()) - int(edges[s].size()) + faces[s];
  return chi;
}

template <class Mesh>
int curve_sheet_edges(const ModelT<Mesh>& model) {
  int n = 0;
  for (auto e : model.mesh.edges()) n += model.is_curve(e);
  return n;
}

int same_label_edges(const Model& model, FaceHandle f) {
  int n = 0;
  for (auto h : model.mesh.fh_range(f)) n += model.label(h.from()) == model.label(h.to());
  return n;
}

// Everything a pairing must satisfy, checked on the split triangle model and
// the quad model independently of the pairing code.
void check_pairing(const Model& tri, const QuadModel& quad, const PairReport& report,
                   const std::vector<int>& input_euler, int input_model_vertices) {
  // Every triangle has exactly one same-label edge, and it is not a curve edge.
  for (auto f : tri.mesh.faces()) {
    REQUIRE(same_label_edges(tri, f) == 1);
    for (auto h : tri.mesh.fh_range(f))
      if (tri.label(h.from()) == tri.label(h.to())) REQUIRE_FALSE(tri.is_curve(h.edge()));
  }
  // All-quad with four distinct model vertices per quad.
  CHECK(int(quad.mesh.n_faces()) == report.quads);
  CHECK(2 * report.quads == int(tri.mesh.n_faces()));
  for (auto f : quad.mesh.faces()) {
    std::set<int> corners;
    for (auto v : quad.mesh.fv_range(f)) corners.insert(quad.model_vertex(v));
    REQUIRE(corners.size() == 4);
    REQUIRE(quad.mesh.valence(f) == 4);
  }
  // The quad mesh is 2-colored: no edge at all joins equal labels (so no curve edge does).
  for (auto e : quad.mesh.edges()) {
    REQUIRE(quad.label(e.v0()) != Model::kNone);
    REQUIRE(quad.label(e.v0()) != quad.label(e.v1()));
  }
  // Curves kept on every sheet; topology of every surface kept.
  CHECK(curve_edge_counts(quad) == curve_edge_counts(tri));
  CHECK(curve_sheet_edges(quad) == curve_sheet_edges(tri));
  CHECK(quad.curves.size() == tri.curves.size());
  CHECK(surface_euler(quad) == input_euler);
  CHECK(surface_euler(tri) == input_euler);
  CHECK(quad.num_model_vertices == input_model_vertices + report.curve_steiner_points + report.steiner_points);
  CHECK(report.steiner_points == report.pair_splits + report.isolated_splits + report.fan_splits);
}

struct Shape {
  std::string name;
  MeshSoup soup;
  int curve_steiner_points;  // odd curves of the shape
};

}  // namespace

TEST_CASE("the even triangle of Fig. 9 needs exactly one Steiner point", "[quad]") {
  // A triangle split at its edge midpoints: an even boundary of 6 edges whose
  // alternating labels leave the inner triangle monochromatic.
  MeshSoup soup;
  const double h = std::sqrt(3.0) / 2;
  soup.points = {Vec3(0, 0, 0),      Vec3(1, 0, 0),        Vec3(0.5, h, 0),
                 Vec3(0.5, 0, 0),    Vec3(0.75, h / 2, 0), Vec3(0.25, h / 2, 0)};
  soup.add_face({0, 3, 5});
  soup.add_face({3, 1, 4});
  soup.add_face({5, 4, 2});
  soup.add_face({3, 4, 5});
  Model model = classified(soup);
  REQUIRE(model.curves.size() == 3);
  const std::vector<int> euler = surface_euler(model);
  PairReport report;
  const QuadModel quad = pair_triangles(model, {}, &report);
  CHECK_FALSE(report.curve_labels_kept);
  CHECK(report.curve_steiner_points == 0);
  CHECK(report.random_labels == 0);
  CHECK(report.monochromatic_before == 1);
  CHECK(report.monochromatic_after_smoothing == 1);
  CHECK(report.steiner_points == 1);
  CHECK(report.isolated_splits == 1);
  CHECK(report.triangles == 6);
  CHECK(report.quads == 3);
  CHECK(quad.mesh.n_vertices() == 7);
  // The corners share one label, the midpoints the other, the Steiner point the corners'.
  for (auto v : model.mesh.vertices())
    CHECK(model.label(v) == (model.is_corner(v) || v.idx() == 6 ? 0 : 1));
  check_pairing(model, quad, report, euler, 6);
}

TEST_CASE("two adjacent monochromatic triangles: their shared edge is split", "[quad]") {
  // A diamond c, q, d, p with an interior edge a-b; c, d, a, b labeled 0.
  MeshSoup soup;
  soup.points = {Vec3(0, 1, 0), Vec3(-1, 0, 0), Vec3(0, -1, 0), Vec3(1, 0, 0),
                 Vec3(-0.3, 0, 0), Vec3(0.3, 0, 0)};
  enum { c, q, d, p, a, b };
  soup.vertex_label = {0, 1, 0, 1, 0, 0};
  soup.add_face({c, q, a});
  soup.add_face({q, d, a});
  soup.add_face({c, a, b});
  soup.add_face({d, b, a});
  soup.add_face({c, b, p});
  soup.add_face({p, b, d});
  Model model = classified(soup);
  REQUIRE(model.curves.size() == 4);
  const std::vector<int> euler = surface_euler(model);
  PairReport report;
  const QuadModel quad = pair_triangles(model, {}, &report);
  CHECK(report.curve_labels_kept);
  CHECK(report.random_labels == 0);
  CHECK(report.monochromatic_before == 2);
  CHECK(report.monochromatic_after_smoothing == 2);  // given labels are not smoothed
  CHECK(report.pair_splits == 1);
  CHECK(report.isolated_splits == 0);
  CHECK(report.quads == 4);
  // The Steiner point is the midpoint of a-b, labeled 1.
  const VertexHandle steiner(6);
  CHECK(model.mesh.point(steiner)[0] == Approx(0.0).margin(1e-15));
  CHECK(model.label(steiner) == 1);
  check_pairing(model, quad, report, euler, 6);
}

TEST_CASE("a checkerboard labeling of a right-angled grid pairs into its cells", "[quad]") {
  for (int n : {4, 5}) {
    MeshSoup soup = shapes::square(n);
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) soup.vertex_label.push_back((i + j) % 2);
    Model model = classified(soup);
    const std::vector<int> euler = surface_euler(model);
    PairReport report;
    const QuadModel quad = pair_triangles(model, {}, &report);
    CHECK(report.curve_labels_kept);
    CHECK(report.curve_steiner_points == 0);  // odd curves are fine when labels alternate
    CHECK(curve_edge_counts(quad) == std::vector<int>(4, n));
    CHECK(report.random_labels == 0);
    CHECK(report.monochromatic_before == 0);
    CHECK(report.steiner_points == 0);
    CHECK(report.quads == n * n);
    for (auto f : quad.mesh.faces()) {
      double lo[2] = {1, 1}, hi[2] = {0, 0};
      for (auto v : quad.mesh.fv_range(f))
        for (int d = 0; d < 2; ++d)
          lo[d] = std::min(lo[d], quad.mesh.point(v)[d]), hi[d] = std::max(hi[d], quad.mesh.point(v)[d]);
      CHECK(hi[0] - lo[0] == Approx(1.0 / n));
      CHECK(hi[1] - lo[1] == Approx(1.0 / n));
    }
    check_pairing(model, quad, report, euler, (n + 1) * (n + 1));
  }
}

TEST_CASE("given labels that do not alternate on curves: curves relabeled, interior kept", "[quad]") {
  MeshSoup soup = shapes::square(5);
  soup.vertex_label.assign(soup.points.size(), 0);
  Model model = classified(soup);
  const std::vector<int> euler = surface_euler(model);
  PairReport report;
  const QuadModel quad = pair_triangles(model, {}, &report);
  CHECK_FALSE(report.curve_labels_kept);
  CHECK(report.curve_steiner_points == 4);
  CHECK(report.random_labels == 0);
  CHECK(report.label_flips == 0);
  for (int c : curve_edge_counts(quad)) CHECK(c == 6);
  // The 16 interior vertices keep label 0.
  int interior_zero = 0;
  for (auto v : model.mesh.vertices()) {
    bool on_curve = false;
    for (auto e : model.mesh.ve_range(v)) on_curve = on_curve || model.is_curve(e);
    interior_zero += !on_curve && v.idx() < 36 && model.label(v) == 0;
  }
  CHECK(interior_zero == 16);
  check_pairing(model, quad, report, euler, 36);
}

TEST_CASE("random labels and smoothing pair every shape, over many seeds", "[quad]") {
  const std::vector<Shape> shapes = {
      {"square", shapes::square(7), 4},  // 4 curves of 7 edges
      {"disk", shapes::disk(6), 0},      // one loop of 24 edges
      {"box", shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1), 3), 12},
      {"two boxes", shapes::two_boxes(3), 20},  // 20 curves of 3 edges, 4 of them on 3 sheets
      {"cylinder", shapes::cylinder(1, 2, 15, 4), 2},
      {"torus", shapes::torus(3, 1, 12, 6), 0},
      {"sphere", shapes::sphere(1, 4), 0},
  };
  int total_pair_splits = 0, total_isolated_splits = 0;
  for (const Shape& shape : shapes) {
    const Model input = classified(shape.soup);
    const std::vector<int> euler = surface_euler(input);
    double before = 0, after = 0, triangles = 0;
    for (unsigned seed = 1; seed <= 50; ++seed) {
      INFO(shape.name << ", seed " << seed);
      Model model = input;
      PairOptions options;
      options.seed = seed;
      PairReport report;
      const QuadModel quad = pair_triangles(model, options, &report);
      CHECK_FALSE(report.curve_labels_kept);
      CHECK(report.curve_steiner_points == shape.curve_steiner_points);
      for (int c : curve_edge_counts(quad)) CHECK(c % 2 == 0);
      CHECK(report.random_labels > 0);
      CHECK(report.smoothing_sweeps < options.max_smoothing_sweeps);
      CHECK(report.monochromatic_after_smoothing <= report.monochromatic_before);
      check_pairing(model, quad, report, euler, input.num_model_vertices);
      total_pair_splits += report.pair_splits;
      total_isolated_splits += report.isolated_splits;
      before += report.monochromatic_before;
      after += report.monochromatic_after_smoothing;
      triangles += int(input.mesh.n_faces());
    }
    INFO(shape.name);
    // Section 5.1: about a quarter of the triangles are monochromatic at random,
    // far fewer after smoothing.
    if (shape.name == "torus" || shape.name == "sphere") CHECK(before / triangles == Approx(0.25).margin(0.03));
    CHECK(after < 0.5 * before);
  }
  CHECK(total_pair_splits > 0);
  CHECK(total_isolated_splits > 0);
}

TEST_CASE("the same seed gives the same pairing", "[quad]") {
  const Model input = classified(shapes::torus(3, 1, 12, 6));
  Model first = input, second = input;
  PairReport a, b;
  pair_triangles(first, {}, &a);
  pair_triangles(second, {}, &b);
  CHECK(a.steiner_points == b.steiner_points);
  CHECK(a.label_flips == b.label_flips);
  for (auto v : first.mesh.vertices()) REQUIRE(first.label(v) == second.label(v));
}

TEST_CASE("unclassified models and bad labels are input errors", "[quad]") {
  Model unclassified = build_model<TriMesh>(shapes::square(3));
  for (auto f : unclassified.mesh.faces()) unclassified.mesh.property(unclassified.f_surface, f) = 0;
  unclassified.num_surfaces = 1;
  CHECK_THROWS_AS(pair_triangles(unclassified), InputError);

  Model bad_label = classified(shapes::square(3));
  bad_label.set_label(VertexHandle(5), 2);
  CHECK_THROWS_AS(pair_triangles(bad_label), InputError);
}
