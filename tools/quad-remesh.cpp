// quad-remesh IN -o OUT: the right-angled triangulation T1 of the points of
// quad-points (paper, section 4), with their labels and, per vertex, its
// parent triangle on T0 as "parent V F" records.
#include <iostream>
#include <sstream>

#include "core/error.hpp"
#include "core/stopwatch.hpp"
#include "io/model_io.hpp"
#include "pipeline/cli.hpp"
#include "pipeline/pipeline.hpp"
#include "points/points.hpp"
#include "remesh/remesh.hpp"

int main(int argc, char** argv) {
  return lq::cli::run("quad-remesh", [&] {
    std::vector<lq::cli::Flag> flags = lq::cli::common_flags();
    flags.push_back({"--snap", "R", "a point this close to a vertex or edge (times the local edge length) lands on it (default 0.001)"});
    lq::cli::CommandLine cmd("quad-remesh", "[IN] [-o OUT] [options]", flags);
    if (!cmd.parse(argc, argv)) return 0;
    lq::cli::check_mesh_output(cmd);
    lq::Stopwatch clock;

    lq::Model model = lq::cli::read_input<lq::TriMesh>(cmd, cmd.input());
    lq::cli::classify_input(cmd, model);
    const lq::PointSet points = lq::points_from_records(model.stage_records, model, cmd.input());
    if (points.points.empty()) throw lq::InputError(cmd.input() + ": no point records (run quad-points first)");

    lq::RemeshOptions options;
    options.snap = cmd.number("--snap", options.snap);
    clock.lap();
    const lq::RemeshResult result = lq::remesh_to_points(model, points, options);
    const double t_remesh = clock.lap();

    for (auto v : model.mesh.vertices())
      model.stage_records.push_back("parent " + std::to_string(v.idx()) + " " + std::to_string(result.t0_face[v.idx()]));
    lq::cli::write_output(cmd, model);

    const lq::RemeshReport& r = result.report;
    if (cmd.has("-v"))
      std::cerr << "quad-remesh: " << r.points << " points (" << r.points_snapped << " snapped, " << r.points_merged
                << " merged), " << r.originals_removed << "/" << r.originals << " original vertices removed in "
                << r.passes << " passes, " << r.swaps << " swaps; " << t_remesh << " s\n";
    if (cmd.has("--stats")) {
      std::ostringstream json;
      json << "{\n  \"output\": {\"vertices\": " << model.num_model_vertices << ", \"triangles\": " << model.mesh.n_faces()
           << "},\n  \"remesh\": {\"points\": " << r.points << ", \"points_snapped\": " << r.points_snapped
           << ", \"points_merged\": " << r.points_merged << ", \"originals\": " << r.originals
           << ", \"originals_removed\": " << r.originals_removed << ", \"passes\": " << r.passes
           << ", \"swaps\": " << r.swaps << "},\n  \"time_s\": {\"remesh\": " << t_remesh << ", \"total\": "
           << clock.total() << "}\n}\n";
      lq::write_text_file(cmd.text("--stats"), json.str());
    }
    return 0;
  });
}
