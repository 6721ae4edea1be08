// Inputs the fuzzers found (test/fuzz/corpus/pipeline/), run as the harness
// runs them: read as OFF, the whole default pipeline at 10% of the diagonal.
#include <catch2/catch.hpp>

#include <fstream>
#include <string>

#include "core/build.hpp"
#include "io/mesh_io.hpp"
#include "pipeline/pipeline.hpp"
#include "quality/quality.hpp"

using namespace lq;

namespace {

Model read_corpus_off(const std::string& name) {
  std::ifstream in(LQ_SOURCE_DIR "/test/fuzz/corpus/pipeline/" + name + ".off");
  REQUIRE(in);
  return build_model<TriMesh>(read_mesh(in, Format::OFF, name));
}

}  // namespace

// A tetrahedron: smoothing's diagonal collapse, undone, rebuilds the quad
// under a new handle; the next corner tried read the deleted face.
TEST_CASE("a tiny closed surface meshes through repairs that are undone", "[smooth][fuzz]") {
  PipelineOptions options;
  options.size.size_rel = 0.1;
  Stats stats;
  const QuadModel quads = run_pipeline(read_corpus_off("diagonal-collapse"), options, stats);
  const PolyMesh& mesh = quads.mesh;
  REQUIRE(mesh.n_faces() > 0);
  for (auto f : mesh.faces()) {
    REQUIRE(mesh.valence(f) == 4);
    CHECK(scaled_jacobian(mesh, f) > 0);
  }
  // Still a closed sphere: no boundary, V - E + F = 2 (E = 2F for quads).
  for (auto e : mesh.edges()) CHECK_FALSE(mesh.is_boundary(e));
  CHECK(static_cast<long>(mesh.n_vertices()) - static_cast<long>(mesh.n_faces()) == 2);
}

// A tetrahedron 500 long on a base of 3, meshed at 51: nearly every quad is
// below the floor, and each round of jumps raised them a little, so the
// smoothing measured 24000 quads per quad (10 s under the sanitizers). After
// work_per_quad, only tangles are worked on.
TEST_CASE("smoothing a needle whose quads are nearly all low does bounded work", "[smooth][fuzz]") {
  Model model = read_corpus_off("needle-tetrahedron");
  classify_stage(model, {});
  const Model t0 = model;
  SizeOptions size;
  size.size_rel = 0.1;
  const Fields fields = field_stage(model, size);
  remesh_stage(model, points_stage(model, fields), {});
  QuadModel quads = pair_stage(model, {}, {});
  const long faces = static_cast<long>(quads.mesh.n_faces());
  SmoothOptions options;
  SmoothReport report;
  smooth_quads(quads, t0, options, &report);
  // The budget, and the last search that crossed it; without the budget,
  // 5.6 million.
  CHECK(report.evaluations <= 2L * options.work_per_quad * faces);
  CHECK(report.inverted_after == 0);
  for (auto f : quads.mesh.faces()) {
    REQUIRE(quads.mesh.valence(f) == 4);
    CHECK(scaled_jacobian(quads.mesh, f) > 0);
  }
}
