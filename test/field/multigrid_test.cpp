#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "core/shapes.hpp"
#include "field/cross_field.hpp"
#include "field/multigrid.hpp"
#include "field_test_shapes.hpp"

using namespace lq;
using lq::test::build;
using lq::test::mark_surface_boundaries;
namespace mg = lq::field_multigrid;

namespace {

// A connection Laplacian on an n x n grid graph: each edge couples its ends
// by weight w and a random unit transport of a small angle (a curved
// surface's), and the first row of vertices is tied to a Dirichlet value (a
// larger diagonal), as the cross-field's system.
mg::Matrix grid_connection_laplacian(int n, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> angle(-0.3, 0.3), weight(0.5, 2.0);
  std::vector<Eigen::Triplet<mg::Complex>> entries;
  std::vector<double> diagonal(n * n, 0.0);
  auto couple = [&](int i, int j) {
    const double w = weight(random);
    const mg::Complex r = std::polar(1.0, angle(random));
    entries.emplace_back(i, j, -w * std::conj(r));
    entries.emplace_back(j, i, -w * r);
    diagonal[i] += w, diagonal[j] += w;
  };
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      if (x + 1 < n) couple(y * n + x, y * n + x + 1);
      if (y + 1 < n) couple(y * n + x, (y + 1) * n + x);
    }
  for (int x = 0; x < n; ++x) diagonal[x] += 1.0;
  for (int i = 0; i < n * n; ++i) entries.emplace_back(i, i, diagonal[i]);
  mg::Matrix a(n * n, n * n);
  a.setFromTriplets(entries.begin(), entries.end());
  return a;
}

mg::Vector random_vector(int n, unsigned seed) {
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> uniform(-1, 1);
  mg::Vector v(n);
  for (int i = 0; i < n; ++i) v[i] = mg::Complex(uniform(random), uniform(random));
  return v;
}

// Largest angle between the crosses of two fields at any vertex, in radians.
double largest_angle(const Model& model, const CrossField& a, const CrossField& b) {
  double worst = 0;
  for (auto v : model.mesh.vertices()) {
    const Vec3 da = a.direction(v), db = b.direction(v);
    const double angle = std::atan2(OpenMesh::cross(da, db).norm(), std::fabs(OpenMesh::dot(da, db)));
    worst = std::max(worst, std::min(angle, M_PI / 2 - angle));
  }
  return worst;
}

}  // namespace

TEST_CASE("multigrid: CG reaches the tolerance on a connection Laplacian", "[field][multigrid]") {
  const mg::Matrix a = grid_connection_laplacian(60, 7);
  const mg::Hierarchy hierarchy(a);
  REQUIRE(hierarchy.valid());
  CHECK(hierarchy.levels() >= 3);  // 3600 unknowns, coarsest at most 400
  const mg::Vector b = random_vector(3600, 3);
  mg::Vector x = mg::Vector::Zero(3600);
  const mg::SolveResult result = mg::conjugate_gradients(hierarchy, b, x, 1e-10, 100);
  CHECK(result.converged);
  CHECK(result.iterations > 1);
  CHECK(result.iterations < 40);
  CHECK((b - a * x).norm() <= 1.1e-10 * b.norm());  // the true residual, not the recurrence's

  // Too few iterations: not converged, and the last iterate is kept.
  mg::Vector y = mg::Vector::Zero(3600);
  const mg::SolveResult short_run = mg::conjugate_gradients(hierarchy, b, y, 1e-10, 2);
  CHECK_FALSE(short_run.converged);
  CHECK(short_run.iterations == 2);
  CHECK(short_run.relative_residual > 1e-10);
  CHECK(short_run.relative_residual < 1);
}

TEST_CASE("multigrid: the coarsening goes on where the coarse stencils widen", "[field][multigrid]") {
  // On this grid the third level's entries are too weak for the strength
  // threshold (1895 unknowns would keep 1155 aggregates): weaker connections
  // join there, so a stalled-size bound below 1895 still gives a hierarchy.
  mg::HierarchyOptions options;
  options.stalled_size = 1000;
  const mg::Matrix a = grid_connection_laplacian(300, 7);
  const mg::Hierarchy hierarchy(a, options);
  REQUIRE(hierarchy.valid());
  CHECK(hierarchy.levels() >= 4);
  const mg::Vector b = random_vector(90000, 3);
  mg::Vector x = mg::Vector::Zero(90000);
  const mg::SolveResult result = mg::conjugate_gradients(hierarchy, b, x, 1e-8, 100);
  CHECK(result.converged);
  CHECK(result.iterations < 20);
  CHECK((b - a * x).norm() <= 1.1e-8 * b.norm());
}

