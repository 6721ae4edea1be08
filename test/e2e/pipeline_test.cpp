// End-to-end: the whole pipeline on our models and the dev models, checked
// against the project's quality bars (DESIGN.md), and the tools as users run them.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <sys/stat.h>

#include "core/shapes.hpp"
#include "pipeline/pipeline.hpp"
#include "e2e_checks.hpp"
#include "test_support.hpp"

using namespace lq;
using namespace lq::testing;
using namespace lq::e2e;

TEST_CASE("bundled models mesh to valid all-quad meshes", "[e2e]") {
  for (const std::string& path : models_in(LQ_SOURCE_DIR "/models"))
    for (Method method : {Method::frontal, Method::direct}) check_bars(mesh_file(path, 0.01, method), path);
}

TEST_CASE("bundled models at a coarse size", "[e2e]") {
  // At 2% of the diagonal, sizes near the bracket's hole radii: pairing the
  // remeshed bracket leaves a quad that only a diagonal collapse untangles.
  for (const std::string& path : models_in(LQ_SOURCE_DIR "/models")) check_bars(mesh_file(path, 0.02), path);
}

namespace {

// Every dev model (defective ones included: they must mesh, not be refused),
// held to every bar.
void check_dev_models(Method method) {
  const auto files = dev_models();
  if (files.empty()) {
    WARN("dev models absent: skipped");
    return;
  }
  for (const std::string& path : files) check_bars(mesh_file(path, 0.01, method), path);
}

}  // namespace

TEST_CASE("dev models mesh to valid all-quad meshes: frontal method", "[e2e][dev]") {
  check_dev_models(Method::frontal);
}

TEST_CASE("dev models mesh to valid all-quad meshes: direct method", "[e2e][dev]") {
  check_dev_models(Method::direct);
}

namespace {

// The same vertices and faces, in the same order.
void check_same_mesh(const QuadModel& one, const QuadModel& piped) {
  REQUIRE(one.mesh.n_vertices() == piped.mesh.n_vertices());
  REQUIRE(one.mesh.n_faces() == piped.mesh.n_faces());
  for (auto v : one.mesh.vertices()) CHECK(one.mesh.point(v) == piped.mesh.point(VertexHandle(v.idx())));
  std::vector<int> a, b;
  for (auto f : one.mesh.faces())
    for (auto v : f.vertices()) a.push_back(one.model_vertex(v));
  for (auto f : piped.mesh.faces())
    for (auto v : f.vertices()) b.push_back(piped.model_vertex(v));
  CHECK(a == b);
}

}  // namespace

TEST_CASE("piped stages give the mesh of quadmesh", "[e2e][pipe]") {
  const std::string dir = temp_dir();
  const std::string bin = LQ_BIN_DIR;
  const std::string model = LQ_SOURCE_DIR "/models/two_blocks.msh";
  // quad-smooth projects onto the classified T0, as quadmesh does.
  REQUIRE(shell(bin + "/quad-classify " + model + " -q -o " + dir + "/t0.obj") == 0);
  SECTION("frontal") {
    REQUIRE(shell(bin + "/quadmesh " + model + " -o " + dir + "/one.obj -q") == 0);
    REQUIRE(shell(bin + "/quad-field " + dir + "/t0.obj -q | " + bin + "/quad-points -q | " + bin +
                  "/quad-remesh -q | " + bin + "/quad-pair -q | " + bin + "/quad-smooth -q --ref " + dir +
                  "/t0.obj > " + dir + "/piped.obj") == 0);
    // The single-process output has its records beside it (one.lq); the pipe's are inline.
    check_same_mesh(read_model<PolyMesh>(dir + "/one.obj"), read_model<PolyMesh>(dir + "/piped.obj"));
  }
  SECTION("direct") {
    REQUIRE(shell(bin + "/quadmesh " + model + " --method direct -o " + dir + "/one.obj -q") == 0);
    REQUIRE(shell(bin + "/quad-pair " + dir + "/t0.obj --size-rel 0.01 -q | " + bin + "/quad-smooth -q --ref " +
                  dir + "/t0.obj > " + dir + "/piped.obj") == 0);
    check_same_mesh(read_model<PolyMesh>(dir + "/one.obj"), read_model<PolyMesh>(dir + "/piped.obj"));
  }
}

namespace {
// A number of the stats JSON, by key ("sj_mean": 0.98).
double stats_number(const std::string& json, const std::string& key) {
  const std::size_t at = json.find("\"" + key + "\": ");
  REQUIRE(at != std::string::npos);
  return std::stod(json.substr(at + key.size() + 4));
}
}  // namespace

