// Error types that the tools map onto exit codes (see DESIGN.md):
// InputError -> 3 (unreadable or invalid input), MeshingError -> 4 (a bug).
#pragma once

#include <stdexcept>
#include <string>

namespace lq {

struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct MeshingError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace lq
