// What the end-to-end tests hold a meshed model to: the project's quality
// bars (DESIGN.md, "Quality bars"), topology, curves, corners and sheets.
#pragma once

#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <sys/wait.h>

#include "pipeline/pipeline.hpp"
#include "test_support.hpp"

namespace lq::e2e {

struct Meshed {
  Model input;
  QuadModel quads;
  Stats stats;
};

// The whole pipeline on `input`; the result keeps the classified input beside the quads.
inline Meshed mesh_model(Model input, const PipelineOptions& options) {
  Meshed m;
  m.input = std::move(input);
  m.quads = run_pipeline(m.input, options, m.stats);
  classify_stage(m.input, options.classify);
  return m;
}

// The quality bars every model is held to (DESIGN.md, "Quality bars"); the
// distance bar is for sizes about 1% of the diagonal (coarser quads are chords).
inline void check_bars(const Meshed& m, const std::string& name, double max_hausdorff_rel = 0.005) {
  INFO(name);
  const QualityReport q = measure_quality(m.quads, m.input);
  CHECK(q.all_quad());
  CHECK(q.non_quads == 0);
  CHECK(q.inverted == 0);
  CHECK(q.sj_min > 0);
  CHECK(q.hausdorff_rel < max_hausdorff_rel);

  // Topology of every surface: Euler characteristic and boundary loops.
  const auto before = surface_topology(m.input);
  const auto after = surface_topology(m.quads);
  REQUIRE(before.size() == after.size());
  for (std::size_t i = 0; i < before.size(); ++i) {
    INFO("surface " << before[i].surface);
    CHECK(after[i].surface == before[i].surface);
    CHECK(after[i].euler() == before[i].euler());
    CHECK(after[i].boundary_loops == before[i].boundary_loops);
  }

  // Every curve kept, with its corners, and as many sheets along it as before.
  REQUIRE(m.quads.curves.size() == m.input.curves.size());
  std::map<int, Vec3> corners_before, corners_after;
  for (auto v : m.input.mesh.vertices())
    if (m.input.is_corner(v)) corners_before[m.input.corner(v)] = m.input.mesh.point(v);
  for (auto v : m.quads.mesh.vertices())
    if (m.quads.is_corner(v)) corners_after[m.quads.corner(v)] = m.quads.mesh.point(v);
  CHECK(corners_after.size() == corners_before.size());
  for (const auto& [id, p] : corners_before) {
    REQUIRE(corners_after.count(id));
    CHECK((corners_after[id] - p).norm() == 0);
  }
  const auto sheets_before = testing::sheets_per_curve(m.input);
  const auto sheets_after = testing::sheets_per_curve(m.quads);
  for (const auto& [curve, counts] : sheets_before) {
    INFO("curve " << curve);
    REQUIRE(sheets_after.count(curve));
    CHECK(sheets_after.at(curve) == counts);
  }
}

// The tools as users run them: a shell command's exit code, a fresh folder,
// a file's bytes.
inline int shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline std::string temp_dir() {
  char pattern[] = "/tmp/lq-e2e-XXXXXX";
  const char* dir = mkdtemp(pattern);
  REQUIRE(dir != nullptr);
  return dir;
}

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline bool exists(const std::string& path) {
  struct stat st;
  return stat(path.c_str(), &st) == 0;
}

inline Meshed mesh_file(const std::string& path, double size_rel, Method method = Method::frontal) {
  PipelineOptions options;
  options.method = method;
  options.size.size_rel = size_rel;
  return mesh_model(read_model<TriMesh>(path), options);
}

}  // namespace lq::e2e
