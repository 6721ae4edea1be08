// quad-smooth IN -o OUT [--ref T0]: repositioning, projection, cleanup.
#include <iostream>

#include "pipeline/cli.hpp"
#include "pipeline/pipeline.hpp"

int main(int argc, char** argv) {
  return lq::cli::run("quad-smooth", [&] {
    std::vector<lq::cli::Flag> flags = lq::cli::common_flags();
    flags.push_back({"--ref", "T0", "surface to project onto (default: the input quads' own surface)"});
    flags.push_back({"--iterations", "N", "smoothing passes (default 1: the paper's single Laplacian step)"});
    lq::cli::CommandLine cmd("quad-smooth", "[IN] [-o OUT] [options]", flags);
    if (!cmd.parse(argc, argv)) return 0;
    lq::QuadModel quads = lq::cli::read_input<lq::PolyMesh>(cmd, cmd.input());
    lq::Model reference;
    if (cmd.has("--ref")) {
      reference = lq::cli::read_input<lq::TriMesh>(cmd, cmd.text("--ref"));
      lq::cli::classify_input(cmd, reference);
    } else {
      reference = lq::reference_surface(quads);
    }
    lq::SmoothOptions options;
    options.iterations = cmd.integer("--iterations", options.iterations);
    lq::smooth_quads(quads, reference, options);
    lq::compact(quads);
    lq::cli::write_output(cmd, quads);
    return 0;
  });
}
