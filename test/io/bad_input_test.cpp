// Every kind of bad input gives an InputError that names the file; garbage
// and truncated files never crash or hang a reader.
#include <catch2/catch.hpp>

#include <cstdint>
#include <random>
#include <sstream>

#include "core/build.hpp"
#include "core/error.hpp"
#include "core/shapes.hpp"
#include "io/mesh_io.hpp"
#include "io_test_util.hpp"

using namespace lq;
using lq::test::bytes_of;
using lq::test::write_file;

namespace {

// Reading `path` fails with an InputError naming the file and containing `cause`.
void check_rejected_path(const std::string& path, const std::string& cause) {
  INFO(path);
  try {
    read_mesh(path);
    FAIL("read without an error");
  } catch (const InputError& e) {
    CHECK_THAT(e.what(), Catch::Contains(path) && Catch::Contains(cause));
  }
}

void check_rejected(const std::string& file, const std::string& bytes, const std::string& cause) {
  check_rejected_path(write_file(file, bytes), cause);
}

const std::string kOffHeader = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n";

}  // namespace

TEST_CASE("Unreadable files: missing, directory, empty, unknown extension", "[io][bad]") {
  const std::string missing = test::temp_path("missing.obj");
  check_rejected_path(missing, "cannot open");
  const std::string dir = test::temp_path("folder.obj");
  std::filesystem::create_directories(dir);
  check_rejected_path(dir, "directory");
  for (const char* file : {"empty.stl", "empty.obj", "empty.off", "empty.ply", "empty.msh"})
    check_rejected(file, "", "empty file");
  check_rejected("mesh.vtk", "# vtk DataFile", "unknown mesh format");
}

