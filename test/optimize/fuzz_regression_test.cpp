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

// A tetrahedron: smoothing's diagonal collapse, undone, rebuilds the quad
// under a new handle; the next corner tried read the deleted face.
TEST_CASE("a tiny closed surface meshes through repairs that are undone", "[smooth][fuzz]") {
  std::ifstream in(LQ_SOURCE_DIR "/test/fuzz/corpus/pipeline/diagonal-collapse.off");
  REQUIRE(in);
  const MeshSoup soup = read_mesh(in, Format::OFF, "diagonal-collapse");
  PipelineOptions options;
  options.size.size_rel = 0.1;
  Stats stats;
  const QuadModel quads = run_pipeline(build_model<TriMesh>(soup), options, stats);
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
