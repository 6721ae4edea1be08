// The sidecar records of the field stage (docs/algorithms/field.md):
//   cross V DX DY DZ       the cross direction at model vertex V (unit, tangent)
//   singularity face F I4  face F has index I4 / 4
//   singularity vertex V I4  free vertex V has index I4 / 4
//   size V H               target edge length at model vertex V
// Vertex numbers are model vertex ids (= file vertex numbers of a compact
// model), face numbers face indices (= file face numbers of a compact model).
#pragma once

#include <string>
#include <vector>

#include "field/cross_field.hpp"
#include "field/size_field.hpp"

namespace lq {

// One "cross" record per model vertex (copies share it), then the singularities.
std::vector<std::string> cross_field_records(const CrossField& field, const Model& model);
// One "size" record per model vertex.
std::vector<std::string> size_field_records(const SizeField& sizes, const Model& model);

// The field of the "cross" records among `records` (other records are
// skipped); throws InputError("<name>: line N: <cause>") for a malformed
// record, a vertex out of range or without a record.
CrossField cross_field_from_records(const std::vector<std::string>& records, const Model& model,
                                    const std::string& name);
// The size field of the "size" records among `records`.
SizeField size_field_from_records(const std::vector<std::string>& records, const Model& model,
                                  const std::string& name);

// `records` without the field stage's own ("cross", "singularity", "size"),
// so that running the stage again replaces them.
std::vector<std::string> without_field_records(const std::vector<std::string>& records);

}  // namespace lq