TEST_CASE("No faces at all", "[io][bad]") {
  check_rejected("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "no triangles");
  check_rejected("points.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", "no triangles");
  check_rejected("empty_solid.stl", "solid x\nendsolid x\n", "no triangles");
  check_rejected("zero.stl", std::string(80, 'x') + bytes_of(std::uint32_t{0}), "no triangles");
  check_rejected("noface.ply",
                 "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                 "property float z\nend_header\n0 0 0\n",
                 "no triangles");
  check_rejected("lines_only.msh",
                 "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 2 1 2\n1 1 0 2\n1\n2\n0 0 0\n1 0 0\n$EndNodes\n"
                 "$Elements\n1 1 1 1\n1 1 1 1\n1 1 2\n$EndElements\n",
                 "no triangles");
}

TEST_CASE("STL: truncated binary and broken ASCII", "[io][bad][stl]") {
  std::string binary = std::string(80, ' ') + bytes_of(std::uint32_t{2}) + std::string(50, '\0');
  check_rejected("truncated.stl", binary, "truncated");
  check_rejected("truncated_solid.stl", "solid binary" + binary.substr(12), "truncated");
  check_rejected("huge_count.stl", std::string(80, ' ') + bytes_of(std::uint32_t{0xffffffffu}) + std::string(50, '\0'),
                 "truncated");
  check_rejected("short.stl", "abc", "not an ASCII STL");
  check_rejected("two_corners.stl", "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\n",
                 "facet with 2 vertices");
  check_rejected("open_facet.stl", "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n", "ends inside a facet");
  check_rejected("bad_number.stl", "solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 zero 0\n", "line 4");
}

TEST_CASE("OBJ: bad indices and tokens", "[io][bad][obj]") {
  const std::string v = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  check_rejected("zero_index.obj", v + "f 0 1 2\n", "index 0");
  check_rejected("before_first.obj", v + "f -4 1 2\n", "before the first vertex");
  check_rejected("out_of_range.obj", v + "f 1 2 4\n", "out of range");
  check_rejected("huge_index.obj", v + "f 1 2 99999999999999\n", "out of range");
  check_rejected("bad_corner.obj", v + "f 1 2 x\n", "line 4");
  check_rejected("short_face.obj", v + "f 1 2\n", "face with 2 vertices");
  check_rejected("short_vertex.obj", "v 0 0\nf 1 1 1\n", "expected a number");
}

TEST_CASE("OFF: counts that disagree with the data, bad indices, absurd counts", "[io][bad][off]") {
  check_rejected("more_data.off", kOffHeader + "3 0 1 2\n3 0 2 1\n", "more data than the header");
  check_rejected("fewer_faces.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "ends after 1 of 2 faces");
  check_rejected("fewer_vertices.off", "OFF\n4 1 0\n0.5 0.5 0.5\n1.5 0.5 0.5\n0.5 1.5 0.5\n", "ends after 3 of 4 vertices");
  check_rejected("bad_index.off", kOffHeader + "3 0 1 3\n", "out of range");
  check_rejected("huge.off", "OFF\n1099511627776 1 0\n0 0 0\n", "cannot fit");
  check_rejected("huge_face.off", kOffHeader + "1099511627776 0 1 2\n", "cannot fit");
  check_rejected("not_off.off", "PLY\n3 1 0\n", "not an OFF file");
  check_rejected("bad_color.off", kOffHeader + "3 0 1 2 1 0\n", "colour");
}

TEST_CASE("PLY: bad headers, counts and truncated data", "[io][bad][ply]") {
  const std::string head = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                           "property float y\nproperty float z\nelement face 1\n"
                           "property list uchar int vertex_indices\nend_header\n";
  std::string body;
  for (int i = 0; i < 9; ++i) body += bytes_of(float(i % 2));
  const std::string face = bytes_of(std::uint8_t{3}) + bytes_of(std::int32_t{0}) + bytes_of(std::int32_t{1}) +
                           bytes_of(std::int32_t{2});
  REQUIRE(read_mesh(write_file("good.ply", head + body + face)).num_faces() == 1);
  check_rejected("truncated.ply", head + body + face.substr(0, 7), "truncated");
  check_rejected("truncated_vertices.ply", head + body.substr(0, 20), "truncated");
  check_rejected("bad_index.ply", head + body + bytes_of(std::uint8_t{3}) + bytes_of(std::int32_t{0}) +
                 bytes_of(std::int32_t{1}) + bytes_of(std::int32_t{7}), "out of range");
  std::string huge = head;
  huge.replace(huge.find("vertex 3"), 8, "vertex 1099511627776");
  check_rejected("huge.ply", huge + body + face, "cannot fit");
  check_rejected("huge_list.ply", head + body + bytes_of(std::uint8_t{255}) + bytes_of(std::int32_t{0}), "cannot fit");
  check_rejected("no_end.ply", "ply\nformat ascii 1.0\nelement vertex 3\n", "end_header");
  check_rejected("not_ply.ply", "solid\n", "not a PLY file");
  check_rejected("bad_format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n", "unknown PLY format");
  check_rejected("bad_type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n",
                 "unknown property type");
  check_rejected("no_xyz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n",
                 "without x, y and z");
  const std::string ascii = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                            "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                            "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  check_rejected("extra.ply", ascii + "3 0 1 2\n", "more data than the header");
  check_rejected("short.ply", ascii.substr(0, ascii.size() - 4), "expected an integer");
}

TEST_CASE("MSH: bad versions, counts, nodes and sections", "[io][bad][msh]") {
  const std::string head = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
  const std::string nodes = "$Nodes\n1 3 1 3\n2 1 0 3\n1\n2\n3\n0 0 0\n1 0 0\n0 1 0\n$EndNodes\n";
  const std::string elements = "$Elements\n1 1 1 1\n2 1 2 1\n1 1 2 3\n$EndElements\n";
  REQUIRE(read_mesh(write_file("good.msh", head + nodes + elements)).num_faces() == 1);
  check_rejected("version.msh", "$MeshFormat\n3.0 0 8\n$EndMeshFormat\n", "unsupported MSH version");
  check_rejected("not_msh.msh", "solid\n", "no $MeshFormat");
  check_rejected("huge_nodes.msh", head + "$Nodes\n1 1099511627776 1 3\n", "cannot fit");
  check_rejected("more_nodes.msh", head + "$Nodes\n1 4 1 4\n2 1 0 3\n1\n2\n3\n0 0 0\n1 0 0\n0 1 0\n$EndNodes\n",
                 "announces 4");
  check_rejected("fewer_nodes.msh", head + "$Nodes\n1 2 1 2\n2 1 0 3\n1\n2\n3\n0 0 0\n1 0 0\n0 1 0\n$EndNodes\n",
                 "more nodes than the section announces");
  check_rejected("undefined_node.msh", head + nodes + "$Elements\n1 1 1 1\n2 1 2 1\n1 1 2 9\n$EndElements\n",
                 "undefined node 9");
  check_rejected("bad_element.msh", head + nodes + "$Elements\n1 1 1 1\n2 1 2 1\n1 1 2\n$EndElements\n",
                 "with 2 nodes");
  check_rejected("fewer_elements.msh", head + nodes + "$Elements\n1 2 1 2\n2 1 2 2\n1 1 2 3\n$EndElements\n",
                 "expected an integer");
  check_rejected("unclosed.msh", head + "$PhysicalNames\n1\n2 1 \"a\"\n", "not closed");
  check_rejected("no_nodes.msh", head, "no $Nodes");
  check_rejected("duplicate_tag.msh", head + "$Nodes\n1 3 1 3\n2 1 0 3\n1\n1\n3\n0 0 0\n1 0 0\n0 1 0\n$EndNodes\n" +
                 elements, "defined twice");
  std::string big_endian = "$MeshFormat\n4.1 1 8\n" + bytes_of(std::int32_t{1}, true) + "\n$EndMeshFormat\n";
  check_rejected("big_endian.msh", big_endian, "not little-endian");
  std::string binary = "$MeshFormat\n4.1 1 8\n" + bytes_of(std::int32_t{1}) + "\n$EndMeshFormat\n$Nodes\n" +
                       bytes_of(std::uint64_t{1}) + bytes_of(std::uint64_t{3});
  check_rejected("binary_short.msh", binary, "cannot fit");
  binary += bytes_of(std::uint64_t{1}) + bytes_of(std::uint64_t{3}) + bytes_of(std::int32_t{2}) + bytes_of(std::int32_t{1});
  check_rejected("binary_truncated.msh", binary, "truncated");
}

TEST_CASE("NaN and Inf coordinates are read, then refused by build_model", "[io][bad]") {
  const std::string path = write_file("nan.obj", "v nan 0 0\nv 1 inf 0\nv 0 1 0\nf 1 2 3\n");
  const MeshSoup soup = read_mesh(path);
  CHECK(std::isnan(soup.points[0][0]));
  CHECK_THROWS_AS(build_model<TriMesh>(soup), InputError);
}

TEST_CASE("Garbage and truncated files: an InputError or a mesh, never a crash", "[io][bad]") {
  std::mt19937 random(12345);
  MeshSoup sphere = shapes::sphere(1, 2);
  sphere.vertex_label.assign(sphere.points.size(), 1);
  sphere.lines = {{0, 1}};
  sphere.line_tag = {0};
  int rejected = 0, read = 0;
  for (const char* extension : {"stl", "obj", "off", "ply", "msh"})
    for (bool binary : {false, true}) {
      std::ostringstream out;
      write_mesh(out, sphere, format_from_path(std::string("x.") + extension), binary);
      const std::string good = out.str();
      auto attempt = [&](const std::string& bytes) {
        std::istringstream in(bytes);
        try {
          read_mesh(in, format_from_path(std::string("x.") + extension), "fuzz");
          ++read;
        } catch (const InputError& e) {
          CHECK(std::string(e.what()).rfind("fuzz: ", 0) == 0);
          ++rejected;
        }
      };
      // Truncated at 40 places, 40 single-byte corruptions, and pure noise.
      for (int k = 1; k <= 40; ++k) attempt(good.substr(0, good.size() * k / 41));
      for (int k = 0; k < 40; ++k) {
        std::string bad = good;
        bad[random() % bad.size()] = static_cast<char>(random() % 256);
        attempt(bad);
      }
      std::string noise(4096, '\0');
      for (char& c : noise) c = static_cast<char>(random() % 256);
      attempt(noise);
      attempt(std::string(extension) + "\n" + noise);
    }
  CHECK(rejected > 200);
  CHECK(read + rejected == 5 * 2 * 82);
}
