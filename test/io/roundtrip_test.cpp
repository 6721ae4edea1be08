// Write then read back every format on shapes built in code.
#include <catch2/catch.hpp>

#include <sstream>

#include "core/build.hpp"
#include "core/error.hpp"
#include "core/shapes.hpp"
#include "io/mesh_io.hpp"
#include "io_test_util.hpp"

using namespace lq;
using lq::test::same_faces;
using lq::test::surface_histogram;
using lq::test::temp_path;

namespace {

MeshSoup round_trip(const MeshSoup& soup, const std::string& file, bool binary = false) {
  const std::string path = temp_path(file);
  WriteOptions options;
  options.binary = binary;
  write_mesh(path, soup, options);
  return read_mesh(path);
}

// A quad, a pentagon and a triangle in two surfaces.
MeshSoup polygons() {
  MeshSoup soup;
  for (int i = 0; i < 8; ++i) soup.points.push_back(Vec3(i % 4, i / 4, 0.5 * i));
  soup.add_face({0, 1, 5, 4}, 0);
  soup.add_face({1, 2, 3, 7, 6}, 1);
  soup.add_face({1, 6, 5}, 1);
  return soup;
}

}  // namespace

TEST_CASE("OBJ round trip keeps points, faces, surfaces and sidecar lines", "[io][obj]") {
  MeshSoup box = shapes::box(Vec3(0, 0, 0), Vec3(1, 2, 3), 3);
  box.sidecar = {"curve 0 1 2 3", "corner 7"};
  const MeshSoup back = round_trip(box, "box.obj");
  CHECK(back.points.size() == box.points.size());
  CHECK(same_faces(box, back));
  CHECK(back.face_surface == box.face_surface);  // "g s<id>" names keep the ids
  CHECK(back.sidecar == box.sidecar);
  CHECK(back.surface_names.size() == 6);
  CHECK(back.surface_names[5] == "s5");
}

TEST_CASE("OBJ keeps the face order when surfaces interleave", "[io][obj]") {
  MeshSoup soup;
  for (int i = 0; i < 6; ++i) soup.points.push_back(Vec3(i, i * i, 0));
  soup.add_face({0, 1, 2}, 2);
  soup.add_face({1, 3, 2}, 0);
  soup.add_face({2, 3, 4}, 2);
  soup.add_face({3, 5, 4}, 1);
  const MeshSoup back = round_trip(soup, "interleaved.obj");
  CHECK(same_faces(soup, back));
  CHECK(back.face_surface == soup.face_surface);
}

TEST_CASE("OBJ without surfaces writes no groups; labels become vertex colours", "[io][obj]") {
  MeshSoup torus = shapes::torus(2, 0.5, 12, 8);
  torus.vertex_label.assign(torus.points.size(), 0);
  torus.vertex_label[3] = 1;
  std::ostringstream out;
  write_mesh(out, torus, Format::OBJ);
  CHECK(out.str().find("\ng ") == std::string::npos);
  std::istringstream in(out.str());
  const MeshSoup back = read_mesh(in, Format::OBJ, "torus");
  CHECK(back.face_surface.empty());
  CHECK(same_faces(torus, back));
  const Model model = build_model<TriMesh>(back);
  CHECK(int(model.mesh.n_vertices()) - int(model.mesh.n_edges()) + int(model.mesh.n_faces()) == 0);
}

TEST_CASE("OFF round trip: face colours give the surfaces back", "[io][off]") {
  const MeshSoup box = shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1), 2);
  const MeshSoup back = round_trip(box, "box.off");
  CHECK(same_faces(box, back));
  // Faces come in surface order, so first appearance gives the same ids.
  CHECK(back.face_surface == box.face_surface);
  const MeshSoup plain = round_trip(shapes::cylinder(1, 2, 16, 4), "tube.off");
  CHECK(plain.face_surface.empty());
  CHECK(plain.num_faces() == 2 * 16 * 4);
}

TEST_CASE("PLY round trip, ASCII and binary, with surfaces and labels", "[io][ply]") {
  MeshSoup sphere = shapes::sphere(1.5, 3);
  sphere.vertex_label.assign(sphere.points.size(), -1);
  for (std::size_t i = 0; i < sphere.points.size(); i += 3) sphere.vertex_label[i] = int(i / 3 % 2);
  for (bool binary : {false, true}) {
    const MeshSoup back = round_trip(sphere, binary ? "sphere_bin.ply" : "sphere.ply", binary);
    CHECK(back.points == sphere.points);  // doubles written exactly
    CHECK(same_faces(sphere, back));
    CHECK(back.face_surface == sphere.face_surface);
    CHECK(back.vertex_label == sphere.vertex_label);
  }
}

