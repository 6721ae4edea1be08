// An R-tree of axis-aligned boxes with an integer payload (Boost.Geometry):
// the spatial index behind closest-point queries (quality/) and ray casts
// (field/). Header-only; include it from .cpp files.
#pragma once

#include <initializer_list>
#include <utility>

// Boost 1.74 reaches one of its own deprecated headers from geometry.hpp.
#define BOOST_ALLOW_DEPRECATED_HEADERS
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <boost/iterator/function_output_iterator.hpp>

#include "core/mesh.hpp"

namespace lq::box_tree {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using BoxPoint = bg::model::point<double, 3, bg::cs::cartesian>;
using Box = bg::model::box<BoxPoint>;
using BoxEntry = std::pair<Box, int>;  // a box and the index of what it bounds
using BoxTree = bgi::rtree<BoxEntry, bgi::rstar<16>>;

inline BoxPoint box_point(const Vec3& p) { return BoxPoint(p[0], p[1], p[2]); }

// The smallest box holding the points.
inline Box box_around(std::initializer_list<Vec3> points) {
  Vec3 lo = *points.begin(), hi = lo;
  for (const Vec3& p : points) lo.minimize(p), hi.maximize(p);
  return Box(box_point(lo), box_point(hi));
}

}  // namespace lq::box_tree