TEST_CASE("quadmesh --optimize levels", "[e2e][optimize]") {
  const std::string dir = temp_dir();
  const std::string bin = LQ_BIN_DIR;
  const std::string model = LQ_SOURCE_DIR "/models/bracket.msh";
  std::map<int, std::string> stats;
  for (int level : {0, 1, 2}) {
    const std::string json = dir + "/" + std::to_string(level) + ".json";
    REQUIRE(shell(bin + "/quadmesh " + model + " -q --optimize " + std::to_string(level) + " -o " + dir +
                  "/out.obj --stats " + json + " 2> " + dir + "/err.txt") == 0);
    stats[level] = slurp(json);
    CHECK(slurp(dir + "/err.txt").empty());  // -q: no progress line, no warning
  }
  // Level 0 leaves pairing's quads as they are: on T1's points, some fold.
  CHECK(stats_number(stats[0], "inverted") > 0);
  for (int level : {1, 2}) {
    INFO("level " << level);
    CHECK(stats_number(stats[level], "inverted") == 0);
    CHECK(stats_number(stats[level], "sj_min") > 0.2);
    CHECK(stats_number(stats[level], "sj_mean") > stats_number(stats[0], "sj_mean"));
  }
  // Each further pass of the thorough level is kept only when it keeps the minimum.
  CHECK(stats_number(stats[2], "sj_min") >= stats_number(stats[1], "sj_min"));
  CHECK(stats_number(stats[2], "sj_mean") >= stats_number(stats[1], "sj_mean"));
  CHECK(shell(bin + "/quadmesh " + model + " --optimize 3 -o " + dir + "/x.obj 2>/dev/null") == 2);
}

TEST_CASE("scripts/batch meshes a folder into one CSV row per model", "[e2e][batch]") {
  const std::string dir = temp_dir();
  REQUIRE(shell("mkdir " + dir + "/in && cp " LQ_SOURCE_DIR "/models/two_blocks.msh " + dir + "/in/") == 0);
  std::ofstream(dir + "/in/flat.obj") << "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n";
  REQUIRE(shell("LQ_BIN=" LQ_BIN_DIR " LQ_JOBS=2 " LQ_SOURCE_DIR "/scripts/batch " + dir + "/in " + dir +
                "/out --size-rel 0.05 > " + dir + "/summary.txt") == 0);
  std::istringstream csv(slurp(dir + "/out/batch.csv"));
  std::vector<std::string> rows;
  for (std::string line; std::getline(csv, line);) rows.push_back(line);
  REQUIRE(rows.size() == 3);  // the header, then the models in name order
  CHECK(rows[1].rfind("flat.obj,3,", 0) == 0);
  CHECK(rows[2].rfind("two_blocks.msh,0,", 0) == 0);
  const QuadModel quads = read_model<PolyMesh>(dir + "/out/two_blocks.obj");
  CHECK(measure_quality(quads).all_quad());
  CHECK(measure_quality(quads).inverted == 0);
  const std::string summary = slurp(dir + "/summary.txt");
  CHECK(summary.find("2 models, 1 meshed, 1 all-quad with no inverted quad") != std::string::npos);
  CHECK(summary.find("flat.obj(3)") != std::string::npos);
}

TEST_CASE("bad input: exit 3, one line, no output left behind", "[e2e][bad]") {
  const std::string dir = temp_dir();
  const std::string bin = LQ_BIN_DIR;
  const std::map<std::string, std::string> files = {
      {"empty.stl", ""},
      {"garbage.obj", "this is not a mesh\n"},
      {"nan.obj", "v 0 0 0\nv 1 0 nan\nv 0 1 0\nf 1 2 3\n"},
      {"range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"},
      {"truncated.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n"},
      {"flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n"},
      {"unknown.xyz", "1 2 3\n"},
  };
  for (const auto& [name, content] : files) {
    INFO(name);
    std::ofstream(dir + "/" + name) << content;
    const std::string out = dir + "/" + name + ".out.obj";
    const int code = shell(bin + "/quadmesh " + dir + "/" + name + " -o " + out + " 2> " + dir + "/err.txt");
    CHECK(code == 3);
    const std::string err = slurp(dir + "/err.txt");
    CHECK(std::count(err.begin(), err.end(), '\n') == 1);
    CHECK(err.find(name) != std::string::npos);
    CHECK_FALSE(exists(out));
  }
  CHECK(shell(bin + "/quadmesh " + dir + "/missing.stl -o " + dir + "/x.obj 2>/dev/null") == 3);
  CHECK(shell(bin + "/quadmesh --no-such-flag 2>/dev/null") == 2);
  CHECK(shell(bin + "/quadmesh 2>/dev/null") == 2);
}
