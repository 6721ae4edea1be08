// The CAD route (quadmesh part.step) and MSH output as solvers and Gmsh take
// it: on the .geo models we write (models/) and the dev models' CAD sources.
#include <catch2/catch.hpp>

#include <dirent.h>
#include <set>

#include "e2e_checks.hpp"
#include "io/cad.hpp"
#include "io/mesh_io.hpp"
#include "test_support.hpp"

using namespace lq;
using namespace lq::e2e;

namespace {

const std::string kModels = LQ_SOURCE_DIR "/models/";

// The CAD files of the dev models' sources (one folder per model), sorted.
std::vector<std::string> dev_cad_files() {
  std::vector<std::string> files;
  const std::string root = LQ_DEV_MODELS "/cad_src";
  if (DIR* dir = opendir(root.c_str())) {
    while (dirent* model = readdir(dir)) {
      if (model->d_name[0] == '.') continue;
      const std::string folder = root + "/" + model->d_name;
      if (DIR* inner = opendir(folder.c_str())) {
        while (dirent* entry = readdir(inner))
          if (is_cad_path(entry->d_name) && std::string(entry->d_name).find(".geo") == std::string::npos)
            files.push_back(folder + "/" + entry->d_name);
        closedir(inner);
      }
    }
    closedir(dir);
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

TEST_CASE("CAD models we write mesh through Gmsh to valid all-quad meshes", "[e2e][cad]") {
  if (!cad_input_available()) {
    WARN("built without Gmsh's library: CAD input skipped");
    return;
  }
  for (const char* name : {"box_minus_cylinder.geo", "two_blocks.geo"}) check_bars(mesh_file(kModels + name, 0.01), name);
}

TEST_CASE("the dev models' STEP and BREP sources mesh to valid all-quad meshes", "[e2e][cad][dev]") {
  const auto files = dev_cad_files();
  if (!cad_input_available() || files.empty()) {
    WARN("no Gmsh library or no dev CAD sources: skipped");
    return;
  }
  for (const std::string& path : files) check_bars(mesh_file(path, 0.01), path);
}

TEST_CASE("MSH output: an oriented entity per surface, physical names, and Gmsh reads it clean", "[e2e][cad][msh]") {
  const std::string dir = temp_dir();
  const std::string out = dir + "/blocks.msh";
  REQUIRE(shell(std::string(LQ_BIN_DIR) + "/quadmesh " + kModels + "two_blocks.msh -q -o " + out) == 0);
  const MeshSoup soup = read_mesh(out);
  const Model input = read_model<TriMesh>(kModels + "two_blocks.msh");
  // One entity and one named physical group per input surface.
  const std::set<int> surfaces(soup.face_surface.begin(), soup.face_surface.end());
  CHECK(surfaces.size() == static_cast<std::size_t>(input.num_surfaces));
  const std::string text = slurp(out);
  const std::size_t names = text.find("$PhysicalNames\n");
  REQUIRE(names != std::string::npos);
  CHECK(std::stoul(text.substr(names + 15)) == surfaces.size());
  // Consistent orientation: within a surface no directed edge is used twice.
  std::set<std::tuple<int, int, int>> directed;
  for (std::size_t f = 0; f < soup.num_faces(); ++f) {
    REQUIRE(soup.face_size(f) == 4);
    for (int i = 0; i < 4; ++i)
      CHECK(directed.insert({soup.face_surface[f], soup.face(f)[i], soup.face(f)[(i + 1) % 4]}).second);
  }
  if (shell("command -v gmsh > /dev/null") != 0) {
    WARN("gmsh not installed: its check skipped");
    return;
  }
  CHECK(shell("gmsh " + out + " -check > " + dir + "/check.txt 2>&1") == 0);
  const std::string check = slurp(dir + "/check.txt");
  INFO(check);
  CHECK(check.find("Done checking mesh coherence") != std::string::npos);
  CHECK(check.find("Warning") == std::string::npos);
  CHECK(check.find("Error") == std::string::npos);
}

TEST_CASE("quadmesh --order 2: 8-node quads on T0 that Gmsh reads clean, MSH only", "[e2e][msh]") {
  const std::string dir = temp_dir();
  const std::string bin = LQ_BIN_DIR;
  const std::string out = dir + "/blocks2.msh";
  REQUIRE(shell(bin + "/quadmesh " + kModels + "two_blocks.msh -q --order 2 -o " + out) == 0);
  // Our tools read it back as the linear mesh.
  const QuadModel quads = read_model<PolyMesh>(out);
  CHECK(quads.mesh.n_faces() > 0);
  // Element blocks "dim entity type count": only second-order types, 16 (quads) and 8 (lines).
  const std::string text = slurp(out);
  std::istringstream elements(text.substr(text.find("$Elements\n") + 10));
  std::size_t blocks, total, min_tag, max_tag, quads_8 = 0;
  elements >> blocks >> total >> min_tag >> max_tag;
  for (std::size_t b = 0; b < blocks; ++b) {
    int dim, entity, type;
    std::size_t count;
    elements >> dim >> entity >> type >> count;
    CHECK((type == 16 || type == 8));
    if (type == 16) quads_8 += count;
    std::string line;
    std::getline(elements, line);
    for (std::size_t e = 0; e < count; ++e) std::getline(elements, line);
  }
  CHECK(quads_8 == quads.mesh.n_faces());
  CHECK(shell(bin + "/quadmesh " + kModels + "two_blocks.msh -q --order 2 -o " + dir + "/x.obj 2>/dev/null") == 2);
  CHECK_FALSE(exists(dir + "/x.obj"));
  // A CAD file is no output: refused before any work, nothing written.
  CHECK(shell(bin + "/quadmesh " + kModels + "two_blocks.msh -q -o " + dir + "/x.step 2>/dev/null") == 2);
  CHECK_FALSE(exists(dir + "/x.step"));
  CHECK_FALSE(exists(dir + "/x.lq"));
  if (shell("command -v gmsh > /dev/null") != 0) return;
  CHECK(shell("gmsh " + out + " -check > " + dir + "/check.txt 2>&1") == 0);
  const std::string check = slurp(dir + "/check.txt");
  INFO(check);
  CHECK(check.find("Warning") == std::string::npos);
  CHECK(check.find("Error") == std::string::npos);
}
