// quad-field on every dev model: the records it writes give a finite unit
// field aligned with every curve, and a positive size field within its clamps.
// The field module does not link the classify stage, so the tool does the
// classification and these checks read its output back. Then the multigrid
// solve, forced on every model, against the direct one.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include "classify/classify.hpp"
#include "core/build.hpp"
#include "field/field_records.hpp"
#include "io/model_io.hpp"
#include "test_support.hpp"

using namespace lq;
using lq::testing::dev_models;

namespace {

std::string quote(const std::string& s) { return "'" + s + "'"; }

// How far the cross is from having a branch along unit vector t.
double misalignment(const Cross& c, const Vec3& t) {
  return std::min(OpenMesh::cross(c.first, t).norm(), OpenMesh::cross(c.second, t).norm());
}

bool is_feature(const Model& model, EdgeHandle e) { return model.is_curve(e) || model.mesh.is_boundary(e); }

}  // namespace

TEST_CASE("quad-field on the dev models", "[field][dev]") {
  const std::string tool = std::string(LQ_BIN_DIR) + "/quad-field";
  const std::vector<std::string> models = dev_models();
  if (models.empty() || access(tool.c_str(), X_OK) != 0) {
    WARN("skipped: no dev models at " LQ_DEV_MODELS " or no " << tool);
    return;
  }
  char pattern[] = "/tmp/lq_field_XXXXXX";
  REQUIRE(mkdtemp(pattern) != nullptr);
  const std::string dir = pattern;
  for (const std::string& path : models) {
    INFO(path);
    const std::string out = dir + "/out.obj", stats = dir + "/stats.json";
    const std::string command = quote(tool) + " " + quote(path) + " -o " + quote(out) + " --stats " + quote(stats) + " -q";
    REQUIRE(std::system(command.c_str()) == 0);
    const Model model = read_model<TriMesh>(out);
    REQUIRE(model.classified);
    const CrossField field = cross_field_from_records(model.stage_records, model, out);
    const SizeField sizes = size_field_from_records(model.stage_records, model, out);

    for (auto v : model.mesh.vertices()) {
      const Vec3 d = field.direction(v);
      REQUIRE(std::isfinite(d.norm()));
      CHECK(std::fabs(d.norm() - 1) < 1e-9);
      CHECK(sizes.at(v) > 0);
      CHECK(std::isfinite(sizes.at(v)));
    }
    // Along every curve edge of a face with one feature edge, one branch of
    // the cross follows the edge (a face with two feature edges at a vertex
    // takes the mean of both there, which is exact only at right angles).
    double worst = 0;
    for (auto f : model.mesh.faces()) {
      int features = 0;
      HalfedgeHandle curve_edge;
      for (auto h : f.halfedges())
        if (is_feature(model, h.edge())) ++features, curve_edge = h;
      if (features != 1) continue;
      const Vec3 t = (model.mesh.point(model.mesh.to_vertex_handle(curve_edge)) -
                      model.mesh.point(model.mesh.from_vertex_handle(curve_edge)))
                         .normalized();
      // Barycentric coordinates of the edge's ends and middle.
      Vec3 at_from(0, 0, 0), at_to(0, 0, 0);
      int k = 0;  // circulator order, as cross_at takes them
      for (auto v : f.vertices()) {
        if (v == model.mesh.from_vertex_handle(curve_edge)) at_from[k] = 1;
        if (v == model.mesh.to_vertex_handle(curve_edge)) at_to[k] = 1;
        ++k;
      }
      for (const Vec3& b : {at_from, at_to, 0.5 * (at_from + at_to)})
        worst = std::max(worst, misalignment(field.cross_at(f, b), t));
    }
    CHECK(worst < 1e-6);
    std::ifstream json(stats);
    std::stringstream text;
    text << json.rdbuf();
    CHECK(text.str().find("\"singularities\": " + std::to_string(field.singularities().size())) != std::string::npos);

    // Clamps that cut both ends of the field: every size within them.
    const double high = 0.5 * sizes.max(), low = std::min(2 * sizes.min(), high);
    char clamps[128];
    std::snprintf(clamps, sizeof clamps, " --size-min %.17g --size-max %.17g", low, high);
    REQUIRE(std::system((command + clamps).c_str()) == 0);
    const Model again = read_model<TriMesh>(out);
    const SizeField bounded = size_field_from_records(again.stage_records, again, out);
    CHECK(bounded.min() >= low);
    CHECK(bounded.max() <= high);
  }
  std::remove((dir + "/out.obj").c_str());
  std::remove((dir + "/out.lq").c_str());
  std::remove((dir + "/stats.json").c_str());
  rmdir(dir.c_str());
}

TEST_CASE("the multigrid solve on the dev models: the direct solve's singularities", "[field][dev][multigrid]") {
  const std::vector<std::string> models = dev_models();
  if (models.empty()) {
    WARN("skipped: no dev models at " LQ_DEV_MODELS);
    return;
  }
  CrossFieldOptions direct_options, multigrid_options;
  direct_options.solver = CrossFieldSolver::direct;
  multigrid_options.multigrid_min_unknowns = 0;
  std::size_t by_multigrid = 0;
  for (const std::string& path : models) {
    INFO(path);
    Model model = read_model<TriMesh>(path);
    if (!model.classified) classify(model);
    compact(model);
    const CrossField direct = compute_cross_field(model, direct_options);
    const CrossField iterative = compute_cross_field(model, multigrid_options);
    CHECK_FALSE(iterative.solve().fell_back);
    if (iterative.solve().solver == CrossFieldSolver::multigrid) ++by_multigrid;
    CHECK(iterative.singularities().size() == direct.singularities().size());
    CHECK(iterative.index4_sum() == direct.index4_sum());
    // Within 0.01 rad of the direct field, except at the corners of singular
    // faces, where z nearly vanishes and its angle moves with any residual.
    std::vector<char> near_singularity(model.mesh.n_vertices(), 0);
    for (const Singularity& s : iterative.singularities())
      if (s.face.is_valid())
        for (auto v : model.mesh.fv_range(s.face)) near_singularity[v.idx()] = 1;
    double worst = 0;
    for (auto v : model.mesh.vertices()) {
      const Vec3 a = direct.direction(v), b = iterative.direction(v);
      CHECK(std::fabs(b.norm() - 1) < 1e-9);
      if (near_singularity[v.idx()]) continue;
      const double angle = std::atan2(OpenMesh::cross(a, b).norm(), std::fabs(OpenMesh::dot(a, b)));
      worst = std::max(worst, std::min(angle, M_PI / 2 - angle));
    }
    CHECK(worst < 1e-2);
  }
  // Curve-free components take it too: only a model without unknowns (thingi
  // 138207) keeps the direct solve.
  CHECK(by_multigrid + 1 == models.size());
}
