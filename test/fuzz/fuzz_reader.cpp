// libFuzzer harness of one reader (LQ_FUZZ_FORMAT: STL, OBJ, OFF, PLY or MSH):
// any bytes are read and built into a model. The contract (io/mesh_io.hpp,
// core/build.hpp): the result is a model, or InputError. Anything else (a
// crash, a sanitizer report, another exception, a hang) is a bug.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "core/build.hpp"
#include "core/error.hpp"
#include "io/mesh_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  try {
    const lq::MeshSoup soup = lq::read_mesh(in, lq::Format::LQ_FUZZ_FORMAT, "fuzz");
    lq::build_model<lq::TriMesh>(soup);
  } catch (const lq::InputError&) {
    // The one accepted failure: a clear message about the input.
  }
  return 0;
}
