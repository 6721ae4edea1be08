// build_model: from a MeshSoup to a Model, repairing what real files get wrong.
#pragma once

#include <string>
#include <vector>

#include "core/model.hpp"
#include "core/soup.hpp"

namespace lq {

struct BuildOptions {
  // Points closer than this are welded into one vertex; 0 welds exact duplicates only.
  double weld_tolerance = 0.0;
  // A triangle is degenerate when twice its area is below this fraction of its
  // longest edge squared (collinear or coincident corners); negative keeps all.
  double degenerate_ratio = 1e-12;
};

// What build_model repaired; every count is also a line of warnings().
struct BuildReport {
  int welded_vertices = 0;         // points merged into another one
  int unused_vertices = 0;         // points referenced by no face
  int polygons_triangulated = 0;   // polygons fan-split into triangles
  int degenerate_faces = 0;        // zero-area faces removed
  int t_junctions_fixed = 0;       // neighbours split at a degenerate face's middle vertex
  int duplicate_faces = 0;         // faces with the vertex set of an earlier face
  int flipped_faces = 0;           // faces reoriented to agree with their sheet
  int nonmanifold_edges = 0;       // edges with three or more faces
  int vertex_copies = 0;           // extra vertex copies made to keep sheets manifold
  std::vector<int> point_model;    // per soup point: its model vertex id, or -1 when dropped
  std::vector<std::string> warnings() const;
};

// Builds the model; throws InputError for input that cannot be meshed
// (non-finite coordinates, indices out of range, no face left).
// Faces keep the soup's surface ids, or kNone when the soup has none; edges
// that are input lines (MSH curves) get e:curve = the rank of their line tag
// among the distinct tags (0..k-1), all others kNone.
template <class Mesh>
ModelT<Mesh> build_model(const MeshSoup& soup, const BuildOptions& options = {},
                         BuildReport* report = nullptr);

// The welded soup of a model: point i is model vertex i (call compact() first
// after deletions), surfaces and labels kept.
template <class Mesh>
MeshSoup model_to_soup(const ModelT<Mesh>& model);

}  // namespace lq
