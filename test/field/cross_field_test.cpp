#include <catch2/catch.hpp>

#include <cmath>
#include <map>

#include "core/build.hpp"
#include "core/error.hpp"
#include "core/shapes.hpp"
#include "field/field_records.hpp"
#include "field_test_shapes.hpp"

using namespace lq;
using lq::test::build;
using lq::test::mark_surface_boundaries;

namespace {

int count_vertex_singularities(const CrossField& field) {
  int n = 0;
  for (const Singularity& s : field.singularities()) n += s.vertex.is_valid() ? 1 : 0;
  return n;
}

// How far the cross is from having a branch along unit vector t: 0 when aligned.
double misalignment(const Cross& c, const Vec3& t) {
  return std::min(OpenMesh::cross(c.first, t).norm(), OpenMesh::cross(c.second, t).norm());
}

// Barycentric sample points of a face: corners, edge middles, centre, and others.
std::vector<Vec3> samples() {
  return {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(0.5, 0.5, 0), Vec3(0, 0.5, 0.5),
          Vec3(0.5, 0, 0.5), Vec3(1, 1, 1) / 3, Vec3(0.7, 0.2, 0.1), Vec3(0.1, 0.15, 0.75)};
}

// Every cross_at sample is two orthogonal unit tangents of the face.
void check_crosses_are_orthonormal_tangents(const Model& model, const CrossField& field) {
  for (auto f : model.mesh.faces()) {
    const Vec3 n = field.face_crosses(f).n;
    for (const Vec3& b : samples()) {
      const Cross c = field.cross_at(f, b);
      REQUIRE(std::isfinite(c.first.norm()));
      CHECK(c.first.norm() == Approx(1).margin(1e-12));
      CHECK(c.second.norm() == Approx(1).margin(1e-12));
      CHECK(std::fabs(OpenMesh::dot(c.first, c.second)) < 1e-12);
      CHECK(std::fabs(OpenMesh::dot(c.first, n)) < 1e-12);
    }
  }
}

}  // namespace

TEST_CASE("flat square with its boundary: the axes everywhere", "[field]") {
  const Model model = build(shapes::square(7));
  const CrossField field = compute_cross_field(model);
  CHECK(field.singularities().empty());
  double worst = 0;
  for (auto f : model.mesh.faces())
    for (const Vec3& b : samples()) worst = std::max(worst, misalignment(field.cross_at(f, b), Vec3(1, 0, 0)));
  for (auto v : model.mesh.vertices()) {
    const Vec3 d = field.direction(v);
    worst = std::max(worst, std::min(std::fabs(d[0]), std::fabs(d[1])));
    CHECK(d.norm() == Approx(1).margin(1e-12));
  }
  CHECK(worst < 1e-6);
  check_crosses_are_orthonormal_tangents(model, field);
}

TEST_CASE("cube with its 12 curves: no singularity, axes on every face", "[field]") {
  Model model = build(shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1), 5));
  mark_surface_boundaries(model);
  REQUIRE(model.curves.size() == 12);
  const CrossField field = compute_cross_field(model);
  // Not even the faces at the 8 corners: every corner angle is a right angle,
  // so each face's corner crosses agree with the face's own curves.
  CHECK(field.singularities().empty());
  CHECK(field.index4_sum() == 0);
  double worst = 0;
  for (auto f : model.mesh.faces())
    for (const Vec3& b : samples()) {
      const Cross c = field.cross_at(f, b);
      worst = std::max(worst, std::min({misalignment(c, Vec3(1, 0, 0)), misalignment(c, Vec3(0, 1, 0)),
                                        misalignment(c, Vec3(0, 0, 1))}));
    }
  CHECK(worst < 1e-6);
  check_crosses_are_orthonormal_tangents(model, field);
}

