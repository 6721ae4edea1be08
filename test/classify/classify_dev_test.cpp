// Classification of the CAD meshes of the dev models (MSH: triangles tagged by
// surface entity, line elements on the CAD curves). Skipped when the models
// are absent.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <map>
#include <set>

#include "classify/classify.hpp"
#include "core/build.hpp"
#include "io/mesh_io.hpp"

using namespace lq;

namespace {

const std::string kModels = LQ_DEV_MODELS;

// MANIFEST.tsv: file name -> "N surface tags" from its notes column.
std::map<std::string, int> manifest_surface_tags() {
  std::map<std::string, int> tags;
  std::ifstream in(kModels + "/MANIFEST.tsv");
  for (std::string line; std::getline(in, line);) {
    const std::string name = line.substr(0, line.find('\t'));
    const std::size_t at = line.find(" surface tags");
    if (at == std::string::npos) continue;
    const std::size_t start = line.find_last_of(' ', at - 1) + 1;
    const std::string count = line.substr(start, at - start);  // a number, or "no"
    if (!count.empty() && std::all_of(count.begin(), count.end(), ::isdigit)) tags[name] = std::stoi(count);
  }
  return tags;
}

// A dev model read, built and classified. build_model gives each line
// element's edges the rank of its entity tag as input curve id.
struct Classified {
  MeshSoup soup;
  BuildReport build;
  Model model;
  ClassifyReport report;
  double seconds = 0;

  explicit Classified(const std::string& path) : soup(read_mesh(path)), model(build_model<TriMesh>(soup, {}, &build)) {
    const auto start = std::chrono::steady_clock::now();
    report = classify(model);
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
};

// Per line tag: the curve ids its line elements got.
std::map<int, std::set<int>> curves_of_tags(const Classified& c) {
  std::map<std::pair<int, int>, int> curve_of_pair;
  for (auto e : c.model.mesh.edges())
    if (c.model.is_curve(e)) {
      const int a = c.model.model_vertex(e.v0()), b = c.model.model_vertex(e.v1());
      curve_of_pair[{std::min(a, b), std::max(a, b)}] = c.model.curve(e);
    }
  std::map<int, std::set<int>> curves;
  for (std::size_t i = 0; i < c.soup.lines.size(); ++i) {
    const int a = c.build.point_model[c.soup.lines[i][0]], b = c.build.point_model[c.soup.lines[i][1]];
    const auto it = curve_of_pair.find({std::min(a, b), std::max(a, b)});
    curves[c.soup.line_tag[i]].insert(it == curve_of_pair.end() ? Model::kNone : it->second);
  }
  return curves;
}

// Distinct line elements as model edges.
int distinct_line_edges(const Classified& c) {
  std::set<std::pair<int, int>> pairs;
  for (const auto& line : c.soup.lines) {
    const int a = c.build.point_model[line[0]], b = c.build.point_model[line[1]];
    if (a >= 0 && b >= 0 && a != b) pairs.insert({std::min(a, b), std::max(a, b)});
  }
  return static_cast<int>(pairs.size());
}

}  // namespace

TEST_CASE("dev CAD models: surfaces and curves follow the MSH entities", "[classify][dev]") {
  const std::map<std::string, int> surface_tags = manifest_surface_tags();
  if (surface_tags.empty()) {
    WARN("dev models not found at " << kModels << ": skipped");
    return;
  }
  std::string largest;
  std::size_t largest_faces = 0;
  for (const auto& [name, tags] : surface_tags) {
    if (name.size() < 4 || name.substr(name.size() - 4) != ".msh") continue;
    const std::string path = kModels + "/" + name;
    if (!std::ifstream(path).good()) continue;
    INFO(name);
    const Classified c(path);
    const int line_tags = static_cast<int>(std::set<int>(c.soup.line_tag.begin(), c.soup.line_tag.end()).size());

    CHECK(c.report.input_surfaces);
    CHECK(c.report.surfaces == tags);
    // The feature edges are exactly the CAD line elements: no extra angle features, none lost.
    CHECK(c.report.feature_edges == distinct_line_edges(c));
    // Every CAD curve is exactly one curve: none split, none merged with another
    // (two CAD curves that continue each other smoothly keep their own ids).
    CHECK(c.report.curves == line_tags);
    std::map<int, int> tags_per_curve;
    for (const auto& [tag, curves] : curves_of_tags(c)) {
      CHECK(curves.size() == 1);
      ++tags_per_curve[*curves.begin()];
    }
    for (const auto& [curve, n] : tags_per_curve) CHECK(n == 1);
    WARN(name << ": " << c.report.surfaces << " surfaces, " << c.report.curves << " curves (" << line_tags
              << " line entities), " << c.report.corners << " corners, " << c.report.nonmanifold_edges
              << " non-manifold edges, " << c.report.boundary_loops << " boundary loops, classify "
              << c.seconds * 1e3 << " ms");
    if (c.model.mesh.n_faces() > largest_faces) {
      largest_faces = c.model.mesh.n_faces();
      largest = name;
    }
  }
  INFO("largest: " << largest);
}

TEST_CASE("dev models: manifest topology of the open and multi-volume meshes", "[classify][dev]") {
  struct Expected {
    const char* name;
    int nonmanifold_edges, boundary_loops;
  };
  // From MANIFEST.tsv notes ("N non-manifold edges", "in N loop(s)"). The
  // beetle's notes say 23 loops: connected pieces of its 296 open boundary
  // edges. 10 vertices there have an odd number of open edges (boundary paths
  // that end on non-manifold edges), so not every piece is a cycle; the
  // independent cycles E - V + C that classify counts are 296 - V + 23 = 18.
  const Expected expected[] = {{"mv_gmsh_compsolid.msh", 30, 0}, {"mv_gmsh_t20_slices.msh", 204, 0},
                               {"open_gmsh_tank.msh", 0, 2},     {"open_gmsh_cube_filet.msh", 0, 3},
                               {"open_gmsh_aorta2.stl", 0, 5},   {"open_gmsh_terrain.stl", 0, 1},
                               {"bad_c3d_teapot.obj", 0, 6},     {"bad_c3d_beetle.obj", 47, 18}};
  for (const Expected& e : expected) {
    const std::string path = kModels + "/" + e.name;
    if (!std::ifstream(path).good()) {
      WARN(path << " not found: skipped");
      continue;
    }
    INFO(e.name);
    Model model = build_model<TriMesh>(read_mesh(path));
    const ClassifyReport r = classify(model);
    CHECK(r.nonmanifold_edges == e.nonmanifold_edges);
    CHECK(r.boundary_loops == e.boundary_loops);
    CHECK(r.curves == static_cast<int>(model.curves.size()));
  }
}
