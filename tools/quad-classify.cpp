// quad-classify IN -o OUT: surfaces, feature curves and corners of T0.
#include <iostream>

#include "pipeline/cli.hpp"
#include "pipeline/pipeline.hpp"

int main(int argc, char** argv) {
  return lq::cli::run("quad-classify", [&] {
    lq::cli::CommandLine cmd("quad-classify", "[IN] [-o OUT] [options]", lq::cli::common_flags());
    if (!cmd.parse(argc, argv)) return 0;
    lq::cli::check_mesh_output(cmd);
    lq::Model model = lq::cli::read_input<lq::TriMesh>(cmd, cmd.input());
    const lq::ClassifyReport report = lq::classify_stage(model, lq::cli::classify_options(cmd));
    if (cmd.has("-v"))
      std::cerr << "quad-classify: " << report.surfaces << " surfaces, " << report.curves << " curves, "
                << report.corners << " corners, " << report.nonmanifold_edges << " non-manifold edges\n";
    lq::cli::write_output(cmd, model);
    return 0;
  });
}
