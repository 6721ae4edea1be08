// The dev models (../shared/models/dev) read with the counts MANIFEST.tsv gives;
// skipped when the folder is absent.
#include <catch2/catch.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/build.hpp"
#include "core/error.hpp"
#include "core/shapes.hpp"
#include "io/mesh_io.hpp"
#include "io_test_util.hpp"

using namespace lq;
namespace fs = std::filesystem;

namespace {

struct Entry {
  std::string file, kind, notes;
  int vertices = 0, triangles = 0;
};

std::vector<Entry> manifest() {
  std::vector<Entry> entries;
  std::ifstream in(std::string(LQ_DEV_MODELS) + "/MANIFEST.tsv");
  std::string line;
  std::getline(in, line);  // column names
  while (std::getline(in, line)) {
    std::vector<std::string> column;
    std::stringstream fields(line);
    for (std::string field; std::getline(fields, field, '\t');) column.push_back(field);
    if (column.size() < 7) continue;
    entries.push_back({column[0], column[5], column[6], std::stoi(column[3]), std::stoi(column[4])});
  }
  return entries;
}

// "<n> surface tags" in the notes, or -1.
int surface_tags(const std::string& notes) {
  const std::size_t at = notes.find(" surface tags");
  if (at == std::string::npos) return -1;
  std::size_t start = at;
  while (start > 0 && std::isdigit(static_cast<unsigned char>(notes[start - 1]))) --start;
  return std::stoi(notes.substr(start, at - start));
}

int triangles(const MeshSoup& soup) {
  int n = 0;
  for (std::size_t f = 0; f < soup.num_faces(); ++f) n += static_cast<int>(soup.face_size(f)) - 2;
  return n;
}

bool have_dev_models() { return fs::exists(std::string(LQ_DEV_MODELS) + "/MANIFEST.tsv"); }

}  // namespace

TEST_CASE("Dev models read with the manifest's counts", "[io][dev]") {
  if (!have_dev_models()) {
    WARN("dev models absent: skipped");
    return;
  }
  const std::vector<Entry> entries = manifest();
  REQUIRE(entries.size() >= 30);
  std::set<std::string> listed;
  for (const Entry& entry : entries) {
    INFO(entry.file);
    listed.insert(entry.file);
    const std::string path = std::string(LQ_DEV_MODELS) + "/" + entry.file;
    const MeshSoup soup = read_mesh(path);
    CHECK(triangles(soup) == entry.triangles);
    const std::string extension = fs::path(entry.file).extension().string();
    if (extension == ".msh") {
      CHECK(soup.points.size() == std::size_t(entry.vertices));
      CHECK(int(soup.surface_names.size()) == surface_tags(entry.notes));
      CHECK(!soup.lines.empty());
    } else if (extension == ".obj") {
      CHECK(soup.points.size() == std::size_t(entry.vertices));
    } else if (entry.kind != "bad") {
      // STL: the manifest counts distinct corner positions, which exact welding gives.
      CHECK(soup.points.size() == 3 * std::size_t(entry.triangles));
      BuildReport report;
      const Model model = build_model<TriMesh>(soup, {}, &report);
      CHECK(model.num_model_vertices == entry.vertices);
    }
  }
  // Every model file of the folder is in the manifest, so all of them were read.
  for (const auto& item : fs::directory_iterator(LQ_DEV_MODELS))
    if (item.is_regular_file() && item.path().filename() != "MANIFEST.tsv")
      CHECK(listed.count(item.path().filename().string()) == 1);
}

TEST_CASE("Dev models: the bad ones build after repairs", "[io][dev]") {
  if (!have_dev_models()) {
    WARN("dev models absent: skipped");
    return;
  }
  for (const auto& item : fs::directory_iterator(LQ_DEV_MODELS)) {
    const std::string file = item.path().filename().string();
    if (file.rfind("bad_", 0) != 0) continue;
    BuildReport report;
    const Model model = build_model<TriMesh>(read_mesh(item.path().string()), {}, &report);
    CHECK(model.mesh.n_faces() > 0);
    std::string lines;
    for (const std::string& w : report.warnings()) lines += "\n  " + w;
    WARN(file << ": " << model.mesh.n_vertices() << " vertices, " << model.mesh.n_faces() << " faces" << lines);
    CHECK(!report.warnings().empty());  // every bad model needs some repair
  }
}

TEST_CASE("Read time of the largest dev model", "[io][dev]") {
  const std::string path = std::string(LQ_DEV_MODELS) + "/open_c3d_stanford-bunny.obj";
  if (!fs::exists(path)) {
    WARN("dev models absent: skipped");
    return;
  }
  const auto start = std::chrono::steady_clock::now();
  const MeshSoup soup = read_mesh(path);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  WARN("read " << path << " (" << soup.num_faces() << " faces) in " << seconds * 1000 << " ms");
  CHECK(soup.num_faces() == 69451);
  CHECK(seconds < 2.0);  // about 40 ms expected; a per-token iostream parser would be far slower
}

TEST_CASE("Read time of a million triangles in each format", "[.][perf]") {
  const MeshSoup sphere = shapes::sphere(1, 289);  // 6 * 289^2 * 2 = 1002252 triangles
  for (const char* file : {"million.obj", "million.off", "million.ply", "million.msh", "million.stl"})
    for (bool binary : {false, true}) {
      if (binary && std::string(file) != "million.ply" && std::string(file) != "million.msh" &&
          std::string(file) != "million.stl")
        continue;
      const std::string path = test::temp_path(file);
      WriteOptions options;
      options.binary = binary;
      auto start = std::chrono::steady_clock::now();
      write_mesh(path, sphere, options);
      const double write_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      start = std::chrono::steady_clock::now();
      const MeshSoup back = read_mesh(path);
      const double read_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      WARN(file << (binary ? " binary" : " ascii") << ": " << fs::file_size(path) / 1e6 << " MB, write " << write_s
                << " s, read " << read_s << " s");
      CHECK(back.num_faces() == sphere.num_faces());
      fs::remove(path);
    }
}
