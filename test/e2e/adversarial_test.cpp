// The whole pipeline on adversarial inputs built in code (issue 8): slivers,
// needles, near-duplicate points, curves shorter than the size, a surface
// thinner than the size, a cone, a surface that is one triangle. Every loop
// must end, and the quads must meet the bars (at the coarse sizes, where the
// paper saw defects, all but the distance bar: coarse quads are chords).
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "core/shapes.hpp"
#include "e2e_checks.hpp"

using namespace lq;
using namespace lq::e2e;

namespace {

MeshSoup one_triangle() {
  MeshSoup soup;
  soup.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.3, 0.8, 0)};
  soup.add_face({0, 1, 2});
  return soup;
}

// The unit square as a fan from (0, 0) to its two far sides cut in n parts
// each: 2n triangles, the narrowest with an angle of about 45/n degrees.
MeshSoup needle_fan(int n) {
  MeshSoup soup;
  soup.points.push_back(Vec3(0, 0, 0));
  for (int i = 0; i <= n; ++i) soup.points.push_back(Vec3(1, double(i) / n, 0));      // x = 1, up
  for (int i = n - 1; i >= 0; --i) soup.points.push_back(Vec3(double(i) / n, 1, 0));  // y = 1, leftwards
  for (int i = 1; i + 1 < static_cast<int>(soup.points.size()); ++i) soup.add_face({0, i, i + 1});
  return soup;
}

// A square strip of n columns in three rows, the middle row 1e-7 high:
// 2n sliver triangles across the square.
MeshSoup sliver_band(int n) {
  MeshSoup soup;
  const double rows[] = {0, 0.5, 0.5 + 1e-7, 1};
  for (double y : rows)
    for (int i = 0; i <= n; ++i) soup.points.push_back(Vec3(double(i) / n, y, 0));
  for (int r = 0; r < 3; ++r)
    for (int i = 0; i < n; ++i) {
      const int a = r * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      soup.add_face({a, b, d});
      soup.add_face({a, d, c});
    }
  return soup;
}

// The unit square in 8 x 8 cells with one more vertex 1e-12 from a grid vertex,
// splitting a triangle next to it.
MeshSoup near_duplicate() {
  MeshSoup soup = shapes::square(8);
  MeshSoup out;
  out.points = soup.points;
  const Vec3 twin = soup.points[soup.face(0)[0]] + Vec3(1e-12, 1e-12, 0);
  out.points.push_back(twin);
  const int t = static_cast<int>(out.points.size()) - 1;
  for (std::size_t f = 0; f < soup.num_faces(); ++f) {
    const int* v = soup.face(f);
    if (f == 0) {
      out.add_face({v[0], v[1], t});
      out.add_face({v[1], v[2], t});
      out.add_face({v[2], v[0], t});
    } else {
      out.add_face(v, soup.face_size(f));
    }
  }
  return out;
}

// A closed cone: apex over a disk of n sides, the base a fan from its centre.
MeshSoup cone(int n) {
  MeshSoup soup;
  soup.points = {Vec3(0, 0, 1), Vec3(0, 0, 0)};
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    soup.points.push_back(Vec3(0.4 * std::cos(a), 0.4 * std::sin(a), 0));
  }
  for (int i = 0; i < n; ++i) {
    const int a = 2 + i, b = 2 + (i + 1) % n;
    soup.add_face({0, a, b});
    soup.add_face({1, b, a});
  }
  return soup;
}

struct Case {
  std::string name;
  MeshSoup soup;
  bool small_features = true;  // off: the size is not bounded by the thickness, so it stays above it
};

}  // namespace

TEST_CASE("adversarial inputs mesh to valid all-quad meshes at every size", "[e2e][adversarial]") {
  const Case cases[] = {
      {"one triangle", one_triangle()},
      {"needle fan", needle_fan(64)},
      {"sliver band", sliver_band(16)},
      {"near-duplicate vertex", near_duplicate()},
      {"cone", cone(24)},
      // The thickness bound (h <= t / 2) makes the size follow a thin wall ...
      {"slab as thick as 3% of the diagonal", shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 0.04), 6)},
      // ... unless it is off: then the wall is far thinner than the size.
      {"slab thinner than the size", shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 0.002), 6), false},
      {"curves shorter than the size", shapes::box(Vec3(0, 0, 0), Vec3(1, 0.03, 0.03), 4)},
  };
  for (const Case& c : cases)
    for (double size_rel : {0.5, 0.1, 0.02}) {
      const std::string name = c.name + " at " + std::to_string(size_rel);
      INFO(name);
      PipelineOptions options;
      options.size.size_rel = size_rel;
      options.size.small_features = c.small_features;
      const Meshed m = mesh_model(build_model<TriMesh>(c.soup), options);
      check_bars(m, name, size_rel <= 0.02 ? 0.005 : 1.0);
    }
}
