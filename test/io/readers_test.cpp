// Readers on small files written by hand: the format variants each reader takes.
#include <catch2/catch.hpp>

#include <cstdint>

#include "core/error.hpp"
#include "io/mesh_io.hpp"
#include "io_test_util.hpp"

using namespace lq;
using lq::test::bytes_of;
using lq::test::write_file;

namespace {

// A binary STL of `triangles` triangles (corner k of triangle t at (t, k, 0)) with the given header.
std::string binary_stl(const std::string& header, std::uint32_t triangles) {
  std::string data = header;
  data.resize(80, ' ');
  data += bytes_of(triangles);
  for (std::uint32_t t = 0; t < triangles; ++t) {
    for (int d = 0; d < 3; ++d) data += bytes_of(0.0f);
    for (int k = 0; k < 3; ++k)
      for (float x : {float(t), float(k), 0.0f}) data += bytes_of(x);
    data += bytes_of(std::uint16_t{0});
  }
  return data;
}

}  // namespace

TEST_CASE("STL: binary whose header starts with 'solid' is read as binary", "[io][stl]") {
  const MeshSoup soup = read_mesh(write_file("solid_header.stl", binary_stl("solid exported by a CAD tool", 2)));
  REQUIRE(soup.num_faces() == 2);
  CHECK(soup.points.size() == 6);
  CHECK(soup.points[4] == Vec3(1, 1, 0));
}

TEST_CASE("STL: ASCII with odd whitespace and no endsolid", "[io][stl]") {
  const std::string text =
      "solid  part\r\n  facet normal 0 0 1\n\touter loop\n vertex 0 0 0\n vertex 1   0 0\n"
      "    vertex 0 1 0\n endloop endfacet\nFACET NORMAL 0 0 1 OUTER LOOP VERTEX 1 0 0 VERTEX 1 1 0 "
      "VERTEX 0 1 +0.0e0 ENDLOOP ENDFACET\n";
  const MeshSoup soup = read_mesh(write_file("ascii.stl", text));
  REQUIRE(soup.num_faces() == 2);
  CHECK(soup.points.size() == 6);
  CHECK(soup.points[4] == Vec3(1, 1, 0));
  CHECK(soup.face_surface.empty());
}

TEST_CASE("OBJ: corner forms, negative indices, polygons, groups", "[io][obj]") {
  const std::string text =
      "# a comment\nmtllib x.mtl\nv 0 0 0 1 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n"
      "f 1/1/1 2/1/1 3/1/1\n"          // before any group
      "g wall\nusemtl steel\nf -4//1 -2//1 -1//1\n"
      "o lid\nf 1/1 2/1 3/1 4/1\n"     // a quad stays a quad
      "g wall\r\nf 1 3 4\n"
      "#lq curve 0 1\n#lqx not a record\n";
  const MeshSoup soup = read_mesh(write_file("forms.obj", text));
  REQUIRE(soup.num_faces() == 4);
  CHECK(soup.face_size(2) == 4);
  CHECK(std::vector<int>(soup.face(1), soup.face(1) + 3) == std::vector<int>{0, 2, 3});
  // Groups: steel (first with faces) 0, lid 1, wall 2; the face before any group joins "default".
  CHECK(soup.face_surface == std::vector<int>{3, 0, 1, 2});
  CHECK(soup.surface_names == std::vector<std::string>{"steel", "lid", "wall", "default"});
  CHECK(soup.sidecar == std::vector<std::string>{"curve 0 1"});
}

TEST_CASE("OFF: COFF header, comments, face colours int and float", "[io][off]") {
  const std::string text =
      "COFF\n# comment\n4 3 0\n0 0 0 255 0 0 255\n1 0 0 255 0 0 255\n1 1 0 1 1 1 1\n0 1 0 0 0 0 0\n"
      "3 0 1 2 255 0 0\n3 0 2 3 0.5 0.5 0.5 1 # grey\n3 1 2 3 255 0 0\n";
  const MeshSoup soup = read_mesh(write_file("colors.off", text));
  REQUIRE(soup.num_faces() == 3);
  CHECK(soup.face_surface == std::vector<int>{0, 1, 0});
  CHECK(soup.surface_names == std::vector<std::string>{"255 0 0", "0.5 0.5 0.5 1"});
  const MeshSoup plain = read_mesh(write_file("plain.off", "OFF 3 1 3\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"));
  CHECK(plain.face_surface.empty());
  CHECK(plain.num_faces() == 1);
}

