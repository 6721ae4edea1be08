// Per-face and per-vertex geometry that the cross-field and the size field
// share (internal to libquad/field).
#pragma once

#include <cmath>
#include <vector>

#include "core/model.hpp"

namespace lq::field_geometry {

// A curve edge, or an open boundary edge (a curve too once classified).
inline bool is_feature(const Model& model, EdgeHandle e) {
  return model.is_curve(e) || model.mesh.is_boundary(e);
}

struct Geometry {
  std::vector<Vec3> face_normal;    // unit
  std::vector<double> face_area;
  std::vector<Vec3> vertex_normal;  // unit, area-weighted
  std::vector<char> on_feature;     // the vertex has a feature edge
};

Geometry geometry_of(const Model& model);

// v / |v|, or fallback for a zero or non-finite v. Inline: the cross-field
// calls it several times per edge.
inline Vec3 unit_or(const Vec3& v, const Vec3& fallback) {
  const double l = v.norm();
  return l > 0 && std::isfinite(l) ? v / l : fallback;
}

}  // namespace lq::field_geometry
