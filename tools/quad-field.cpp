// quad-field IN -o OUT: cross-field and size field of T0, as sidecar records.
#include <cstdio>
#include <iostream>
#include <sstream>

#include "core/stopwatch.hpp"
#include "field/field_records.hpp"
#include "io/model_io.hpp"
#include "pipeline/cli.hpp"
#include "pipeline/pipeline.hpp"

namespace {

std::string point_line(const lq::Vec3& p) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "v %.9g %.9g %.9g\n", p[0], p[1], p[2]);
  return buffer;
}

// The crosses as two short segments through every face centroid, a quarter
// of the face's mean edge length long each way, and the singularities as
// points (OBJ "l" and "p" elements, for MeshLab).
std::string crosses_obj(const lq::Model& model, const lq::CrossField& field) {
  const lq::TriMesh& mesh = model.mesh;
  std::ostringstream out;
  out << "# quad-field crosses: 2 segments per face, singularities as points\n";
  int next = 1;
  for (auto f : mesh.faces()) {
    if (f.deleted()) continue;
    const lq::Vec3 c = mesh.calc_face_centroid(f);
    double perimeter = 0;
    for (auto h : f.halfedges()) perimeter += mesh.calc_edge_length(h);
    const double arm = perimeter / 12;
    const lq::Cross cross = field.cross_at(f, lq::Vec3(1, 1, 1) / 3);
    out << point_line(c - arm * cross.first) << point_line(c + arm * cross.first)
        << point_line(c - arm * cross.second) << point_line(c + arm * cross.second);
    out << "l " << next << " " << next + 1 << "\nl " << next + 2 << " " << next + 3 << "\n";
    next += 4;
  }
  for (const lq::Singularity& s : field.singularities()) {
    out << point_line(s.face.is_valid() ? mesh.calc_face_centroid(s.face) : mesh.point(s.vertex));
    out << "p " << next++ << "\n";
  }
  return out.str();
}

}  // namespace

int main(int argc, char** argv) {
  return lq::cli::run("quad-field", [&] {
    std::vector<lq::cli::Flag> flags = lq::cli::common_and_size_field_flags();  // --size-rel defaults to 0.01
    flags.push_back({"--crosses", "FILE.obj", "write the crosses as segments, singularities as points"});
    lq::cli::CommandLine cmd("quad-field", "[IN] [-o OUT] [options]", flags);
    if (!cmd.parse(argc, argv)) return 0;
    lq::cli::check_mesh_output(cmd);
    lq::Stopwatch clock;

    lq::Model model = lq::cli::read_input<lq::TriMesh>(cmd, cmd.input());
    const double t_read = clock.lap();
    lq::cli::classify_input(cmd, model);
    lq::compact(model);  // the records number the vertices of the file written
    const double t_classify = clock.lap();

    const lq::SizeOptions size = lq::size_options(cmd, model);
    clock.lap();
    const lq::Fields fields = lq::field_stage(model, size);
    const lq::CrossField& field = fields.cross;
    const lq::SizeField& sizes = fields.size;
    const double t_field = clock.lap();

    lq::cli::write_output(cmd, model);
    if (cmd.has("--crosses")) lq::write_text_file(cmd.text("--crosses"), crosses_obj(model, field));
    const double t_write = clock.lap();

    int singular_faces = 0;
    for (const lq::Singularity& s : field.singularities()) singular_faces += s.face.is_valid() ? 1 : 0;
    const int singular_vertices = static_cast<int>(field.singularities().size()) - singular_faces;
    if (cmd.has("-v"))
      std::cerr << "quad-field: " << field.singularities().size() << " singularities (" << singular_faces
                << " faces, " << singular_vertices << " vertices, index sum " << field.index4_sum() << "/4), size "
                << sizes.min() << " to " << sizes.max() << "; field " << t_field << " s, read " << t_read << " s\n";
    if (cmd.has("--stats")) {
      std::ostringstream json;
      json << "{\n  \"input\": {\"vertices\": " << model.num_model_vertices << ", \"triangles\": " << model.mesh.n_faces()
           << ", \"surfaces\": " << model.num_surfaces << ", \"curves\": " << model.curves.size() << "},\n"
           << "  \"field\": {\"singularities\": " << field.singularities().size() << ", \"singular_faces\": "
           << singular_faces << ", \"singular_vertices\": " << singular_vertices
           << ", \"index4_sum\": " << field.index4_sum() << ", \"size_min\": " << sizes.min()
           << ", \"size_max\": " << sizes.max() << ", \"solver\": \""
           << (field.solve().solver == lq::CrossFieldSolver::multigrid ? "multigrid" : "direct")
           << "\", \"fell_back\": " << (field.solve().fell_back ? "true" : "false")
           << ", \"iterations\": " << field.solve().iterations << ", \"unknowns\": " << field.solve().unknowns
           << "},\n"
           << "  \"time_s\": {\"read\": " << t_read << ", \"classify\": " << t_classify << ", \"field\": " << t_field
           << ", \"write\": " << t_write << ", \"total\": " << clock.total() << "}\n}\n";
      lq::write_text_file(cmd.text("--stats"), json.str());
    }
    return 0;
  });
}
