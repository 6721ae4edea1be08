// quad-points IN -o OUT: the curve and surface points of the quad mesh with
// their parents and bipartite labels, as sidecar records (paper, section 3).
#include <cstdio>
#include <iostream>
#include <sstream>

#include "core/stopwatch.hpp"
#include "field/field_records.hpp"
#include "io/model_io.hpp"
#include "pipeline/cli.hpp"
#include "pipeline/pipeline.hpp"
#include "points/points.hpp"

namespace {

bool has_record(const std::vector<std::string>& records, const std::string& keyword) {
  for (const std::string& line : records)
    if (line.compare(0, keyword.size() + 1, keyword + " ") == 0) return true;
  return false;
}

// The points as an ASCII PLY point cloud, label 0 red and label 1 blue (the
// OBJ writer's label colours), with the label and kind as properties.
std::string cloud_ply(const lq::PointSet& set) {
  std::ostringstream out;
  out << "ply\nformat ascii 1.0\ncomment quad-points: label 0 red, label 1 blue; kind 0 corner, 1 curve, 2 surface\n"
      << "element vertex " << set.points.size()
      << "\nproperty double x\nproperty double y\nproperty double z\n"
         "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty int label\nproperty int kind\n"
         "end_header\n";
  char line[160];
  for (const lq::GeneratedPoint& p : set.points) {
    const bool one = p.label == 1;
    std::snprintf(line, sizeof line, "%.17g %.17g %.17g %s %d %d\n", p.position[0], p.position[1], p.position[2],
                  one ? "40 90 230" : "230 60 40", p.label, static_cast<int>(p.kind));
    out << line;
  }
  return out.str();
}

}  // namespace

int main(int argc, char** argv) {
  return lq::cli::run("quad-points", [&] {
    std::vector<lq::cli::Flag> flags = lq::cli::common_and_size_field_flags();
    for (const lq::cli::Flag& f : lq::cli::point_flags()) flags.push_back(f);
    flags.push_back({"--cloud", "FILE.ply", "write the points as a PLY point cloud, labels as two colours"});
    lq::cli::CommandLine cmd("quad-points", "[IN] [-o OUT] [options]", flags);
    if (!cmd.parse(argc, argv)) return 0;
    lq::cli::check_mesh_output(cmd);
    lq::Stopwatch clock;

    lq::Model model = lq::cli::read_input<lq::TriMesh>(cmd, cmd.input());
    const double t_read = clock.lap();
    lq::cli::classify_input(cmd, model);
    lq::compact(model);  // the records number the vertices of the file written
    const double t_classify = clock.lap();

    // The fields quad-field wrote, else computed here as quadmesh does (a
    // size flag recomputes them).
    const std::string name = cmd.input() == "-" ? "stdin" : cmd.input();
    const bool read_fields = has_record(model.stage_records, "cross") && has_record(model.stage_records, "size") &&
                             !lq::cli::size_field_requested(cmd);
    const lq::Fields fields =
        read_fields ? lq::Fields{lq::cross_field_from_records(model.stage_records, model, name),
                                 lq::size_field_from_records(model.stage_records, model, name)}
                    : lq::field_stage(model, lq::size_options(cmd, model));
    const double t_field = clock.lap();

    const lq::PointOptions options = lq::cli::point_options(cmd);
    lq::PointReport report;
    clock.lap();
    const lq::PointSet points = lq::points_stage(model, fields, options, &report);
    const double t_points = clock.lap();

    lq::cli::write_output(cmd, model);
    if (cmd.has("--cloud")) lq::write_text_file(cmd.text("--cloud"), cloud_ply(points));
    const double t_write = clock.lap();

    const double rate = t_points > 0 ? report.surface_points / t_points : 0;
    if (cmd.has("-v"))
      std::cerr << "quad-points: " << report.corner_points << " corners, " << report.curve_points << " curve points, "
                << report.surface_points << " surface points of " << report.candidates << " candidates ("
                << report.rejected_exclusion << " too close, " << report.rejected_left_surface << " off the surface, "
                << report.rejected_walk << " failed walks), " << report.mean_walk_triangles()
                << " triangles per walk; points " << t_points << " s (" << rate << " points/s)\n";
    if (cmd.has("--stats")) {
      std::ostringstream json;
      json << "{\n  \"input\": {\"vertices\": " << model.num_model_vertices << ", \"triangles\": " << model.mesh.n_faces()
           << ", \"surfaces\": " << model.num_surfaces << ", \"curves\": " << model.curves.size() << "},\n"
           << "  \"points\": {\"corner_points\": " << report.corner_points << ", \"curve_points\": "
           << report.curve_points << ", \"surface_points\": " << report.surface_points << ", \"seed_points\": "
           << report.seed_points << ", \"candidates\": " << report.candidates << ", \"skipped_directions\": "
           << report.skipped_directions << ", \"rejected_exclusion\": " << report.rejected_exclusion
           << ", \"rejected_left_surface\": " << report.rejected_left_surface << ", \"rejected_walk\": "
           << report.rejected_walk << ", \"mean_walk_triangles\": " << report.mean_walk_triangles()
           << ", \"surface_points_per_s\": " << rate << "},\n"
           << "  \"time_s\": {\"read\": " << t_read << ", \"classify\": " << t_classify << ", \"field\": " << t_field
           << ", \"points\": " << t_points << ", \"write\": " << t_write << ", \"total\": " << clock.total()
           << "}\n}\n";
      lq::write_text_file(cmd.text("--stats"), json.str());
    }
    return 0;
  });
}
