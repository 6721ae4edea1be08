// Quad soups for the quality tests: the shapes' triangle pairs merged back
// into their grid cells, and small hand-made quad fans.
#pragma once

#include "core/soup.hpp"

namespace lq::test {

// Every shape of lq::shapes emits a grid cell as the triangles (a, b, c) and
// (a, c, d) in a row: this merges each such pair into the quad (a, b, c, d).
inline MeshSoup pair_triangles(const MeshSoup& triangles) {
  MeshSoup quads;
  quads.points = triangles.points;
  quads.surface_names = triangles.surface_names;
  for (std::size_t f = 0; f + 1 < triangles.num_faces(); f += 2) {
    const int* t0 = triangles.face(f);
    const int* t1 = triangles.face(f + 1);
    quads.add_face({t0[0], t0[1], t0[2], t1[2]}, triangles.face_surface.empty() ? -1 : triangles.face_surface[f]);
  }
  return quads;
}

// A fan of quads (center, ring[2i], ring[2i+1], ring[2i+2]) around point 0,
// closed (the ring wraps around) or open (the fan ends on the boundary).
inline MeshSoup quad_fan(const Vec3& center, const std::vector<Vec3>& ring, bool closed) {
  MeshSoup soup;
  soup.points.push_back(center);
  soup.points.insert(soup.points.end(), ring.begin(), ring.end());
  const int n = static_cast<int>(ring.size());
  const int quads = closed ? n / 2 : (n - 1) / 2;
  for (int i = 0; i < quads; ++i)
    soup.add_face({0, 1 + 2 * i, 1 + 2 * i + 1, 1 + (2 * i + 2) % n});
  return soup;
}

}  // namespace lq::test
