// Sidecar records: the stage data that travels beside the mesh (docs/FORMATS.md).
// Plain text, one record per line; vertex numbers are 0-based indices of the
// mesh file's vertices (= model vertex ids of a compact model).
#pragma once

#include <string>
#include <vector>

#include "core/model.hpp"

namespace lq {

struct Sidecar {
  bool classified = false;                 // "classified": curves and corners are final
  int num_surfaces = 0;                    // "surfaces N"
  std::vector<std::string> surface_names;  // "surface ID NAME"
  std::vector<Curve> curves;               // "curve ID V0 V1 ... Vk"
  std::vector<int> corners;                // "corner ID V" (index = corner id)
  std::vector<int> labels;                 // "labels 01-1...": one char per vertex, or empty
  // Records of the field and point stages ("cross", "size", "singularity",
  // "point", "parent"), kept verbatim in order: their stages parse them.
  std::vector<std::string> stage_records;
};

// Whether a record keyword belongs to stage_records.
bool is_stage_record(const std::string& keyword);

// Throws InputError("<name>: line N: <cause>") for a record it cannot read.
Sidecar parse_sidecar(const std::vector<std::string>& lines, const std::string& name);
std::vector<std::string> format_sidecar(const Sidecar& sidecar);
// parse_sidecar(format_sidecar(sidecar)) without the text, for records
// format_sidecar can write (every number is an integer, so it reads back
// exactly): a surface name keeps its first word only, and the names are
// one per surface, or none when no surface has a name.
Sidecar as_read_back(Sidecar sidecar);

// The records of a model: surfaces, curves, corners, labels.
template <class Mesh>
Sidecar sidecar_of(const ModelT<Mesh>& model);

// Applies records to a model whose vertices are numbered as the file's
// (point_model maps file vertex -> model vertex, from BuildReport).
template <class Mesh>
void apply_sidecar(const Sidecar& sidecar, const std::vector<int>& point_model, ModelT<Mesh>& model,
                   const std::string& name);

}  // namespace lq
