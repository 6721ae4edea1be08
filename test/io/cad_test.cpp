// CAD input through Gmsh's library, on the .geo models we write ourselves
// (models/): surfaces and curves as the CAD model has them.
#include <catch2/catch.hpp>

#include <filesystem>
#include <map>
#include <set>

#include "core/build.hpp"
#include "core/error.hpp"
#include "io/cad.hpp"
#include "io/mesh_io.hpp"
#include "io_test_util.hpp"

using namespace lq;
using lq::test::temp_path;
using lq::test::write_file;

namespace {

const std::string kModels = LQ_SOURCE_DIR "/models/";

std::set<int> distinct(const std::vector<int>& values) { return {values.begin(), values.end()}; }

// Undirected edge -> the faces on it.
std::map<std::pair<int, int>, int> faces_per_edge(const MeshSoup& soup) {
  std::map<std::pair<int, int>, int> count;
  for (std::size_t f = 0; f < soup.num_faces(); ++f)
    for (std::size_t i = 0; i < soup.face_size(f); ++i) {
      const int a = soup.face(f)[i], b = soup.face(f)[(i + 1) % soup.face_size(f)];
      ++count[{std::min(a, b), std::max(a, b)}];
    }
  return count;
}

// Sized for quads of size h: no edge above 0.75 h (with Gmsh's tolerance).
void check_sized(const MeshSoup& soup, double h) {
  double longest = 0;
  for (std::size_t f = 0; f < soup.num_faces(); ++f)
    for (int i = 0; i < 3; ++i)
      longest = std::max(longest, (soup.points[soup.face(f)[i]] - soup.points[soup.face(f)[(i + 1) % 3]]).norm());
  CHECK(longest < 1.5 * 0.75 * h);
}

}  // namespace

TEST_CASE("CAD files are told by their extension", "[io][cad]") {
  for (const char* path : {"a.step", "b.STP", "c.iges", "d.igs", "e.brep", "dir.x/f.geo"}) {
    CHECK(is_cad_path(path));
    CHECK(format_from_path(path) == Format::CAD);
  }
  for (const char* path : {"a.stl", "b.msh", "step", "dir.step/file", "x.geom"}) CHECK_FALSE(is_cad_path(path));
  CHECK_THROWS(write_mesh(temp_path("out.step"), MeshSoup{}));
  CHECK_FALSE(std::filesystem::exists(temp_path("out.step")));
}

TEST_CASE("without Gmsh's library a CAD file is refused with the way to enable it", "[io][cad]") {
  if (cad_input_available()) SUCCEED("built with Gmsh: the other CAD tests apply");
  else CHECK_THROWS_WITH(read_mesh(kModels + "box_minus_cylinder.geo"),
                         Catch::Contains("box_minus_cylinder.geo") && Catch::Contains("libgmsh-dev") &&
                             Catch::Contains("LQ_WITH_GMSH"));
}

TEST_CASE("a box minus a cylinder: a surface per CAD face, a curve per CAD edge", "[io][cad]") {
  if (!cad_input_available()) return;
  const MeshSoup soup = read_mesh(kModels + "box_minus_cylinder.geo");
  // 6 box faces (two with the hole) and the cylinder's; 12 box edges and 2
  // circles: the cylinder's seam, the 15th CAD edge, is no curve.
  CHECK(soup.surface_names.size() == 7);
  CHECK(distinct(soup.face_surface).size() == 7);
  CHECK(distinct(soup.line_tag).size() == 14);
  // Closed and manifold: every edge has two faces.
  for (const auto& [edge, faces] : faces_per_edge(soup)) REQUIRE(faces == 2);
  check_sized(soup, 0.01 * 3);
  BuildReport report;
  const Model model = build_model<TriMesh>(soup, {}, &report);
  CHECK(report.nonmanifold_edges == 0);
  CHECK(report.flipped_faces == 0);  // Gmsh orients each CAD face's triangles one way
}

TEST_CASE("two glued blocks: the shared face's curves carry three surfaces", "[io][cad]") {
  if (!cad_input_available()) return;
  ReadOptions coarse;
  coarse.cad.size_rel = 0.05;
  const MeshSoup soup = read_mesh(kModels + "two_blocks.geo", coarse);
  // Block 1's faces, the glued face split into its part under block 2 and
  // the rest, and block 2's five other faces.
  CHECK(distinct(soup.face_surface).size() == 12);
  std::set<std::pair<int, int>> line_edges;
  for (const auto& l : soup.lines) line_edges.insert({std::min(l[0], l[1]), std::max(l[0], l[1])});
  int nonmanifold = 0;
  for (const auto& [edge, faces] : faces_per_edge(soup)) {
    REQUIRE(faces <= 3);
    if (faces == 3) {
      ++nonmanifold;
      CHECK(line_edges.count(edge));  // on a CAD edge: conforming where the volumes meet
    }
  }
  CHECK(nonmanifold > 0);
}

TEST_CASE("CAD files Gmsh cannot read give an InputError that names them", "[io][cad]") {
  CHECK_THROWS_WITH(read_mesh(temp_path("missing.step")), Catch::Contains("missing.step"));
  if (!cad_input_available()) return;
  CHECK_THROWS_WITH(read_mesh(write_file("garbage.step", "solid nonsense\n")),
                    Catch::Contains("garbage.step") && Catch::Contains("Gmsh"));
  CHECK_THROWS_WITH(read_mesh(write_file("empty.geo", "// nothing\n")), Catch::Contains("empty.geo"));
}

TEST_CASE("a .geo script that meshes, recombines or scales its own mesh still gives the T0 asked for", "[io][cad]") {
  if (!cad_input_available()) return;
  const std::string box = "SetFactory(\"OpenCASCADE\");\nBox(1) = {0, 0, 0, 1, 1, 1};\n";
  for (const char* tail : {"Mesh 2;\n", "Recombine Surface{1, 2};\n", "Mesh.MeshSizeFactor = 5;\n",
                           "Mesh.ElementOrder = 2;\n"}) {
    INFO(tail);
    const MeshSoup soup = read_mesh(write_file("scripted.geo", box + tail));
    CHECK(distinct(soup.face_surface).size() == 6);
    for (const auto& [edge, faces] : faces_per_edge(soup)) REQUIRE(faces == 2);  // closed: no face lost
    check_sized(soup, std::sqrt(2.0) * 0.01 * std::sqrt(3.0));  // a recombined quad's diagonal is an edge of T0
  }
}

TEST_CASE("a CAD file Gmsh hangs on is stopped after the timeout", "[io][cad]") {
  if (!cad_input_available()) return;
  CadOptions options;
  options.timeout_seconds = 1;
  const std::string script = write_file("endless.geo", "For i In {1:100000000000}\nEndFor\n");
  CHECK_THROWS_WITH(read_cad(script, options), Catch::Contains("endless.geo") && Catch::Contains("within 1 s"));
}