TEST_CASE("sphere: 8 singularities of +1/4 (Poincare-Hopf: 2)", "[field]") {
  for (int n : {8, 13}) {
    const Model model = build(shapes::sphere(1, n));
    const CrossField field = compute_cross_field(model);
    CHECK(field.index4_sum() == 8);
    CHECK(field.singularities().size() == 8);
    for (const Singularity& s : field.singularities()) CHECK(s.index4 == 1);
    check_crosses_are_orthonormal_tangents(model, field);
    for (auto v : model.mesh.vertices()) {
      const Vec3 d = field.direction(v);
      CHECK(d.norm() == Approx(1).margin(1e-12));
      CHECK(std::fabs(OpenMesh::dot(d, model.mesh.point(v).normalized())) < 0.05);  // tangent
    }
  }
}

TEST_CASE("disk with its boundary circle: 4 singularities of +1/4", "[field]") {
  const Model model = build(shapes::disk(12));
  const CrossField field = compute_cross_field(model);
  REQUIRE(field.singularities().size() == 4);
  for (const Singularity& s : field.singularities()) CHECK(s.index4 == 1);
  // Boundary vertices keep the tangent of the circle.
  for (auto v : model.mesh.vertices())
    if (model.mesh.is_boundary(v)) {
      const Vec3 p = model.mesh.point(v);
      const Vec3 radial = Vec3(p[0], p[1], 0).normalized();
      const Vec3 d = field.direction(v);
      CHECK(std::fabs(OpenMesh::dot(d, radial)) < 0.1);
    }
  check_crosses_are_orthonormal_tangents(model, field);
}

TEST_CASE("torus: the indices sum to 0", "[field]") {
  // A fat torus: the smoothest field has pairs of opposite singularities.
  const CrossField fat = compute_cross_field(build(shapes::torus(2, 0.7, 40, 16)));
  CHECK(fat.index4_sum() == 0);
  CHECK(fat.singularities().size() > 0);
  // A thin one: the field follows the parallels, without any singularity.
  const CrossField thin = compute_cross_field(build(shapes::torus(3, 0.5, 60, 12)));
  CHECK(thin.singularities().empty());
}

TEST_CASE("two glued boxes: non-manifold sheets, no singularity", "[field]") {
  Model model = build(shapes::two_boxes(3));
  mark_surface_boundaries(model);
  const CrossField field = compute_cross_field(model);
  CHECK(field.singularities().empty());
  CHECK(count_vertex_singularities(field) == 0);
  check_crosses_are_orthonormal_tangents(model, field);
}

TEST_CASE("cross-field records: written and read back, the same field", "[field]") {
  const Model model = build(shapes::sphere(1, 6));
  const CrossField field = compute_cross_field(model);
  const std::vector<std::string> records = cross_field_records(field, model);
  CHECK(records.size() == model.mesh.n_vertices() + field.singularities().size());
  const CrossField back = cross_field_from_records(records, model, "test");
  REQUIRE(back.singularities().size() == field.singularities().size());
  for (std::size_t i = 0; i < field.singularities().size(); ++i) {
    CHECK(back.singularities()[i].face == field.singularities()[i].face);
    CHECK(back.singularities()[i].index4 == field.singularities()[i].index4);
  }
  double worst = 0;
  for (auto f : model.mesh.faces())
    for (int k = 0; k < 3; ++k)
      worst = std::max(worst, std::abs(back.face_crosses(f).u[k] - field.face_crosses(f).u[k]));
  CHECK(worst < 1e-12);
  CHECK(without_field_records(records).empty());

  std::vector<std::string> bad = records;
  bad.pop_back();
  bad.erase(bad.begin());  // vertex 0 has no cross
  CHECK_THROWS_AS(cross_field_from_records(bad, model, "test"), InputError);
  CHECK_THROWS_AS(cross_field_from_records({"cross 0 1 0"}, model, "test"), InputError);
  CHECK_THROWS_AS(cross_field_from_records({"cross 0 2 0 0"}, model, "test"), InputError);
}

TEST_CASE("cross-field of a model without faces is invalid input", "[field]") {
  Model empty;
  CHECK_THROWS_AS(compute_cross_field(empty), InputError);
}
