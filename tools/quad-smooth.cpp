// quad-smooth IN -o OUT [--ref T0]: repositioning, projection, cleanup, then
// the topological optimisation (fewer irregular vertices).
#include <iostream>

#include "pipeline/cli.hpp"
#include "pipeline/pipeline.hpp"

int main(int argc, char** argv) {
  return lq::cli::run("quad-smooth", [&] {
    std::vector<lq::cli::Flag> flags = lq::cli::common_flags();
    flags.push_back({"--ref", "T0", "surface to project onto (default: the input quads' own surface)"});
    for (const lq::cli::Flag& f : lq::cli::optimize_flags()) flags.push_back(f);
    lq::cli::CommandLine cmd("quad-smooth", "[IN] [-o OUT] [options]", flags);
    if (!cmd.parse(argc, argv)) return 0;
    lq::cli::check_mesh_output(cmd);
    lq::QuadModel quads = lq::cli::read_input<lq::PolyMesh>(cmd, cmd.input());
    lq::Model reference;
    if (cmd.has("--ref")) {
      reference = lq::cli::read_input<lq::TriMesh>(cmd, cmd.text("--ref"));
      lq::cli::classify_input(cmd, reference);
    } else {
      reference = lq::reference_surface(quads);
    }
    const lq::cli::OptimizeOptions options = lq::cli::optimize_options(cmd);
    const lq::QuadModel paired = options.never_worse_than_default ? quads : lq::QuadModel{};
    lq::optimize_stage(quads, reference, options.smooth, options.regularize);
    if (options.never_worse_than_default) lq::keep_default_optimization_if_better(quads, paired, reference, nullptr);
    lq::cli::write_output(cmd, quads);
    return 0;
  });
}
