#include <catch2/catch.hpp>

#include <cmath>

#include "core/error.hpp"
#include "core/shapes.hpp"
#include "field/cross_field.hpp"
#include "field/size_field.hpp"
#include "points/points.hpp"
#include "remesh/remesh.hpp"
#include "points_checks.hpp"
#include "remesh/remesh_checks.hpp"

using namespace lq;
using lq::test::classified;

namespace {

SizeField uniform(const Model& model, double h) { return SizeField(model, std::vector<double>(model.mesh.n_vertices(), h)); }

// Points q at p + h a (a = +-x, +-y) within 10% of h.
std::vector<int> axis_neighbours(const PointSet& set, const GeneratedPoint& p, double h) {
  std::vector<int> found;
  for (const Vec3& a : {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0)})
    for (std::size_t i = 0; i < set.points.size(); ++i)
      if ((set.points[i].position - p.position - h * a).norm() < 0.1 * h) {
        found.push_back(static_cast<int>(i));
        break;
      }
  return found;
}

void check_square_grid(int cells, double h, int per_side) {
  const Model model = classified(shapes::square(cells));
  REQUIRE(model.curves.size() == 4);
  const CrossField cross = compute_cross_field(model);
  const SizeField size = uniform(model, h);
  PointReport report;
  PointOptions relaxed;  // the relaxation and the row alignment must leave a perfect grid as it is
  relaxed.relax_iterations = 4;
  relaxed.row_alignment = 0.2;
  const PointSet set = generate_points(model, cross, size, relaxed, &report);
  CHECK(report.corner_points == 4);
  CHECK(report.curve_points == 4 * (per_side - 1));
  CHECK(report.surface_points == (per_side - 1) * (per_side - 1));
  CHECK(set.num_curve_points == 4 * per_side);
  CHECK(report.relax_moves == 0);  // every point already at lattice offsets from its neighbours
  CHECK(report.aligned_candidates == 0);  // every candidate already on the row beside it
  CHECK(set.points.size() == static_cast<std::size_t>((per_side + 1) * (per_side + 1)));
  int complete = 0, interior = 0, grid_edges = 0, same_label = 0;
  for (const GeneratedPoint& p : set.points) {
    if (p.kind != PointKind::surface) continue;
    ++interior;
    const std::vector<int> n = axis_neighbours(set, p, h);
    complete += n.size() == 4 ? 1 : 0;
    for (int q : n) ++grid_edges, same_label += set.points[q].label == p.label ? 1 : 0;
  }
  CHECK(complete >= 0.95 * interior);
  CHECK(complete == interior);  // the field is exactly the axes: a perfect grid
  CHECK(grid_edges == 4 * interior);
  CHECK(same_label == 0);  // a checkerboard
  // From the boundary too: a curve point and its grid neighbours have opposite labels.
  int boundary_same = 0;
  for (const GeneratedPoint& p : set.points)
    if (p.kind != PointKind::surface)
      for (int q : axis_neighbours(set, p, h)) boundary_same += set.points[q].label == p.label ? 1 : 0;
  CHECK(boundary_same == 0);
  test::check_on_t0(model, set, 1e-12);
  test::check_curves_and_corners(model, set);
  CHECK(test::check_exclusion(model, cross, size, set, PointOptions().alpha) > 0);
}

}  // namespace

TEST_CASE("square, axis field, uniform h: a checkerboard grid", "[points]") {
  SECTION("h a multiple of the T0 grid") { check_square_grid(20, 0.1, 10); }
  SECTION("h across the T0 triangles") { check_square_grid(17, 0.1, 10); }
  SECTION("coarse T0, walks over several triangles") { check_square_grid(3, 1.0 / 12, 12); }
}