TEST_CASE("PLY: big-endian binary with skipped properties and face tags", "[io][ply]") {
  std::string data =
      "ply\nformat binary_big_endian 1.0\ncomment hand made\nelement vertex 4\nproperty float x\n"
      "property double y\nproperty float z\nproperty uchar intensity\nproperty int label\n"
      "element face 2\nproperty list uchar int vertex_indices\nproperty short patch\n"
      "property list int float texcoord\nelement camera 1\nproperty float focal\nend_header\n";
  const double xy[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int v = 0; v < 4; ++v) {
    data += bytes_of(float(xy[v][0]), true) + bytes_of(xy[v][1], true) + bytes_of(2.5f, true);
    data += bytes_of(std::uint8_t{7}) + bytes_of(std::int32_t{v % 2}, true);
  }
  auto face = [&](std::vector<int> v, std::int16_t tag) {
    data += bytes_of(std::uint8_t(v.size()));
    for (int i : v) data += bytes_of(std::int32_t{i}, true);
    data += bytes_of(tag, true) + bytes_of(std::int32_t{2}, true) + bytes_of(0.f) + bytes_of(1.f);
  };
  face({0, 1, 2}, 5);
  face({0, 2, 3}, 2);
  data += bytes_of(35.0f, true);
  const MeshSoup soup = read_mesh(write_file("big.ply", data));
  REQUIRE(soup.points.size() == 4);
  CHECK(soup.points[2] == Vec3(1, 1, 2.5));
  CHECK(soup.vertex_label == std::vector<int>{0, 1, 0, 1});
  REQUIRE(soup.num_faces() == 2);
  CHECK(std::vector<int>(soup.face(1), soup.face(1) + 3) == std::vector<int>{0, 2, 3});
  CHECK(soup.face_surface == std::vector<int>{5, 2});
}

TEST_CASE("PLY: ASCII with int list counts and a tag property", "[io][ply]") {
  const std::string text =
      "ply\r\nformat ascii 1.0\r\nelement vertex 3\r\nproperty double x\r\nproperty double y\r\n"
      "property double z\r\nelement face 1\r\nproperty list int uint vertex_index\r\nproperty int tag\r\n"
      "end_header\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n3 0 1 2 4\r\n";
  const MeshSoup soup = read_mesh(write_file("ascii.ply", text));
  REQUIRE(soup.num_faces() == 1);
  CHECK(soup.face_surface == std::vector<int>{4});
  CHECK(soup.vertex_label.empty());
}

namespace {

// The same two-triangle, one-quad, one-line mesh in every MSH flavour. Nodes
// are sparse and unordered; triangles on entity 7, the quad on entity 3.
const double kNodeXYZ[5][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 0, 0}};
const long long kNodeTag[5] = {10, 3, 42, 7, 100};

// Points come in increasing tag order: node i of kNodeTag is point kRank[i].
const int kRank[5] = {2, 0, 3, 1, 4};

void check_mesh(const MeshSoup& soup) {
  REQUIRE(soup.points.size() == 5);
  REQUIRE(soup.num_faces() == 3);
  for (int i = 0; i < 5; ++i) CHECK(soup.points[kRank[i]] == Vec3(kNodeXYZ[i][0], kNodeXYZ[i][1], kNodeXYZ[i][2]));
  CHECK(std::vector<int>(soup.face(0), soup.face(0) + 3) == std::vector<int>{kRank[0], kRank[1], kRank[2]});
  CHECK(soup.face_size(2) == 4);
  // Tags 3 and 7 become ids 0 and 1 in increasing tag order.
  CHECK(soup.face_surface == std::vector<int>{1, 1, 0});
  CHECK(soup.surface_names == std::vector<std::string>{"3", "7"});
  REQUIRE(soup.lines.size() == 1);
  CHECK(soup.lines[0] == std::array<int, 2>{kRank[1], kRank[4]});
  CHECK(soup.line_tag == std::vector<int>{5});
}

