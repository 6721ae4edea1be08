// The remesher on every dev model with the real points (classify, field,
// generate_points at the default size, 1% of the diagonal): T1 keeps every
// property of check_t1, at least 99% of T0's vertices go (reported, open work:
// [!mayfail]); the Hausdorff bar, which holds on every model, is asserted.
// Prints one line a model (removed fraction, CPU seconds and us per output
// vertex, both sides of the Hausdorff distance, folds, right-angled share).
#include <catch2/catch.hpp>

#include <cstdio>
#include <ctime>
#include <string>

#include "core/error.hpp"
#include "field/cross_field.hpp"
#include "field/size_field.hpp"
#include "io/model_io.hpp"
#include "pipeline/pipeline.hpp"
#include "remesh_checks.hpp"
#include "test_support.hpp"

using namespace lq;
using namespace lq::remesh_test;
using lq::testing::dev_models;

namespace {

// A model's figures that the strict test case below holds every model to.
struct DevRecord {
  std::string name;
  double hausdorff_rel = 0;  // both sides, over T0's diagonal
};

// Remeshes every readable dev model once and prints its line; with
// `check_all`, checks all of check_t1 on it.
std::vector<DevRecord> remesh_dev_models(const std::vector<std::string>& models, bool check_all) {
  std::vector<DevRecord> records;
  std::printf("%-32s %8s %8s %8s %9s %7s %6s %10s %9s %9s %6s %8s\n", "model", "T0 v", "points", "T1 v", "removed",
              "passes", "s", "us/vertex", "H 1->0 %", "H 0->1 %", "folds", "right %");
  for (const std::string& path : models) {
    const std::string name = lq::testing::file_name(path);
    Model t0;
    try {
      t0 = read_model<TriMesh>(path);
    } catch (const InputError& e) {
      WARN(name << " skipped, unreadable: " << e.what());
      continue;
    }
    classify_stage(t0, {});
    compact(t0);
    const CrossField cross = compute_cross_field(t0);
    const SizeField size = compute_size_field(t0, SizeOptions{});
    const PointSet points = generate_points(t0, cross, size);
    Model t1 = t0;
    // CPU time of this thread: the machine is shared, wall time says little.
    const auto cpu_seconds = [] {
      timespec t;
      clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
      return t.tv_sec + 1e-9 * t.tv_nsec;
    };
    const double start = cpu_seconds();
    const RemeshResult result = remesh_to_points(t1, points);
    const double seconds = cpu_seconds() - start;
    const RemeshReport& r = result.report;
    // Both sides of the Hausdorff distance, in % of the diagonal (the bar is 0.2).
    const HausdorffDistance h = hausdorff_distance(t1.mesh, t0.mesh);
    const double to_percent = 100 / bbox_diagonal(t0.mesh);
    std::printf("%-32s %8d %8d %8d %8.2f%% %7d %6.2f %10.1f %9.3f %9.3f %6d %7.1f%%\n", name.c_str(),
                t0.num_model_vertices, r.points, t1.num_model_vertices, 100 * r.removed_fraction(), r.passes,
                seconds, 1e6 * seconds / std::max(1, t1.num_model_vertices), h.a_to_b * to_percent,
                h.b_to_a * to_percent, folded_triangles(t0.mesh, t1.mesh), 100 * right_angled_fraction(t1.mesh));
    std::fflush(stdout);
    records.push_back({name, h.value() / bbox_diagonal(t0.mesh)});
    if (check_all) {
      INFO(name);
      check_t1(t0, t1, points, result, {false, 0.99, 0.8});
    }
  }
  return records;
}

// Filled by the first test case that remeshes the dev models (one run for both).
std::vector<DevRecord>& dev_records() {
  static std::vector<DevRecord> records;
  return records;
}

}  // namespace

// [!mayfail] while the open points of docs/algorithms/remesh.md stand: the
// failures are reported, the run is not failed.
TEST_CASE("the remesher on the dev models with the generated points", "[remesh][dev][!mayfail]") {
  const std::vector<std::string> models = dev_models();
  if (models.empty()) {
    WARN("skipped: no dev models at " LQ_DEV_MODELS);
    return;
  }
  dev_records() = remesh_dev_models(models, true);
}

// The bars that hold on every dev model, asserted: the Hausdorff distance
// T1 <-> T0 below 0.2% of the diagonal.
TEST_CASE("the remesher keeps every dev model within the Hausdorff bar", "[remesh][dev]") {
  const std::vector<std::string> models = dev_models();
  if (models.empty()) {
    WARN("skipped: no dev models at " LQ_DEV_MODELS);
    return;
  }
  if (dev_records().empty()) dev_records() = remesh_dev_models(models, false);
  CHECK(dev_records().size() == models.size());
  for (const DevRecord& record : dev_records()) {
    INFO(record.name);
    CHECK(record.hausdorff_rel < 0.002);
  }
}
