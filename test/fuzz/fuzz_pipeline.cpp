// libFuzzer harness of the whole pipeline: the bytes are an OFF file; a small
// mesh that reads and builds goes through quadmesh's default chain at a
// coarse size. Accepted: an all-quad result, InputError, or MeshingError
// (a clear message). A crash, a sanitizer report, a non-quad face, another
// exception or a hang is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>

#include "core/build.hpp"
#include "core/error.hpp"
#include "io/mesh_io.hpp"
#include "pipeline/pipeline.hpp"

namespace {
constexpr std::size_t kMaxFaces = 200;  // keeps one run in milliseconds
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const lq::MeshSoup soup = lq::read_mesh(in, lq::Format::OFF, "fuzz");
    if (soup.num_faces() > kMaxFaces) return 0;
    lq::PipelineOptions options;
    options.size.size_rel = 0.1;
    lq::Stats stats;
    const lq::QuadModel quads = lq::run_pipeline(lq::build_model<lq::TriMesh>(soup), options, stats);
    for (auto f : quads.mesh.faces())
      if (quads.mesh.valence(f) != 4) std::abort();
  } catch (const lq::InputError&) {
  } catch (const lq::MeshingError&) {
  }
  return 0;
}