TEST_CASE("multigrid: the V-cycle is a Hermitian preconditioner", "[field][multigrid]") {
  // CG needs <M r, s> = <r, M s>: forward Gauss-Seidel before, backward after.
  const mg::Hierarchy hierarchy(grid_connection_laplacian(40, 11));
  REQUIRE(hierarchy.valid());
  const mg::Vector r = random_vector(1600, 1), s = random_vector(1600, 2);
  mg::Vector mr, ms;
  hierarchy.precondition(r, mr);
  hierarchy.precondition(s, ms);
  const mg::Complex left = mr.dot(s), right = r.dot(ms);
  CHECK(std::abs(left - right) < 1e-10 * std::abs(left));
  CHECK(r.dot(mr).real() > 0);
}

TEST_CASE("multigrid: a matrix that is not positive definite gives no hierarchy", "[field][multigrid]") {
  mg::Matrix a = grid_connection_laplacian(10, 5);
  a.coeffRef(17, 17) = -1.0;
  CHECK_FALSE(mg::Hierarchy(a).valid());
}

TEST_CASE("cross-field: the multigrid solve agrees with the direct one", "[field][multigrid]") {
  const Model box = [] {
    Model model = build(shapes::box(Vec3(0, 0, 0), Vec3(1, 2, 3), 14));
    mark_surface_boundaries(model);
    return model;
  }();
  const Model disk = build(shapes::disk(40));
  // Without curves: the eigenvector by inverse iterations with CG solves, the
  // same random start as the direct route's.
  const Model sphere = build(shapes::sphere(1, 13));
  const Model torus = build(shapes::torus(2, 0.7, 40, 16));
  for (const Model* model : {&disk, &box, &sphere, &torus}) {
    CrossFieldOptions direct_options;
    direct_options.solver = CrossFieldSolver::direct;
    const CrossField direct = compute_cross_field(*model, direct_options);
    CrossFieldOptions multigrid_options;
    multigrid_options.multigrid_min_unknowns = 0;
    const CrossField iterative = compute_cross_field(*model, multigrid_options);
    CHECK(iterative.solve().solver == CrossFieldSolver::multigrid);
    CHECK_FALSE(iterative.solve().fell_back);
    CHECK(iterative.solve().iterations > 1);
    CHECK(iterative.solve().iterations <= (CrossFieldOptions().power_iterations + 1) * CrossFieldOptions().max_iterations);
    CHECK(direct.solve().solver == CrossFieldSolver::direct);
    // A relative residual of 1e-6 moves the crosses by far less than a degree.
    CHECK(largest_angle(*model, direct, iterative) < 1e-4);
    REQUIRE(iterative.singularities().size() == direct.singularities().size());
    for (std::size_t i = 0; i < direct.singularities().size(); ++i) {
      CHECK(iterative.singularities()[i].face == direct.singularities()[i].face);
      CHECK(iterative.singularities()[i].index4 == direct.singularities()[i].index4);
    }
  }
}

TEST_CASE("cross-field: the direct solve takes over when CG does not converge", "[field][multigrid]") {
  const Model model = build(shapes::disk(40));
  CrossFieldOptions starved;
  starved.multigrid_min_unknowns = 0;
  starved.max_iterations = 1;
  starved.tolerance = 1e-14;
  const CrossField fallback = compute_cross_field(model, starved);
  CHECK(fallback.solve().solver == CrossFieldSolver::direct);
  CHECK(fallback.solve().fell_back);
  CHECK(fallback.solve().iterations == 1);
  CrossFieldOptions direct_options;
  direct_options.solver = CrossFieldSolver::direct;
  const CrossField direct = compute_cross_field(model, direct_options);
  CHECK(largest_angle(model, direct, fallback) == 0);  // the same solve
  CHECK(fallback.singularities().size() == 4);

  // Below the size threshold a model without curves keeps the direct solver too.
  const CrossField sphere = compute_cross_field(build(shapes::sphere(1, 13)));
  CHECK(sphere.solve().solver == CrossFieldSolver::direct);
  CHECK_FALSE(sphere.solve().fell_back);
  CHECK(sphere.solve().iterations == 0);

  // A small system takes it by default.
  const CrossField small = compute_cross_field(model);
  CHECK(small.solve().solver == CrossFieldSolver::direct);
  CHECK_FALSE(small.solve().fell_back);
  CHECK(largest_angle(model, direct, small) == 0);
}
