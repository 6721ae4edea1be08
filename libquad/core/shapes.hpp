// Procedural shapes for tests, benchmarks and the bundled models: triangulated
// soups with known topology (and surface ids where the shape has faces).
#pragma once

#include "core/soup.hpp"

namespace lq::shapes {

// Box [lo, hi] with n x n grid cells per face; surface id per face when `tagged`.
MeshSoup box(const Vec3& lo, const Vec3& hi, int n, bool tagged = true);
// Two unit cubes sharing the face x = 1: 11 surfaces, the shared square's
// 4 edges carry 3 faces each (non-manifold).
MeshSoup two_boxes(int n);
// Open tube of radius r and height h, axis z: one surface, two boundary loops.
MeshSoup cylinder(double r, double h, int n_around, int n_height);
// Torus of radii R > r around the z axis: genus 1, no boundary.
MeshSoup torus(double R, double r, int n_major, int n_minor);
// Sphere of radius r: a box grid projected radially (6n^2 quads split in 2).
MeshSoup sphere(double r, int n);
// The unit square [0,1]^2 at z = 0, n x n cells.
MeshSoup square(int n);
// The unit disk at z = 0, from an n x n square grid mapped onto it.
MeshSoup disk(int n);

}  // namespace lq::shapes
