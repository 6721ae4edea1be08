// MeshSoup: what a reader produces and a writer consumes. Plain arrays, no
// connectivity; `build_model` turns it into a Model, `model_to_soup` back.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/mesh.hpp"

namespace lq {

// The key of the undirected edge between points (or model vertices) a and
// b, for hash maps: the smaller index in the high 32 bits.
inline std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}

struct MeshSoup {
  std::vector<Vec3> points;
  // Polygons, concatenated: face f is face_vertices[face_offsets[f] .. face_offsets[f+1]).
  std::vector<int> face_vertices;
  std::vector<std::size_t> face_offsets{0};
  // Per face: surface id (>= 0), or empty when the input had none.
  std::vector<int> face_surface;
  // Optional surface names (index = surface id), e.g. OBJ group names.
  std::vector<std::string> surface_names;
  // Per vertex: bipartite label 0/1, or -1; empty when none.
  std::vector<int> vertex_label;
  // Input line elements (MSH curves): vertex pairs and their curve tags.
  std::vector<std::array<int, 2>> lines;
  std::vector<int> line_tag;
  // Second-order elements (MSH writes them; empty for first order): per face
  // corner i, the point in the middle of the face's edge (i, i+1),
  // concatenated as face_vertices; per line, its middle point.
  std::vector<int> edge_nodes;
  std::vector<int> line_mid_nodes;
  // Sidecar record lines carried inside the mesh stream (OBJ "#lq " comments).
  std::vector<std::string> sidecar;
  // What the reader repaired or ignored, one human-readable line each.
  std::vector<std::string> warnings;

  std::size_t num_faces() const { return face_offsets.size() - 1; }
  std::size_t face_size(std::size_t f) const { return face_offsets[f + 1] - face_offsets[f]; }
  const int* face(std::size_t f) const { return face_vertices.data() + face_offsets[f]; }

  void add_face(const int* v, std::size_t n, int surface = -1) {
    face_vertices.insert(face_vertices.end(), v, v + n);
    face_offsets.push_back(face_vertices.size());
    if (surface >= 0 || !face_surface.empty()) {
      face_surface.resize(num_faces() - 1, 0);
      face_surface.push_back(surface < 0 ? 0 : surface);
    }
  }
  void add_face(std::initializer_list<int> v, int surface = -1) { add_face(v.begin(), v.size(), surface); }
};

}  // namespace lq