std::string msh22(bool binary) {
  std::string s = std::string("$MeshFormat\n2.2 ") + (binary ? "1" : "0") + " 8\n";
  if (binary) s += bytes_of(std::int32_t{1}) + "\n";
  s += "$EndMeshFormat\n$PhysicalNames\n1\n2 1 \"x\"\n$EndPhysicalNames\n$Nodes\n5\n";
  for (int i = 0; i < 5; ++i) {
    if (binary) {
      s += bytes_of(std::int32_t(kNodeTag[i]));
      for (double x : kNodeXYZ[i]) s += bytes_of(x);
    } else {
      s += std::to_string(kNodeTag[i]);
      for (double x : kNodeXYZ[i]) s += " " + std::to_string(x);
      s += "\n";
    }
  }
  s += std::string(binary ? "\n" : "") + "$EndNodes\n$Elements\n6\n";
  // (type, physical, elementary, nodes)
  const std::vector<std::vector<long long>> elements = {
      {15, 1, 9, 10}, {2, 1, 7, 10, 3, 42}, {2, 1, 7, 10, 42, 7}, {3, 1, 3, 3, 100, 42, 7}, {1, 1, 5, 3, 100}, {4, 1, 1, 10, 3, 42, 7}};
  for (std::size_t e = 0; e < elements.size(); ++e) {
    const auto& el = elements[e];
    if (binary) {
      s += bytes_of(std::int32_t(el[0])) + bytes_of(std::int32_t{1}) + bytes_of(std::int32_t{2});
      for (std::size_t k = 0; k < el.size(); ++k) s += bytes_of(std::int32_t(k == 0 ? e + 1 : el[k]));
    } else {
      s += std::to_string(e + 1) + " " + std::to_string(el[0]) + " 2";
      for (std::size_t k = 1; k < el.size(); ++k) s += " " + std::to_string(el[k]);
      s += "\n";
    }
  }
  return s + (binary ? "\n" : "") + "$EndElements\n";
}

std::string msh41(bool binary) {
  std::string s = std::string("$MeshFormat\n4.1 ") + (binary ? "1" : "0") + " 8\n";
  if (binary) s += bytes_of(std::int32_t{1}) + "\n";
  s += "$EndMeshFormat\n$Entities\n0 0 0 0\n$EndEntities\n$Nodes\n";
  auto size = [&](std::uint64_t v) { s += binary ? bytes_of(v) : std::to_string(v) + " "; };
  auto integer = [&](std::int32_t v) { s += binary ? bytes_of(v) : std::to_string(v) + " "; };
  auto real = [&](double v) { s += binary ? bytes_of(v) : std::to_string(v) + " "; };
  auto end = [&] { if (!binary) s += "\n"; };
  size(2), size(5), size(3), size(100), end();
  // Block 1: nodes 0..2 on surface 7, parametric (u v after x y z); block 2: the rest on curve 5.
  integer(2), integer(7), integer(1), size(3), end();
  for (int i = 0; i < 3; ++i) size(kNodeTag[i]), end();
  for (int i = 0; i < 3; ++i) {
    for (double x : kNodeXYZ[i]) real(x);
    real(0.25), real(0.75), end();
  }
  integer(1), integer(5), integer(0), size(2), end();
  for (int i = 3; i < 5; ++i) size(kNodeTag[i]), end();
  for (int i = 3; i < 5; ++i) {
    for (double x : kNodeXYZ[i]) real(x);
    end();
  }
  s += std::string(binary ? "\n" : "") + "$EndNodes\n$Elements\n";
  size(5), size(6), size(1), size(6), end();
  integer(0), integer(9), integer(15), size(1), end(), size(1), size(10), end();
  integer(2), integer(7), integer(2), size(2), end();
  size(2), size(10), size(3), size(42), end();
  size(3), size(10), size(42), size(7), end();
  integer(2), integer(3), integer(3), size(1), end(), size(4), size(3), size(100), size(42), size(7), end();
  integer(1), integer(5), integer(1), size(1), end(), size(5), size(3), size(100), end();
  integer(3), integer(1), integer(4), size(1), end(), size(6), size(10), size(3), size(42), size(7), end();
  return s + (binary ? "\n" : "") + "$EndElements\n";
}

}  // namespace

TEST_CASE("MSH 2.2 ASCII and binary", "[io][msh]") {
  for (bool binary : {false, true}) {
    const MeshSoup soup = read_mesh(write_file(binary ? "v22b.msh" : "v22.msh", msh22(binary)));
    check_mesh(soup);
    CHECK(soup.warnings.size() == 1);  // the tetrahedron
  }
}

TEST_CASE("MSH 4.1 ASCII and binary, sparse unordered node tags, parametric nodes", "[io][msh]") {
  for (bool binary : {false, true}) {
    const MeshSoup soup = read_mesh(write_file(binary ? "v41b.msh" : "v41.msh", msh41(binary)));
    check_mesh(soup);
    CHECK(soup.warnings.size() == 1);
  }
}

TEST_CASE("read_mesh on a stream with an explicit format", "[io]") {
  std::istringstream in(msh41(true));
  check_mesh(read_mesh(in, Format::MSH, "pipe"));
}