TEST_CASE("STL round trip, ASCII and binary", "[io][stl]") {
  const MeshSoup box = shapes::box(Vec3(0, 0, 0), Vec3(1, 2, 4), 2, false);
  for (bool binary : {false, true}) {
    const MeshSoup back = round_trip(box, binary ? "box_bin.stl" : "box.stl", binary);
    CHECK(back.points.size() == 3 * box.num_faces());  // not welded by the reader
    CHECK(same_faces(box, back));                        // coordinates exact in float
    const Model model = build_model<TriMesh>(back);
    CHECK(model.mesh.n_vertices() == 6 * 4 + 2);
  }
}

TEST_CASE("MSH 4.1 round trip, ASCII and binary, with lines, names and point indices", "[io][msh]") {
  MeshSoup soup = shapes::two_boxes(2);
  soup.surface_names.assign(11, "");
  soup.surface_names[2] = "inlet";
  soup.lines = {{0, 1}, {1, 2}, {5, 6}};
  soup.line_tag = {0, 0, 3};
  for (bool binary : {false, true}) {
    const std::string path = temp_path(binary ? "boxes_bin.msh" : "boxes.msh");
    WriteOptions options;
    options.binary = binary;
    write_mesh(path, soup, options);
    const std::string text = test::read_bytes(path);
    CHECK(text.find("2 3 \"inlet\"") != std::string::npos);
    CHECK(text.find("2 1 \"surface_0\"") != std::string::npos);
    const MeshSoup back = read_mesh(path);
    // Point indices survive, though nodes are written by entity: the sidecar
    // records beside the file refer to them.
    CHECK(back.points == soup.points);
    CHECK(back.lines == soup.lines);
    CHECK(same_faces(soup, back));  // faces come in surface order already
    CHECK(back.face_surface == soup.face_surface);
    CHECK(back.surface_names[4] == "5");  // the entity tag, id + 1
    REQUIRE(back.lines.size() == 3);
    CHECK(back.line_tag == std::vector<int>{1, 1, 4});  // entity tags = line_tag + 1
    for (std::size_t l = 0; l < 3; ++l)
      for (int k = 0; k < 2; ++k) CHECK(back.points[back.lines[l][k]] == soup.points[soup.lines[l][k]]);
  }
}

TEST_CASE("Polygons: OBJ, OFF and PLY keep them, MSH takes quads but not pentagons", "[io]") {
  const MeshSoup soup = polygons();
  for (const char* file : {"poly.obj", "poly.off", "poly.ply"}) {
    const MeshSoup back = round_trip(soup, file);
    CHECK(same_faces(soup, back));
    CHECK(surface_histogram(back) == surface_histogram(soup));
  }
  CHECK_THROWS_AS(write_mesh(temp_path("poly.msh"), soup), MeshingError);
  CHECK_FALSE(std::filesystem::exists(temp_path("poly.msh")));  // nothing left behind
  MeshSoup quads;
  for (int i = 0; i < 6; ++i) quads.points.push_back(Vec3(i % 3, i / 3, 0));
  quads.add_face({0, 1, 4, 3}, 0);
  quads.add_face({1, 2, 5, 4}, 1);
  const MeshSoup back = round_trip(quads, "quads.msh");
  CHECK(same_faces(quads, back));
  CHECK(back.face_surface == std::vector<int>{0, 1});
}

TEST_CASE("Writers go through a temporary file and leave nothing behind", "[io]") {
  const MeshSoup box = shapes::box(Vec3(0, 0, 0), Vec3(1, 1, 1), 1);
  CHECK_THROWS_AS(write_mesh(temp_path("no_such_dir/box.obj"), box), InputError);
  const std::string path = temp_path("atomic.obj");
  write_mesh(path, box);
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(path).parent_path()))
    files += entry.path().filename().string().rfind("atomic.obj", 0) == 0;
  CHECK(files == 1);
  CHECK(read_mesh(path).num_faces() == 12);
  MeshSoup broken = box;
  broken.face_vertices[0] = 99;
  CHECK_THROWS_AS(write_mesh(temp_path("broken.obj"), broken), MeshingError);
  CHECK_FALSE(std::filesystem::exists(temp_path("broken.obj")));
}

TEST_CASE("format_from_path", "[io]") {
  CHECK(format_from_path("a/b.STL") == Format::STL);
  CHECK(format_from_path("x.obj") == Format::OBJ);
  CHECK(format_from_path("x.Off") == Format::OFF);
  CHECK(format_from_path("x.ply") == Format::PLY);
  CHECK(format_from_path("x.msh") == Format::MSH);
  CHECK(format_from_path("-") == Format::OBJ);
  CHECK_THROWS_AS(format_from_path("dir.v2/file"), InputError);
  CHECK_THROWS_WITH(format_from_path("mesh.vtk"), Catch::Contains("mesh.vtk") && Catch::Contains(".vtk"));
}