namespace {

struct Case {
  const char* name;
  MeshSoup soup;
  double h;
};

// The smooth shapes where fronts meet and the field turns.
std::vector<Case> meeting_front_cases() {
  std::vector<Case> cases;
  cases.push_back({"sphere", shapes::sphere(1, 8), 0.15});
  cases.push_back({"torus", shapes::torus(2, 0.7, 32, 12), 0.2});
  cases.push_back({"disk", shapes::disk(8), 0.1});
  return cases;
}

// The size field of the uniform size h.
SizeField uniform_size(const Model& model, double h) {
  SizeOptions options;
  options.size = h;
  return compute_size_field(model, options);
}

}  // namespace

TEST_CASE("curved and non-manifold shapes: on T0, even curves, corners, exclusion", "[points]") {
  const Case cases[] = {
      {"box", shapes::box(Vec3(0, 0, 0), Vec3(1, 2, 3), 6), 0.13},
      {"cylinder", shapes::cylinder(1, 2, 24, 8), 0.2},
      {"sphere", shapes::sphere(1, 8), 0.15},
      {"torus", shapes::torus(2, 0.7, 32, 12), 0.2},
      {"disk", shapes::disk(8), 0.1},
      {"two_boxes", shapes::two_boxes(5), 0.11},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    const Model model = classified(c.soup);
    const CrossField cross = compute_cross_field(model);
    const SizeField size = uniform_size(model, c.h);
    PointReport report;
    const PointSet set = generate_points(model, cross, size, {}, &report);
    CHECK(report.surface_points > 0);
    CHECK(report.corner_points + report.curve_points == set.num_curve_points);
    CHECK(report.surface_points + set.num_curve_points == static_cast<int>(set.points.size()));
    CHECK(report.candidates == report.surface_points - report.seed_points + report.rejected_exclusion + report.rejected_left_surface +
                                   report.rejected_walk);
    CHECK(report.rejected_walk == 0);
    CHECK(report.mean_walk_triangles() >= 1);
    test::check_on_t0(model, set, 1e-12 * bbox_diagonal(model.mesh));
    test::check_curves_and_corners(model, set);
    CHECK(test::check_exclusion(model, cross, size, set, PointOptions().alpha) > 0);
    // Every surface gets points.
    std::vector<int> per_surface(model.num_surfaces, 0);
    for (const GeneratedPoint& p : set.points)
      if (p.kind == PointKind::surface) ++per_surface.at(p.surface);
    CHECK(*std::min_element(per_surface.begin(), per_surface.end()) > 0);

    // Records: the same points, bit for bit.
    const std::vector<std::string> records = point_records(set, model);
    REQUIRE(records.size() == set.points.size());
    const PointSet back = points_from_records(records, model, "records");
    REQUIRE(back.points.size() == set.points.size());
    CHECK(back.num_curve_points == set.num_curve_points);
    int differ = 0;
    for (std::size_t i = 0; i < set.points.size(); ++i) {
      const GeneratedPoint &a = set.points[i], &b = back.points[i];
      differ += a.kind == b.kind && a.position == b.position && a.vertex == b.vertex && a.edge == b.edge &&
                        a.t == b.t && a.face == b.face && a.bary == b.bary && a.surface == b.surface &&
                        a.curve == b.curve && a.label == b.label && a.parent == b.parent
                    ? 0
                    : 1;
    }
    CHECK(differ == 0);
    CHECK(point_records(back, model) == records);
  }
}

namespace {

// Surface points with a point at h +- 20% along each of the 4 directions of
// their cross (within 20% of h sideways too).
int lattice_points(const Model& model, const CrossField& cross, const SizeField& size, const PointSet& set) {
  int complete = 0;
  for (const GeneratedPoint& p : set.points) {
    if (p.kind != PointKind::surface) continue;
    const Cross c = cross.cross_at(p.face, p.bary);
    const double h = size.size_at(p.face, p.bary);
    int found = 0;
    for (const Vec3& d : {c.first, c.second, -c.first, -c.second}) {
      const Vec3 side = OpenMesh::cross(model.mesh.calc_face_normal(p.face), d);
      for (const GeneratedPoint& q : set.points) {
        const Vec3 x = q.position - p.position;
        if (std::fabs(OpenMesh::dot(x, d) - h) < 0.2 * h && std::fabs(OpenMesh::dot(x, side)) < 0.2 * h) {
          ++found;
          break;
        }
      }
    }
    complete += found == 4 ? 1 : 0;
  }
  return complete;
}

}  // namespace

