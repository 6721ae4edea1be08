// Uniform refinement and its needle cleanup (the direct route's T0 for pairing).
#include <catch2/catch.hpp>

#include "remesh/refine.hpp"
#include "remesh_checks.hpp"

using namespace lq;
using lq::remesh_test::classified;

namespace {

// A flat fan of slivers: apex (0, 0) to the points (10, 0.1 k) of a far side,
// k = 0..8, whose long edges are nearly parallel, so that their midpoints crowd.
MeshSoup sliver_fan() {
  MeshSoup soup;
  soup.points.push_back(Vec3(0, 0, 0));
  for (int k = 0; k <= 8; ++k) soup.points.push_back(Vec3(10, 0.1 * k, 0));
  for (int k = 0; k < 8; ++k) soup.add_face({0, k + 1, k + 2});
  return soup;
}

// The edges shorter than `length` with an end of index first_vertex or above
// (added by the refinement).
int short_edges(const Model& model, double length, int first_vertex) {
  int n = 0;
  for (auto e : model.mesh.edges())
    if (!e.deleted() && (e.v0().idx() >= first_vertex || e.v1().idx() >= first_vertex) &&
        model.mesh.calc_edge_length(e) < length)
      ++n;
  return n;
}

}  // namespace

TEST_CASE("the needles of a refined sliver fan collapse, the fan stays flat and whole", "[remesh]") {
  Model model = classified(sliver_fan());
  const int originals = static_cast<int>(model.mesh.n_vertices());
  RefineOptions refine;
  refine.max_edge_length = 1;
  CHECK(refine_uniformly(model, refine) > 0);
  const double min_edge = 1.0 / 8;
  CHECK(short_edges(model, min_edge, originals) == 320);  // crowded midpoints all along the fan

  // 304 collapses leave 2 short edges: one across the fan's tip, narrower
  // than min_edge, between two boundary vertices (neither may leave its
  // boundary line), one whose collapse every check refuses.
  CHECK(collapse_short_edges(model, min_edge, 1.0 / 20, originals) == 304);
  CHECK(short_edges(model, min_edge, originals) == 2);
  double area = 0;
  for (auto f : model.mesh.faces()) {
    if (f.deleted()) continue;
    CHECK(model.mesh.calc_face_normal(f)[2] > 0.999);  // flat and not flipped
    area += model.mesh.calc_face_area(f);
  }
  CHECK(area == Approx(0.5 * 10 * 0.8));
  for (int v = 0; v < originals; ++v) CHECK_FALSE(model.mesh.status(VertexHandle(v)).deleted());
}
