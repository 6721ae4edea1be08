#include "core/shapes.hpp"

#include <cmath>

namespace lq::shapes {
namespace {

// Coordinates on a grid line computed by one expression, so that points that
// two patches share are bit-identical and welding merges them.
double lerp(double a, double b, int i, int n) { return i == n ? b : a + (b - a) * i / n; }

// An (n x n)-cell patch of the map (i, j) -> point(i, j), two triangles per cell,
// oriented by the (i, j) order.
template <class F>
void patch(MeshSoup& soup, int n, int surface, F&& point) {
  const int base = static_cast<int>(soup.points.size());
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) soup.points.push_back(point(i, j));
  auto id = [&](int i, int j) { return base + j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      soup.add_face({id(i, j), id(i + 1, j), id(i + 1, j + 1)}, surface);
      soup.add_face({id(i, j), id(i + 1, j + 1), id(i, j + 1)}, surface);
    }
}

// The six faces of a box as patches; `skip` omits one (index 0..5: -x +x -y +y -z +z).
void box_faces(MeshSoup& soup, const Vec3& lo, const Vec3& hi, int n, int& surface, bool tagged,
               int skip = -1) {
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      if (axis * 2 + side == skip) continue;
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      // Outward orientation: (u, v, axis) is right-handed, so swap u and v on the low side.
      const int a = side ? u : v, b = side ? v : u;
      patch(soup, n, tagged ? surface++ : -1, [&](int i, int j) {
        Vec3 p;
        p[axis] = side ? hi[axis] : lo[axis];
        p[a] = lerp(lo[a], hi[a], i, n);
        p[b] = lerp(lo[b], hi[b], j, n);
        return p;
      });
    }
}

}  // namespace

MeshSoup box(const Vec3& lo, const Vec3& hi, int n, bool tagged) {
  MeshSoup soup;
  int surface = 0;
  box_faces(soup, lo, hi, n, surface, tagged);
  return soup;
}

MeshSoup two_boxes(int n) {
  MeshSoup soup;
  int surface = 0;
  box_faces(soup, Vec3(0, 0, 0), Vec3(1, 1, 1), n, surface, true);
  box_faces(soup, Vec3(1, 0, 0), Vec3(2, 1, 1), n, surface, true, /*skip -x*/ 0);
  return soup;
}

MeshSoup cylinder(double r, double h, int n_around, int n_height) {
  MeshSoup soup;
  for (int j = 0; j <= n_height; ++j)
    for (int i = 0; i < n_around; ++i) {
      const double t = 2 * M_PI * i / n_around;
      soup.points.push_back(Vec3(r * std::cos(t), r * std::sin(t), lerp(0, h, j, n_height)));
    }
  auto id = [&](int i, int j) { return j * n_around + i % n_around; };
  for (int j = 0; j < n_height; ++j)
    for (int i = 0; i < n_around; ++i) {
      soup.add_face({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      soup.add_face({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return soup;
}

MeshSoup torus(double R, double r, int n_major, int n_minor) {
  MeshSoup soup;
  for (int j = 0; j < n_minor; ++j)
    for (int i = 0; i < n_major; ++i) {
      const double u = 2 * M_PI * i / n_major, v = 2 * M_PI * j / n_minor;
      soup.points.push_back(
          Vec3((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)));
    }
  auto id = [&](int i, int j) { return (j % n_minor) * n_major + i % n_major; };
  for (int j = 0; j < n_minor; ++j)
    for (int i = 0; i < n_major; ++i) {
      soup.add_face({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      soup.add_face({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return soup;
}

MeshSoup sphere(double r, int n) {
  MeshSoup soup = box(Vec3(-1, -1, -1), Vec3(1, 1, 1), n, false);
  for (Vec3& p : soup.points) p = p.normalized() * r;
  return soup;
}

MeshSoup square(int n) {
  MeshSoup soup;
  patch(soup, n, -1, [&](int i, int j) { return Vec3(lerp(0, 1, i, n), lerp(0, 1, j, n), 0); });
  return soup;
}

MeshSoup disk(int n) {
  MeshSoup soup;
  patch(soup, n, -1, [&](int i, int j) {
    const double x = lerp(-1, 1, i, n), y = lerp(-1, 1, j, n);
    return Vec3(x * std::sqrt(1 - y * y / 2), y * std::sqrt(1 - x * x / 2), 0);
  });
  return soup;
}

}  // namespace lq::shapes