TEST_CASE("relaxation: more points at lattice offsets where fronts meet, exclusion kept", "[points]") {
  for (const Case& c : meeting_front_cases()) {
    INFO(c.name);
    const Model model = classified(c.soup);
    const CrossField cross = compute_cross_field(model);
    const SizeField size = uniform_size(model, c.h);
    PointOptions relaxed;
    relaxed.relax_iterations = 4;
    PointReport before_report, after_report;
    const PointSet before = generate_points(model, cross, size, {}, &before_report);
    const PointSet after = generate_points(model, cross, size, relaxed, &after_report);
    CHECK(before_report.relax_moves == 0);
    CHECK(after_report.relax_moves > 0);
    REQUIRE(after.points.size() == before.points.size());
    // Only surface points move; labels and parents stay.
    int changed = 0;
    for (std::size_t i = 0; i < after.points.size(); ++i) {
      const GeneratedPoint &a = before.points[i], &b = after.points[i];
      CHECK(a.label == b.label);
      CHECK(a.parent == b.parent);
      if (a.kind != PointKind::surface) CHECK(a.position == b.position);
      changed += a.position == b.position ? 0 : 1;
    }
    CHECK(changed > 0);
    CHECK(lattice_points(model, cross, size, after) > lattice_points(model, cross, size, before));
    test::check_on_t0(model, after, 1e-12 * bbox_diagonal(model.mesh));
    test::check_curves_and_corners(model, after);
    CHECK(test::check_exclusion(model, cross, size, after, PointOptions().alpha) > 0);
  }
}

TEST_CASE("row alignment: more points at lattice offsets where the field turns, exclusion kept", "[points]") {
  for (const Case& c : meeting_front_cases()) {
    INFO(c.name);
    const Model model = classified(c.soup);
    const CrossField cross = compute_cross_field(model);
    const SizeField size = uniform_size(model, c.h);
    PointOptions aligned;
    aligned.row_alignment = 0.2;
    PointReport off_report, on_report;
    const PointSet off = generate_points(model, cross, size, {}, &off_report);
    const PointSet on = generate_points(model, cross, size, aligned, &on_report);
    CHECK(off_report.aligned_candidates == 0);
    CHECK(on_report.aligned_candidates > 0);
    // T1 of the aligned points has more right-angled triangles (sphere 62.4 ->
    // 63.8%, torus 61.5 -> 64.3%, disk 80.8 -> 88.8%).
    Model t1_off = model, t1_on = model;
    remesh_to_points(t1_off, off);
    remesh_to_points(t1_on, on);
    const double right_off = remesh_test::right_angled_fraction(t1_off.mesh);
    const double right_on = remesh_test::right_angled_fraction(t1_on.mesh);
    CHECK(right_on > right_off);
    test::check_on_t0(model, on, 1e-12 * bbox_diagonal(model.mesh));
    test::check_curves_and_corners(model, on);
    CHECK(test::check_exclusion(model, cross, size, on, PointOptions().alpha) > 0);
  }
}

TEST_CASE("two_boxes: the shared square's curves are sampled once for all three sheets", "[points]") {
  const Model model = classified(shapes::two_boxes(4));
  const CrossField cross = compute_cross_field(model);
  const SizeField size = uniform(model, 0.1);
  const PointSet set = generate_points(model, cross, size);
  // 20 curves of length 1 (12 + 12 edges of two cubes, 4 shared): 10
  // segments each, 12 corners (the 16 cube corners, 4 shared).
  CHECK(model.curves.size() == 20);
  int corners = 0, on_curves = 0;
  for (const GeneratedPoint& p : set.points) corners += p.kind == PointKind::corner, on_curves += p.kind == PointKind::curve;
  CHECK(corners == 12);
  CHECK(on_curves == 20 * 9);
  // The shared square (x = 1) is one surface bounded by the 4 non-manifold curves: its points form a 9 x 9 grid.
  int on_shared = 0;
  for (const GeneratedPoint& p : set.points)
    if (p.kind == PointKind::surface && std::fabs(p.position[0] - 1) < 1e-12) ++on_shared;
  CHECK(on_shared == 81);
}

