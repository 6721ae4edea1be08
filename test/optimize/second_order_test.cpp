// Second-order nodes (quadmesh --order 2) on an open cylinder meshed by the
// pipeline: one per edge, on T0, on the rim curves for rim edges, and an MSH
// file of 8-node quads that reads back as the linear mesh.
#include <catch2/catch.hpp>

#include <filesystem>
#include <set>

#include "core/build.hpp"
#include "core/shapes.hpp"
#include "io/mesh_io.hpp"
#include "io/model_io.hpp"
#include "optimize/second_order.hpp"
#include "pipeline/pipeline.hpp"
#include "quality/triangle_tree.hpp"

using namespace lq;

namespace {

constexpr double kLength = 2;

struct Cylinder {
  Model t0;
  QuadModel quads;
};

Cylinder meshed_cylinder() {
  Cylinder c;
  c.t0 = build_model<TriMesh>(shapes::cylinder(1, kLength, 48, 12));
  PipelineOptions options;
  options.size.size_rel = 0.12;
  Stats stats;
  c.quads = run_pipeline(c.t0, options, stats);
  classify_stage(c.t0, options.classify);
  return c;
}

}  // namespace

TEST_CASE("second-order nodes: one per edge, on T0, rim edges on the rims", "[second_order]") {
  const Cylinder c = meshed_cylinder();
  MeshSoup soup = model_soup(c.quads);
  const std::size_t corners = soup.points.size();
  const SecondOrderReport report = add_second_order_nodes(soup, c.t0);

  CHECK(report.nodes == static_cast<int>(c.quads.mesh.n_edges()));
  CHECK(soup.points.size() == corners + c.quads.mesh.n_edges());
  REQUIRE(soup.edge_nodes.size() == soup.face_vertices.size());
  REQUIRE(soup.line_mid_nodes.size() == soup.lines.size());
  CHECK(std::set<int>(soup.edge_nodes.begin(), soup.edge_nodes.end()).size() == c.quads.mesh.n_edges());

  const TriangleTree tree(c.t0.mesh);
  const double tolerance = 1e-9 * tree.bbox_diagonal();
  for (std::size_t v = corners; v < soup.points.size(); ++v) CHECK(tree.closest(soup.points[v]).distance < tolerance);
  // The chords' midpoints lie inside the cylinder: their nodes moved out onto it.
  CHECK(report.max_lift > 1e-3);
  // A rim edge's node stays on its rim (T0's polygon at z = 0 or z = L).
  REQUIRE_FALSE(soup.lines.empty());
  for (std::size_t l = 0; l < soup.lines.size(); ++l) {
    const double z = soup.points[soup.line_mid_nodes[l]][2];
    CHECK(std::min(std::abs(z), std::abs(z - kLength)) < tolerance);
  }
  // The middle node of every face edge is the one of that edge, whichever face asks.
  for (std::size_t f = 0; f < soup.num_faces(); ++f)
    for (std::size_t i = 0; i < 4; ++i) {
      const Vec3 chord = 0.5 * (soup.points[soup.face(f)[i]] + soup.points[soup.face(f)[(i + 1) % 4]]);
      CHECK((soup.points[soup.edge_nodes[soup.face_offsets[f] + i]] - chord).norm() <= report.max_lift + tolerance);
    }
}

TEST_CASE("an MSH file of second-order quads reads back as the linear mesh", "[second_order][msh]") {
  const Cylinder c = meshed_cylinder();
  MeshSoup soup = model_soup(c.quads);
  add_second_order_nodes(soup, c.t0);
  const std::string path = (std::filesystem::temp_directory_path() / "lq_second_order_test.msh").string();
  write_model_soup(path, soup);
  const QuadModel back = read_model<PolyMesh>(path);
  CHECK(back.mesh.n_vertices() == c.quads.mesh.n_vertices());
  CHECK(back.mesh.n_faces() == c.quads.mesh.n_faces());
  CHECK(back.curves.size() == c.quads.curves.size());
  // Vertex i is corner point i of the soup: the middle nodes dropped, the sidecar's numbering kept.
  for (auto v : back.mesh.vertices()) CHECK(back.mesh.point(v) == soup.points[back.model_vertex(v)]);
  for (auto f : back.mesh.faces()) CHECK(back.mesh.valence(f) == 4);
  // Only MSH holds second-order elements.
  CHECK_THROWS(write_mesh((std::filesystem::temp_directory_path() / "lq_second_order_test.obj").string(), soup));
  std::filesystem::remove(path);
  std::filesystem::remove(sidecar_path(path));
}
