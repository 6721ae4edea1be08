// Points on every dev model (size 1% of the diagonal, as quadmesh): on T0,
// inside their surface, even curves, corners as points, the exclusion
// property; the records read back to the same points.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <string>

#include "io/model_io.hpp"
#include "pipeline/pipeline.hpp"
#include "points_checks.hpp"
#include "test_support.hpp"

using namespace lq;
using lq::testing::dev_models;

TEST_CASE("points on the dev models", "[points][dev]") {
  const std::vector<std::string> models = dev_models();
  if (models.empty()) {
    WARN("skipped: no dev models at " LQ_DEV_MODELS);
    return;
  }
  long long points = 0, candidates = 0, walk_triangles = 0;
  double seconds = 0;
  for (const std::string& path : models) {
    INFO(path);
    Model model = read_model<TriMesh>(path);
    if (!model.classified) classify_stage(model, ClassifyOptions());
    compact(model);
    const CrossField cross = compute_cross_field(model);
    SizeOptions size_options;
    size_options.size_rel = 0.01;
    const SizeField size = compute_size_field(model, size_options);
    PointReport report;
    const auto start = std::chrono::steady_clock::now();
    const PointSet set = generate_points(model, cross, size, {}, &report);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    points += static_cast<long long>(set.points.size());
    candidates += report.candidates, walk_triangles += report.walk_triangles;

    CHECK(report.surface_points > 0);
    CHECK(report.rejected_walk <= report.candidates / 1000);  // degenerate triangles only
    test::check_on_t0(model, set, 1e-9 * bbox_diagonal(model.mesh));
    test::check_curves_and_corners(model, set);
    test::check_exclusion(model, cross, size, set, PointOptions().alpha);
    const PointSet back = points_from_records(point_records(set, model), model, path);
    REQUIRE(back.points.size() == set.points.size());
    int moved = 0;
    for (std::size_t i = 0; i < set.points.size(); ++i) moved += back.points[i].position == set.points[i].position ? 0 : 1;
    CHECK(moved == 0);
    // The relaxed points (PointOptions::relax_iterations): on T0, exclusion kept.
    PointOptions relaxed;
    relaxed.relax_iterations = 4;
    const PointSet relaxed_set = generate_points(model, cross, size, relaxed);
    CHECK(relaxed_set.points.size() == set.points.size());
    test::check_on_t0(model, relaxed_set, 1e-9 * bbox_diagonal(model.mesh));
    test::check_exclusion(model, cross, size, relaxed_set, PointOptions().alpha);
    // The aligned points (PointOptions::row_alignment): on T0, inside their
    // surfaces, exclusion kept.
    PointOptions aligned;
    aligned.row_alignment = 0.2;
    PointReport aligned_report;
    const PointSet aligned_set = generate_points(model, cross, size, aligned, &aligned_report);
    CHECK(aligned_report.aligned_candidates > 0);
    test::check_on_t0(model, aligned_set, 1e-9 * bbox_diagonal(model.mesh));
    test::check_curves_and_corners(model, aligned_set);
    test::check_exclusion(model, cross, size, aligned_set, PointOptions().alpha);
  }
  WARN(models.size() << " dev models: " << points << " points in " << seconds << " s (" << points / seconds
                     << " points/s wall clock), " << double(walk_triangles) / candidates << " triangles per walk");
}
