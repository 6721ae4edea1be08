#include "field/geometry.hpp"

#include <cmath>

namespace lq::field_geometry {

Geometry geometry_of(const Model& model) {
  const TriMesh& mesh = model.mesh;
  Geometry g;
  g.face_normal.assign(mesh.n_faces(), Vec3(0, 0, 1));
  g.face_area.assign(mesh.n_faces(), 0.0);
  std::vector<Vec3> weighted(mesh.n_vertices(), Vec3(0, 0, 0));
  for (auto f : mesh.faces()) {
    if (f.deleted()) continue;
    auto h = f.halfedge();
    const Vec3& p0 = mesh.point(h.from());
    const Vec3& p1 = mesh.point(h.to());
    const Vec3& p2 = mesh.point(h.next().to());
    const Vec3 c = OpenMesh::cross(p1 - p0, p2 - p0);  // twice the area times the normal
    g.face_area[f.idx()] = 0.5 * c.norm();
    g.face_normal[f.idx()] = unit_or(c, Vec3(0, 0, 1));
    for (auto v : f.vertices()) weighted[v.idx()] += c;
  }
  g.vertex_normal.resize(mesh.n_vertices());
  for (auto v : mesh.vertices()) {
    Vec3& normal = g.vertex_normal[v.idx()];
    normal = unit_or(weighted[v.idx()], Vec3(0, 0, 0));
    if (normal != Vec3(0, 0, 0)) continue;
    normal = Vec3(0, 0, 1);  // faces that cancel out: the last one's normal
    for (auto f : v.faces()) normal = g.face_normal[f.idx()];
  }
  g.on_feature.assign(mesh.n_vertices(), 0);
  for (auto e : mesh.edges())
    if (!e.deleted() && is_feature(model, e)) g.on_feature[e.v0().idx()] = g.on_feature[e.v1().idx()] = 1;
  return g;
}

}  // namespace lq::field_geometry