TEST_CASE("point records: malformed lines are input errors", "[points]") {
  const Model model = classified(shapes::square(4));
  const CrossField cross = compute_cross_field(model);
  const PointSet set = generate_points(model, cross, uniform(model, 0.25));
  std::vector<std::string> records = point_records(set, model);
  records.insert(records.begin(), "size 0 0.25");  // other records are skipped
  CHECK(points_from_records(records, model, "ok").points.size() == set.points.size());
  for (const char* bad :
       {"point", "point vertex 0 1", "point corner 0", "point corner 99 0", "point corner 0 2",
        "point curve 0 1 0 0", "point curve 0 1 1.5 0", "point curve 0 7 0.5 0", "point curve 0 1 x 0",
        "point surface 0 0.5 0.5 0 0", "point surface 99 0.5 0.5 0 0 0", "point surface 0 0.5 0.6 0 0 0",
        "point surface 0 0.5 0.5 0 0 999", "point surface 0 -0.5 1.5 0 0 0"}) {
    INFO(bad);
    std::vector<std::string> lines = records;
    lines.emplace_back(bad);
    CHECK_THROWS_AS(points_from_records(lines, model, "bad"), InputError);
  }
  // A curve point after the surface points.
  std::vector<std::string> late = records;
  late.push_back(records[1]);
  CHECK_THROWS_AS(points_from_records(late, model, "late"), InputError);
  CHECK(without_point_records(records) == std::vector<std::string>{"size 0 0.25"});
  PointOptions wrong;
  wrong.alpha = 0;
  CHECK_THROWS_AS(generate_points(model, cross, uniform(model, 0.25), wrong), InputError);
  PointOptions negative;
  negative.relax_iterations = -1;
  CHECK_THROWS_AS(generate_points(model, cross, uniform(model, 0.25), negative), InputError);
  for (double row_alignment : {-0.1, 0.6}) {
    PointOptions out_of_range;
    out_of_range.row_alignment = row_alignment;
    CHECK_THROWS_AS(generate_points(model, cross, uniform(model, 0.25), out_of_range), InputError);
  }
}

TEST_CASE("cross_at takes barycentric coordinates in circulator order", "[points]") {
  // On a sphere without curves the field varies from vertex to vertex: at
  // each corner of a face, the face's cross is that vertex's direction
  // brought into the face plane (the from-vertices of the halfedges, an
  // order rotated by one, would miss it by up to 0.7 here).
  const Model model = classified(shapes::sphere(1, 6));
  const CrossField cross = compute_cross_field(model);
  double worst = 0;
  for (auto f : model.mesh.faces()) {
    int k = 0;
    const Vec3 n = model.mesh.calc_face_normal(f);
    for (auto v : f.vertices()) {
      Vec3 corner(0, 0, 0);
      corner[k++] = 1;
      const Cross c = cross.cross_at(f, corner);
      Vec3 d = cross.direction(v);
      d = (d - OpenMesh::dot(d, n) * n).normalized();
      worst = std::max(worst, std::min(OpenMesh::cross(c.first, d).norm(), OpenMesh::cross(c.second, d).norm()));
    }
  }
  CHECK(worst < 0.05);
}

TEST_CASE("points do not depend on the scale of the model", "[points]") {
  // At 1e-9 the torus's edges are shorter than any absolute tolerance: a walk
  // test written as a length once refused every walk across an edge there
  // (the stress suite's bunny at 1e-6 lost a third of its points).
  const auto points_at = [](double scale) {
    MeshSoup soup = shapes::torus(2, 0.7, 32, 12);
    for (Vec3& p : soup.points) p *= scale;
    const Model model = classified(soup);
    const CrossField cross = compute_cross_field(model);
    const SizeField size = uniform_size(model, 0.2 * scale);
    PointReport report;
    const PointSet set = generate_points(model, cross, size, {}, &report);
    CHECK(report.rejected_walk == 0);
    return report;
  };
  const PointReport unit = points_at(1);
  for (double scale : {1e-9, 1e6}) {
    INFO("scale " << scale);
    const PointReport scaled = points_at(scale);
    CHECK(scaled.surface_points == unit.surface_points);
    CHECK(scaled.candidates == unit.candidates);
  }
}

TEST_CASE("a tip smaller than the size gets a point on it, and the remesher removes every original", "[points]") {
  // The unit square, 4 x 4 cells, its middle vertex lifted 0.04 (h = 0.1):
  // a cone tip of 4.4 degrees (classify makes corners from 8), 1.1% of the
  // diagonal above its neighbours brought within h. Points about h around it would leave it
  // more than the remesher's distance bar above their triangles.
  MeshSoup soup = shapes::square(4);
  int middle = -1;
  for (std::size_t i = 0; i < soup.points.size(); ++i)
    if ((soup.points[i] - Vec3(0.5, 0.5, 0)).norm() < 1e-12) middle = static_cast<int>(i);
  REQUIRE(middle >= 0);
  soup.points[middle][2] = 0.04;
  const Vec3 tip = soup.points[middle];
  const Model t0 = classified(soup);
  REQUIRE(t0.curves.size() == 4);
  int corners = 0, on_tip = 0, valence = 0;
  for (auto v : t0.mesh.vertices()) {
    corners += t0.is_corner(v) ? 1 : 0;
    if ((t0.mesh.point(v) - tip).norm() < 1e-12 && !t0.is_corner(v)) ++on_tip, valence = t0.mesh.valence(v);
  }
  REQUIRE(corners == 4);
  REQUIRE(on_tip == 1);
  REQUIRE(valence == 6);
  const CrossField cross = compute_cross_field(t0);
  const SizeField size = uniform(t0, 0.1);
  const auto points_on_tip = [&](const PointSet& set) {
    int n = 0;
    for (const GeneratedPoint& p : set.points) n += (p.position - tip).norm() < 1e-9 ? 1 : 0;
    return n;
  };
  const auto remeshed = [&](const PointSet& set) {
    Model model = t0;
    return remesh_to_points(model, set).report;
  };

  PointOptions tips;
  tips.tip_height_rel = 1.2e-3;
  PointReport report;
  const PointSet set = generate_points(t0, cross, size, tips, &report);
  // The tip, and its 6 neighbours: each stands 0.04 h / 0.25 above the plane
  // of its own link, which holds the tip.
  CHECK(report.tip_points == 1 + valence);
  CHECK(points_on_tip(set) == 1);
  test::check_on_t0(t0, set, 1e-12);
  test::check_curves_and_corners(t0, set);
  CHECK(test::check_exclusion(t0, cross, size, set, PointOptions().alpha) > 0);
  const RemeshReport with_tip = remeshed(set);
  // The curve points at 0.5 snap to the middles of the sides.
  CHECK(with_tip.points_snapped == 4 + 1 + valence);
  CHECK(with_tip.originals == 25 - 4 - 4 - 1 - valence);  // all but the corners and the snapped ones
  CHECK(with_tip.originals_removed == with_tip.originals);

  // Without tips (the default) no point lands on it and the remesher has to
  // keep originals.
  const PointSet plain = generate_points(t0, cross, size, {}, &report);
  CHECK(report.tip_points == 0);
  CHECK(points_on_tip(plain) == 0);
  const RemeshReport without = remeshed(plain);
  CHECK(without.points_snapped == 4);
  CHECK(without.originals == 25 - 4 - 4);
  CHECK(without.originals_kept_surface > 0);
  CHECK(without.originals_removed + without.originals_kept_surface == without.originals);
}
